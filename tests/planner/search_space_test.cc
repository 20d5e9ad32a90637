#include "graspq/planner/search_space.h"

#include <gtest/gtest.h>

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
}

}  // namespace
}  // namespace graspq::planner
