// `graspq hand mjcf`: the written file loads in MuJoCo from disk with graspq's kinematics; bad
// models and options exit 2 naming what is wrong and write nothing.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "apps/cli_runner.h"
#include "graspq/kinematics/kinematics.h"
#include "scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using graspq::test_support::ScratchDir;
using graspq::testing::RunCli;

const std::string kGripper =
    std::string(GRASPQ_DATA_DIR) + "/hands/graspq_gripper_2f_description/urdf/gripper_2f.urdf";

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(HandMjcfCli, WritesAModelMujocoLoadsFromDiskWithGraspqKinematics) {
  const std::string out = ScratchDir() + "gripper_2f.xml";
  const auto r =
      RunCli("hand mjcf '" + kGripper + "' --pose 0.1,0.2,0.3,0.4,-0.5,0.6 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  char error[1000] = "";
  mjModel* m = mj_loadXML(out.c_str(), nullptr, error, sizeof(error));
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  const graspq::kinematics::HandModel hand = graspq::kinematics::LoadHand(kGripper);
  Eigen::VectorXd q =
      (graspq::kinematics::LowerLimits(hand) + graspq::kinematics::UpperLimits(hand)) / 2;
  const Eigen::VectorXd theta = graspq::kinematics::JointPositions(hand, q);
  for (size_t j = 0; j < hand.joints.size(); ++j) {
    if (hand.joints[j].movable()) {
      d->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, hand.joints[j].name.c_str())]] =
          theta[static_cast<Eigen::Index>(j)];
    }
  }
  mj_kinematics(m, d);
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  X_WH.linear() = (Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(-0.5, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  const graspq::kinematics::LinkPoses X = graspq::kinematics::ForwardKinematics(hand, X_WH, q);
  for (size_t l = 0; l < hand.links.size(); ++l) {
    const int b = mj_name2id(m, mjOBJ_BODY, hand.links[l].name.c_str());
    ASSERT_GE(b, 0) << hand.links[l].name;
    EXPECT_LT((Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]) -
               X[l].translation())
                  .norm(),
              1e-9);
  }
  mj_deleteData(d);
  mj_deleteModel(m);
  // The same text on stdout.
  const auto s = RunCli("hand mjcf '" + kGripper + "' --pose 0.1,0.2,0.3,0.4,-0.5,0.6");
  ASSERT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(s.out, Slurp(out));
}

TEST(HandMjcfCli, MujocoCompileErrorExits2NamingTheElementAndWritesNothing) {
  const std::string urdf = ScratchDir() + "cli_world_link.urdf";
  std::ofstream(urdf) << R"(<?xml version="1.0"?>
<robot name="bad">
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="world"/>
  <joint name="j" type="prismatic"><parent link="palm"/><child link="world"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
</robot>
)";
  const std::string out = ScratchDir() + "cli_world_link.xml";
  const auto r = RunCli("hand mjcf '" + urdf + "' --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("MuJoCo"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("link 'world'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(HandMjcfCli, BadOptionsExit2) {
  const auto pose = RunCli("hand mjcf '" + kGripper + "' --pose 1,2");
  EXPECT_EQ(pose.exit_code, 2);
  EXPECT_NE(pose.err.find("--pose"), std::string::npos) << pose.err;
  const auto density = RunCli("hand mjcf '" + kGripper + "' --density -1");
  EXPECT_EQ(density.exit_code, 2);
  EXPECT_NE(density.err.find("density"), std::string::npos) << density.err;
}

}  // namespace
