#include "graspq/kinematics/hand_model.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::LoadBundled;

class BundledHand : public ::testing::TestWithParam<std::string> {};

TEST_P(BundledHand, IsConsistent) {
  const HandModel m = LoadBundled(GetParam());
  EXPECT_EQ(m.name, GetParam());
  EXPECT_FALSE(m.sidecar_path.empty());
  const Eigen::VectorXd lo = LowerLimits(m), hi = UpperLimits(m), effort = EffortLimits(m);
  EXPECT_TRUE((lo.array() < hi.array()).all());
  EXPECT_TRUE((effort.array() > 0).all() && effort.allFinite());
  EXPECT_TRUE(WithinLimits(m, m.open_posture));
  EXPECT_TRUE((m.joint_stiffness.array() > 0).all());
  EXPECT_NEAR(m.approach_H.norm(), 1.0, 1e-15);
  EXPECT_FALSE(m.links[static_cast<size_t>(m.palm_link)].collisions.empty());
  EXPECT_GE(m.fingers.size(), 2u);
  for (const Finger& f : m.fingers) {
    EXPECT_GE(f.tip_link, 0) << f.name;
    EXPECT_FALSE(f.pad_links.empty()) << f.name;
    for (int p : f.pad_links) EXPECT_FALSE(m.links[static_cast<size_t>(p)].collisions.empty()) << f.name;
  }
  // Every link that moves carries geometry or is a frame without volume by design (zero-length DH
  // links, finger bases, fingertip frames).
  for (const Actuator& a : m.actuators) EXPECT_EQ(a.ratios.size(), m.nq()) << a.name;
  EXPECT_FALSE(m.self_collision_pairs.empty());
  for (const auto& [a, b] : m.self_collision_pairs) {
    EXPECT_LT(a, b);
    EXPECT_FALSE(m.links[static_cast<size_t>(a)].collisions.empty());
  }
}

INSTANTIATE_TEST_SUITE_P(All, BundledHand, ::testing::ValuesIn(testing::BundledHandNames()));

TEST(HandModel, AnthropomorphicJointOrderLimitsAndReferencePosture) {
  const HandModel m = LoadBundled("anthropomorphic20");
  ASSERT_EQ(m.nq(), 20);
  const char* fingers[5] = {"thumb", "index", "middle", "ring", "little"};
  for (int f = 0; f < 5; ++f) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_EQ(m.QName(4 * f + k), std::string(fingers[f]) + "_j" + std::to_string(k + 1));
    }
  }
  // The SynGrasp reference posture qm (paradigmatic-hand.md) is a valid posture.
  Eigen::VectorXd qm(20);
  qm << -0.9826, 1.7596, -0.4305, 0.0916, 0.4533, 0.4665, 1.0598, 0.7065, 0, 0.4954, 1.0601, 0.7067,
      -0.2229, 0.5914, 1.2681, 0.8454, -0.5283, 0.8394, 1.1513, 0.7675;
  EXPECT_TRUE(WithinLimits(m, qm));
  EXPECT_EQ(m.links[0].name, "palm");
  EXPECT_EQ(m.approach_H, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(m.FingerName(m.LinkIndex("ring_link3")), "ring");
  EXPECT_EQ(m.FingerName(m.LinkIndex("palm")), "");
  EXPECT_EQ(m.FingerIndex("little"), 4);
  EXPECT_NEAR(m.joint_stiffness[0], 1e-3, 0);  // SynGrasp's Kq = I in N·mm/rad
}

TEST(HandModel, LookupErrorsNameTheHandAndElement) {
  const HandModel m = LoadBundled("parallel_jaw");
  try {
    m.LinkIndex("thumb");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("parallel_jaw"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'thumb'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("left_jaw"), std::string::npos);  // lists the links
  }
  EXPECT_THROW(m.JointIndex("nope"), InputError);
  EXPECT_THROW(m.QIndex("right_jaw_joint"), InputError);  // a mimic joint
  EXPECT_THROW(m.FingerIndex("thumb"), InputError);
  EXPECT_THROW(CheckJointVector(m, Eigen::VectorXd::Zero(2), "--q"), InputError);
  EXPECT_THROW(WithinLimits(m, Eigen::VectorXd::Zero(3)), InputError);
}

TEST(HandModel, ClampAndLimits) {
  const HandModel m = LoadBundled("parallel_jaw");
  Eigen::VectorXd q(1);
  q << 0.5;
  EXPECT_FALSE(WithinLimits(m, q));
  EXPECT_EQ(ClampToLimits(m, q)[0], 0.044);
  EXPECT_TRUE(IsAncestorOrSelf(m, 0, m.LinkIndex("left_jaw")));
  EXPECT_FALSE(IsAncestorOrSelf(m, m.LinkIndex("left_jaw"), 0));
  EXPECT_STREQ(JointTypeName(JointType::kPrismatic), "prismatic");
  EXPECT_STREQ(ShapeTypeName(ShapeType::kCylinder), "cylinder");
}

}  // namespace
}  // namespace graspq::kinematics
