#include "graspq/kinematics/forward_kinematics.h"

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::LoadBundled;

const char* const kFingers[5] = {"thumb", "index", "middle", "ring", "little"};

nlohmann::json Golden(const std::string& name) {
  std::ifstream in(std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/" + name + ".json");
  EXPECT_TRUE(in.good()) << name;
  return nlohmann::json::parse(in);
}

Eigen::VectorXd JsonVector(const nlohmann::json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return v;
}

Eigen::Vector3d Row3(const nlohmann::json& row) {
  return Eigen::Vector3d(row[0].get<double>(), row[1].get<double>(), row[2].get<double>());
}

class GoldenFk : public ::testing::TestWithParam<std::string> {};

// Joint origins o0..o3 and the fingertip o4 of every finger at the reference q, to 1e-9 m.
TEST_P(GoldenFk, JointsAndFingertipsMatchSynGrasp) {
  const HandModel model = LoadBundled("anthropomorphic20");
  const nlohmann::json g = Golden(GetParam());
  const Eigen::VectorXd q = JsonVector(g["q"]);
  ASSERT_EQ(q.size(), 20);
  const LinkPoses X = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  for (int f = 0; f < 5; ++f) {
    const std::string finger = kFingers[f];
    const nlohmann::json& joints = g["fingers_at_q"][static_cast<size_t>(f)]["joints"];
    ASSERT_EQ(joints.size(), 5u);
    // Row 0 = base origin (T_0) = origin of link1 (joint 1 rotates about it); rows 1..3 = origins of
    // links 2..4 (joints 2..4); row 4 = fingertip T_4.
    std::vector<std::string> frames{finger + "_base", finger + "_link2", finger + "_link3",
                                    finger + "_link4", finger + "_tip"};
    for (int r = 0; r < 5; ++r) {
      const Eigen::Vector3d expected = Row3(joints[static_cast<size_t>(r)]) * 1e-3;
      const Eigen::Vector3d got = X[static_cast<size_t>(model.LinkIndex(frames[static_cast<size_t>(r)]))].translation();
      EXPECT_LT((got - expected).norm(), 1e-9) << finger << " row " << r << ": " << got.transpose()
                                               << " vs " << expected.transpose();
    }
    // The base frame's orientation is Rz(+90 deg) in the palm frame.
    const nlohmann::json& base = g["fingers_at_q"][static_cast<size_t>(f)]["base"];
    const Eigen::Matrix3d R = X[static_cast<size_t>(model.LinkIndex(finger + "_base"))].linear();
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) EXPECT_NEAR(R(i, j), base[static_cast<size_t>(i)][static_cast<size_t>(j)].get<double>(), 1e-15);
    }
  }
  const Eigen::Matrix3Xd tips = FingertipPositions(model, X);
  ASSERT_EQ(tips.cols(), 5);
  for (int f = 0; f < 5; ++f) {
    const Eigen::Vector3d expected = Row3(g["fingertips_at_q"][static_cast<size_t>(f)]) * 1e-3;
    EXPECT_LT((tips.col(f) - expected).norm(), 1e-9) << kFingers[f];
  }
}

INSTANTIATE_TEST_SUITE_P(SynGrasp, GoldenFk, ::testing::Values("precision3_ftip", "precision5_ftip"));

TEST(ForwardKinematics, IndexFingertipAtZeroIsTheFactsFileValue) {
  const HandModel model = LoadBundled("anthropomorphic20");
  const LinkPoses X = ForwardKinematics(model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(20));
  const Eigen::Vector3d tip = X[static_cast<size_t>(model.LinkIndex("index_tip"))].translation();
  EXPECT_LT((tip - Eigen::Vector3d(-0.024, 0.155, 0.0)).norm(), 1e-15) << tip.transpose();
}

TEST(ForwardKinematics, WristPoseComposesOnTheLeft) {
  std::mt19937 rng(7);
  for (const std::string& name : testing::BundledHandNames()) {
    const HandModel model = LoadBundled(name);
    const Eigen::VectorXd q = testing::RandomPosture(model, &rng);
    const Eigen::Isometry3d X_WH = testing::RandomPose(&rng);
    const LinkPoses local = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
    const LinkPoses world = ForwardKinematics(model, X_WH, q);
    ASSERT_EQ(world.size(), model.links.size());
    const LinkPoses from_state = ForwardKinematics(model, HandState{X_WH, q});
    for (size_t i = 0; i < world.size(); ++i) EXPECT_TRUE(from_state[i].isApprox(world[i], 0.0));
    for (size_t i = 0; i < world.size(); ++i) {
      EXPECT_LT(((X_WH * local[i]).matrix() - world[i].matrix()).cwiseAbs().maxCoeff(), 1e-14) << name;
    }
  }
}

TEST(ForwardKinematics, MimicJointsFollowTheirMasters) {
  const HandModel model = LoadBundled("parallel_jaw");
  ASSERT_EQ(model.nq(), 1);
  Eigen::VectorXd q(1);
  q << 0.02;
  const Eigen::VectorXd theta = JointPositions(model, q);
  EXPECT_DOUBLE_EQ(theta[model.JointIndex("left_jaw_joint")], 0.02);
  EXPECT_DOUBLE_EQ(theta[model.JointIndex("right_jaw_joint")], 0.02);
  const LinkPoses X = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  EXPECT_NEAR(X[static_cast<size_t>(model.LinkIndex("left_jaw"))].translation().y(), 0.03, 1e-15);
  EXPECT_NEAR(X[static_cast<size_t>(model.LinkIndex("right_jaw"))].translation().y(), -0.03, 1e-15);

  const HandModel gripper = LoadBundled("adaptive_gripper_3f");
  Eigen::VectorXd q3 = gripper.open_posture;
  q3[gripper.QIndex("scissor_b")] = 0.2;
  const Eigen::VectorXd th = JointPositions(gripper, q3);
  EXPECT_DOUBLE_EQ(th[gripper.JointIndex("scissor_c")], -0.2);
  EXPECT_EQ(th.size(), static_cast<Eigen::Index>(gripper.joints.size()));
}

TEST(ForwardKinematics, BufferVersionEqualsAllocatingVersion) {
  const HandModel model = LoadBundled("softhand_like");
  std::mt19937 rng(3);
  LinkPoses buffer;
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = testing::RandomPosture(model, &rng);
    const Eigen::Isometry3d X_WH = testing::RandomPose(&rng);
    ForwardKinematics(model, X_WH, q, &buffer);
    const LinkPoses ref = ForwardKinematics(model, X_WH, q);
    for (size_t i = 0; i < ref.size(); ++i) EXPECT_TRUE(ref[i].isApprox(buffer[i], 0.0));
  }
}

TEST(ForwardKinematics, WrongLengthOrNonFiniteQThrows) {
  const HandModel model = LoadBundled("barrett_like");
  try {
    ForwardKinematics(model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(3));
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nq = 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vector of 3"), std::string::npos) << e.what();
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[2] = std::nan("");
  EXPECT_THROW(ForwardKinematics(model, Eigen::Isometry3d::Identity(), q), InputError);
}

TEST(ForwardKinematics, JointAxisInWorldIsTheChildFrameAxis) {
  const HandModel model = LoadBundled("anthropomorphic20");
  const LinkPoses X = ForwardKinematics(model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(20));
  Eigen::Vector3d a, o;
  JointAxisInWorld(model, X, model.JointIndex("index_j1"), &a, &o);
  EXPECT_LT((a - Eigen::Vector3d::UnitZ()).norm(), 1e-15);  // ab/adduction about the palm normal
  EXPECT_LT((o - Eigen::Vector3d(-0.024, 0.073, 0)).norm(), 1e-15);
  JointAxisInWorld(model, X, model.JointIndex("index_j2"), &a, &o);
  EXPECT_LT((a - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-15);  // flexion moves the finger towards -z
}

}  // namespace
}  // namespace graspq::kinematics
