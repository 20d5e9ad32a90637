#include "graspq/planner/search_space.h"

#include <gtest/gtest.h>

#include <cmath>

#include "graspq/common/error.h"
#include "graspq/objects/primitives.h"

namespace graspq::planner {
namespace {

struct Fixture {
  objects::ObjectModel object = objects::MakeSphere(0.04);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d(Eigen::Translation3d(0.1, 0, 0.04));
  ApproachFrame frame;
  SearchBounds bounds;
  SamplerOptions options;
  Fixture() {
    frame.p_HP = Eigen::Vector3d(0, 0, 0.01);
    bounds.position = Eigen::AlignedBox3d(Eigen::Vector3d(-0.2, -0.3, -0.3), Eigen::Vector3d(0.4, 0.3, 0.4));
    bounds.activation_lower = Eigen::Vector2d(-1, 0);
    bounds.activation_upper = Eigen::Vector2d(1, 0.5);
    options.standoff_min = 0.01;
    options.standoff_max = 0.03;
  }
};

TEST(GraspSearchSpace, SamplesAreInsideTheBoundsAndAFunctionOfTheSeed) {
  Fixture f;
  const GraspSearchSpace space(f.object, f.X_WO, f.frame, f.bounds, f.options);
  EXPECT_EQ(space.activation_dimension(), 2);
  int approach = 0;
  for (std::uint32_t seed = 0; seed < 300; ++seed) {
    const GraspSample s = space.Sample(seed);
    EXPECT_TRUE(space.SatisfiesBounds(s));
    EXPECT_TRUE(f.bounds.position.contains(s.X_WH.translation()));
    EXPECT_NEAR((s.X_WH.linear().transpose() * s.X_WH.linear() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    approach += s.approach ? 1 : 0;
    const GraspSample again = space.Sample(seed);
    EXPECT_EQ(again.X_WH.matrix(), s.X_WH.matrix());
    EXPECT_EQ(again.activation, s.activation);
  }
  // approach_ratio = 0.8: about 240 of 300 (binomial sd ≈ 7).
  EXPECT_GT(approach, 200);
  EXPECT_LT(approach, 280);
  EXPECT_NE(space.Sample(1).X_WH.matrix(), space.Sample(2).X_WH.matrix());
}

TEST(GraspSearchSpace, ApproachSamplesFaceTheSurfaceFromTheStandOff) {
  Fixture f;
  f.options.approach_ratio = 1.0;
  f.options.approach_cone = 0.0;  // straight along −n
  const GraspSearchSpace space(f.object, f.X_WO, f.frame, f.bounds, f.options);
  const Eigen::Vector3d center = f.X_WO.translation();
  for (std::uint32_t seed = 0; seed < 100; ++seed) {
    const GraspSample s = space.Sample(seed);
    ASSERT_TRUE(s.approach);
    const Eigen::Vector3d p_WP = s.X_WH * f.frame.p_HP;
    const Eigen::Vector3d a_W = s.X_WH.linear() * f.frame.a_H;
    // The approach axis points at the sphere's centre (normal of a fine tessellation ≈ radial) and the
    // palm is 1–3 cm outside the surface.
    const Eigen::Vector3d to_center = (center - p_WP).normalized();
    EXPECT_GT(a_W.dot(to_center), 0.99);
    const double standoff = (p_WP - center).norm() - 0.04;
    EXPECT_GT(standoff, 0.01 - 2e-3);
    EXPECT_LT(standoff, 0.03 + 1e-9);
  }
}

TEST(GraspSearchSpace, PalmExclusionsAndSampleNear) {
  Fixture f;
  f.bounds.palm_exclusions.push_back(Eigen::Vector4d(0, 0, 1, 0.0));  // palm centre not below z = 0
  const GraspSearchSpace space(f.object, f.X_WO, f.frame, f.bounds, f.options);
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    const GraspSample s = space.Sample(seed);
    EXPECT_GT((s.X_WH * f.frame.p_HP).z(), 0.0);
  }
  const GraspSample c = space.Sample(5);
  const GraspSample n = space.SampleNear(c, 0.01, 0.1, 0.05, 9);
  EXPECT_LE((n.X_WH.translation() - c.X_WH.translation()).cwiseAbs().maxCoeff(), 0.01 + 1e-12);
  EXPECT_LE(Eigen::AngleAxisd(c.X_WH.linear().transpose() * n.X_WH.linear()).angle(), 0.1 + 1e-9);
  EXPECT_LE((n.activation - c.activation).cwiseAbs().maxCoeff(), 0.05 + 1e-12);
  EXPECT_GT(space.Distance(c, n), 0.0);
  EXPECT_EQ(space.Distance(c, c), 0.0);
}

// Opposition samples on a box 4 × 6 × 10 cm with an 8 cm aperture and a zero cone: every pair is straight
// across a face pair, so its section is exactly the 4 or 6 cm width (the 10 cm one exceeds 8 − 1 cm); the
// hand's opposition axis lies along it, the approach axis across it, and the palm is outside the box on
// the line through the section's midpoint.
TEST(GraspSearchSpace, OppositionSamplesSpanAntipodalSectionsOfABox) {
  Fixture f;
  f.object = objects::MakeBox({0.04, 0.06, 0.1});
  f.frame.o_H = Eigen::Vector3d::UnitY();
  f.frame.aperture = 0.08;
  f.options.approach_ratio = 1.0;
  f.options.opposition_ratio = 1.0;
  f.options.opposition_cone = 0.0;
  const GraspSearchSpace space(f.object, f.X_WO, f.frame, f.bounds, f.options);
  int opposition = 0, narrow = 0;
  for (std::uint32_t seed = 0; seed < 200; ++seed) {
    const GraspSample s = space.Sample(seed);
    ASSERT_TRUE(s.approach);
    if (!s.opposition) continue;
    ++opposition;
    const bool x_pair = std::abs(s.width - 0.04) < 1e-5;
    EXPECT_TRUE(x_pair || std::abs(s.width - 0.06) < 1e-5) << s.width;
    narrow += x_pair ? 1 : 0;
    const Eigen::Vector3d g = Eigen::Vector3d::Unit(x_pair ? 0 : 1);  // the box's axes are the world's
    const Eigen::Vector3d o_W = s.X_WH.linear() * f.frame.o_H, a_W = s.X_WH.linear() * f.frame.a_H;
    EXPECT_NEAR(std::abs(o_W.dot(g)), 1.0, 1e-9);
    EXPECT_NEAR(a_W.dot(g), 0.0, 1e-9);
    const Eigen::Vector3d c_O = f.X_WO.inverse() * s.section_center_W;
    EXPECT_NEAR(c_O[x_pair ? 0 : 1], 0.0, 1e-5);  // the midpoint of the two faces
    EXPECT_LT(f.object.SignedDistance(c_O), 0.0);
    const Eigen::Vector3d p_WP = s.X_WH * f.frame.p_HP;
    EXPECT_GT(f.object.SignedDistance(f.X_WO.inverse() * p_WP), 0.0);
    const Eigen::Vector3d to_center = s.section_center_W - p_WP;
    EXPECT_LT((to_center - to_center.dot(a_W) * a_W).norm(), 1e-9);
    EXPECT_GT(to_center.dot(a_W), 0.0);
    const GraspSample again = space.Sample(seed);
    EXPECT_EQ(again.X_WH.matrix(), s.X_WH.matrix());
    EXPECT_EQ(again.width, s.width);
  }
  // x and y faces hold 81 % of the area; 8 draws per proposal almost always find one.
  EXPECT_GT(opposition, 190);
  // Both face pairs are drawn in proportion to their area (x faces 6 × 10, y faces 4 × 10 cm²: 60 %).
  EXPECT_GT(narrow, 0.5 * opposition);
  EXPECT_LT(narrow, 0.7 * opposition);
}

TEST(GraspSearchSpace, SectionsWiderThanTheApertureAreNotOpposed) {
  Fixture f;  // sphere of 8 cm diameter
  f.frame.o_H = Eigen::Vector3d::UnitY();
  f.frame.aperture = 0.08;  // − 1 cm margin: narrower than every chord within the cone (≥ 7.5 cm)
  f.options.approach_ratio = 1.0;
  f.options.opposition_ratio = 1.0;
  const GraspSearchSpace space(f.object, f.X_WO, f.frame, f.bounds, f.options);
  for (std::uint32_t seed = 0; seed < 50; ++seed) {
    const GraspSample s = space.Sample(seed);
    EXPECT_TRUE(s.approach);
    EXPECT_FALSE(s.opposition);  // fell back to an approach sample
  }
  f.frame.aperture = 0.1;
  const GraspSearchSpace wide(f.object, f.X_WO, f.frame, f.bounds, f.options);
  int opposition = 0;
  for (std::uint32_t seed = 0; seed < 50; ++seed) {
    const GraspSample s = wide.Sample(seed);
    if (!s.opposition) continue;
    ++opposition;
    EXPECT_LE(s.width, 0.1 - f.options.opposition_margin);
    EXPECT_GT(s.width, 2 * 0.04 * std::cos(f.options.opposition_cone) - 1e-3);  // chords within the cone
  }
  EXPECT_GT(opposition, 40);
}

TEST(GraspSearchSpace, RejectsInvalidConfiguration) {
  Fixture f;
  SearchBounds b = f.bounds;
  b.activation_upper[1] = -1;
  EXPECT_THROW(GraspSearchSpace(f.object, f.X_WO, f.frame, b, f.options), InputError);
  SamplerOptions o = f.options;
  o.approach_ratio = 1.5;
  EXPECT_THROW(GraspSearchSpace(f.object, f.X_WO, f.frame, f.bounds, o), InputError);
  ApproachFrame fr = f.frame;
  fr.b_H = fr.a_H;
  EXPECT_THROW(GraspSearchSpace(f.object, f.X_WO, fr, f.bounds, f.options), InputError);
  fr = f.frame;
  fr.aperture = 0.1;
  fr.o_H = fr.a_H;  // the opposition axis must be across the approach
  EXPECT_THROW(GraspSearchSpace(f.object, f.X_WO, fr, f.bounds, f.options), InputError);
  fr.o_H = Eigen::Vector3d::UnitX();
  fr.aperture = -0.1;
  EXPECT_THROW(GraspSearchSpace(f.object, f.X_WO, fr, f.bounds, f.options), InputError);
  o = f.options;
  o.opposition_ratio = -0.1;
  EXPECT_THROW(GraspSearchSpace(f.object, f.X_WO, f.frame, f.bounds, o), InputError);
  o = f.options;
  o.opposition_cone = M_PI / 2;
  EXPECT_THROW(GraspSearchSpace(f.object, f.X_WO, f.frame, f.bounds, o), InputError);
}

}  // namespace
}  // namespace graspq::planner
