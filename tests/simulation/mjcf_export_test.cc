// ExportMjcf + CompileMjcf: every bundled hand loads in MuJoCo, and MuJoCo's kinematics
// (mj_kinematics, an independent implementation) equal graspq's ForwardKinematics; mimic
// equalities, actuator transmissions, geometry placement and compile errors naming the generated
// element.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/kinematics/kinematics.h"
#include "graspq/objects/mesh_io.h"
#include "graspq/simulation/mjcf_export.h"
#include "graspq/simulation/mujoco_model.h"
#include "scratch_dir.h"

namespace graspq::simulation {
namespace {

namespace fs = std::filesystem;
using kinematics::HandModel;
using test_support::ScratchDir;

// Every URDF under data/hands (the bundled hands, including the ROS-style package).
std::vector<std::string> BundledHandUrdfs() {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(std::string(GRASPQ_DATA_DIR) + "/hands")) {
    if (e.is_regular_file() && e.path().extension() == ".urdf") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::VectorXd RandomPosture(const HandModel& hand, std::mt19937* rng) {
  Eigen::VectorXd q(hand.nq());
  const Eigen::VectorXd lo = kinematics::LowerLimits(hand), hi = kinematics::UpperLimits(hand);
  for (int k = 0; k < hand.nq(); ++k) {
    const double a = std::isfinite(lo[k]) ? lo[k] : -M_PI, b = std::isfinite(hi[k]) ? hi[k] : M_PI;
    q[k] = std::uniform_real_distribution<double>(a, b)(*rng);
  }
  return q;
}

Eigen::Isometry3d RandomPose(std::mt19937* rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(n(*rng), n(*rng), n(*rng), n(*rng)).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(n(*rng), n(*rng), n(*rng)) * 0.3;
  return X;
}

int Id(const mjModel* m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  EXPECT_GE(id, 0) << "no MuJoCo object '" << name << "'";
  return id;
}

// Sets MuJoCo's qpos to graspq's full joint positions θ (every movable joint, mimic joints
// included).
void SetJointPositions(const HandModel& hand, const mjModel* m, mjData* d,
                       const Eigen::VectorXd& theta) {
  for (size_t j = 0; j < hand.joints.size(); ++j) {
    if (!hand.joints[j].movable()) continue;
    d->qpos[m->jnt_qposadr[Id(m, mjOBJ_JOINT, hand.joints[j].name)]] =
        theta[static_cast<Eigen::Index>(j)];
  }
}

Eigen::Isometry3d Pose(const mjtNum* xpos, const mjtNum* xmat) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    X.translation()[r] = xpos[r];
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = xmat[3 * r + c];
  }
  return X;
}

class BundledHand : public ::testing::TestWithParam<std::string> {};

TEST(MjcfExport, FindsEveryBundledHand) { EXPECT_GE(BundledHandUrdfs().size(), 6u); }

// Body poses of mj_kinematics at 20 seeded postures within the limits (and seeded wrist poses)
// equal graspq's ForwardKinematics to 1e-9 m and 1e-9 in every rotation-matrix entry.
void ExpectForwardKinematicsEqual(const HandModel& hand) {
  std::mt19937 rng(1234);
  MjcfOptions options;
  MjModelPtr model;
  MjDataPtr data;
  double max_dp = 0, max_dr = 0;
  for (int trial = 0; trial < 20; ++trial) {
    if (trial % 5 == 0) {  // 4 wrist poses (the first the identity) x 5 postures
      options.X_WH = trial == 0 ? Eigen::Isometry3d::Identity() : RandomPose(&rng);
      model = CompileMjcf(ExportMjcf(hand, options));
      data = MakeData(*model);
      ASSERT_EQ(model->nbody, static_cast<int>(hand.links.size()) + 1);
    }
    const Eigen::VectorXd q = RandomPosture(hand, &rng);
    SetJointPositions(hand, model.get(), data.get(), kinematics::JointPositions(hand, q));
    mj_kinematics(model.get(), data.get());
    const kinematics::LinkPoses X_WL = kinematics::ForwardKinematics(hand, options.X_WH, q);
    for (size_t l = 0; l < hand.links.size(); ++l) {
      const int b = Id(model.get(), mjOBJ_BODY, hand.links[l].name);
      const Eigen::Isometry3d X = Pose(data->xpos + 3 * b, data->xmat + 9 * b);
      const double dp = (X.translation() - X_WL[l].translation()).cwiseAbs().maxCoeff();
      const double dr = (X.linear() - X_WL[l].linear()).cwiseAbs().maxCoeff();
      EXPECT_LT(dp, 1e-9) << hand.name << " link " << hand.links[l].name << " trial " << trial;
      EXPECT_LT(dr, 1e-9) << hand.name << " link " << hand.links[l].name << " trial " << trial;
      max_dp = std::max(max_dp, dp);
      max_dr = std::max(max_dr, dr);
    }
  }
  // The measured agreement, in the XML report (--gtest_output=xml).
  auto sci = [](double v) {
    std::ostringstream o;
    o << std::scientific << std::setprecision(2) << v;
    return o.str();
  };
  ::testing::Test::RecordProperty("max_position_error_m", sci(max_dp));
  ::testing::Test::RecordProperty("max_rotation_entry_error", sci(max_dr));
}

// Collision geoms sit where graspq puts them: primitives by pose and size; meshes by their vertices
// in world (MuJoCo re-centres meshes and stores vertices as float: 1e-6 m).
void ExpectGeometryPlaced(const HandModel& hand) {
  std::mt19937 rng(99);
  const Eigen::Isometry3d X_WH = RandomPose(&rng);
  MjcfOptions options;
  options.X_WH = X_WH;
  const MjModelPtr model = CompileMjcf(ExportMjcf(hand, options));
  const MjDataPtr data = MakeData(*model);
  const Eigen::VectorXd q = RandomPosture(hand, &rng);
  SetJointPositions(hand, model.get(), data.get(), kinematics::JointPositions(hand, q));
  mj_kinematics(model.get(), data.get());
  const kinematics::LinkPoses X_WL = kinematics::ForwardKinematics(hand, X_WH, q);
  int geoms = 0;
  for (size_t l = 0; l < hand.links.size(); ++l) {
    for (size_t k = 0; k < hand.links[l].collisions.size(); ++k) {
      const kinematics::CollisionShape& s = hand.links[l].collisions[k];
      const int g =
          Id(model.get(), mjOBJ_GEOM, hand.links[l].name + ":collision:" + std::to_string(k));
      ++geoms;
      const Eigen::Isometry3d X_WG = X_WL[l] * s.X_LG;
      const Eigen::Isometry3d X = Pose(data->geom_xpos + 3 * g, data->geom_xmat + 9 * g);
      if (s.type != kinematics::ShapeType::kMesh) {
        EXPECT_LT((X.translation() - X_WG.translation()).norm(), 1e-9) << s.source;
        EXPECT_LT((X.linear() - X_WG.linear()).cwiseAbs().maxCoeff(), 1e-9) << s.source;
        const double* size = model->geom_size + 3 * g;
        if (s.type == kinematics::ShapeType::kBox) {
          EXPECT_NEAR(size[0], s.box_size.x() / 2, 1e-15);
          EXPECT_NEAR(size[1], s.box_size.y() / 2, 1e-15);
          EXPECT_NEAR(size[2], s.box_size.z() / 2, 1e-15);
        } else {
          EXPECT_NEAR(size[0], s.radius, 1e-15);
          if (s.type == kinematics::ShapeType::kCylinder) {
            EXPECT_NEAR(size[1], s.length / 2, 1e-15);
          }
        }
        continue;
      }
      std::vector<Eigen::Vector3d> expected;
      for (const Eigen::Vector3d& p : objects::ReadPolygonSoup(s.mesh_file).points) {
        expected.push_back(X_WG * p.cwiseProduct(s.mesh_scale));
      }
      const int mesh = model->geom_dataid[g];
      ASSERT_GE(mesh, 0);
      const int n = model->mesh_vertnum[mesh];
      EXPECT_GE(n, 4);
      double worst = 0;
      for (int v = 0; v < n; ++v) {
        const float* f = model->mesh_vert + 3 * (model->mesh_vertadr[mesh] + v);
        const Eigen::Vector3d p_W = X * Eigen::Vector3d(f[0], f[1], f[2]);
        double best = INFINITY;
        for (const Eigen::Vector3d& e : expected) best = std::min(best, (e - p_W).norm());
        worst = std::max(worst, best);
      }
      EXPECT_LT(worst, 1e-6) << s.source;
    }
  }
  EXPECT_EQ(geoms, model->ngeom);
}

// The mimic equality constraint is graspq's coupling: its residual (efc_pos) is 0 at graspq's θ(q),
// equals a perturbation of the mimic joint, and MuJoCo's dynamics pull a perturbed mimic back onto
// θ_mimic = multiplier·θ_master + offset.
void ExpectMimicsFollow(const HandModel& hand) {
  MjcfOptions options;
  options.gravity.setZero();
  options.joint_damping = 0.01;
  options.joint_armature = 1e-4;
  const MjModelPtr model = CompileMjcf(ExportMjcf(hand, options));
  const MjDataPtr data = MakeData(*model);
  int mimics = 0;
  for (const kinematics::Joint& j : hand.joints) mimics += j.is_mimic() ? 1 : 0;
  int linkages = 0;
  for (const kinematics::Actuator& a : hand.actuators) {
    if (!a.adaptive)
      linkages += std::max(0, static_cast<int>((a.ratios.array() != 0.0).count()) - 1);
  }
  ASSERT_EQ(model->neq, mimics + linkages);
  if (mimics == 0) {
    GTEST_SKIP() << hand.name << " has no mimic joint";
  }
  std::mt19937 rng(7);
  const Eigen::VectorXd q = RandomPosture(hand, &rng);
  const Eigen::VectorXd theta = kinematics::JointPositions(hand, q);
  SetJointPositions(hand, model.get(), data.get(), theta);
  mj_forward(model.get(), data.get());
  for (int i = 0; i < data->nefc; ++i) {
    if (data->efc_type[i] == mjCNSTR_EQUALITY) {
      EXPECT_LT(std::abs(data->efc_pos[i]), 1e-12);
    }
  }
  // Perturb every mimic joint by +0.05: the residual of its constraint is +0.05.
  Eigen::VectorXd perturbed = theta;
  for (size_t j = 0; j < hand.joints.size(); ++j) {
    if (hand.joints[j].is_mimic()) perturbed[static_cast<Eigen::Index>(j)] += 0.05;
  }
  SetJointPositions(hand, model.get(), data.get(), perturbed);
  mj_forward(model.get(), data.get());
  int rows = 0;
  for (int i = 0; i < data->nefc; ++i) {
    if (data->efc_type[i] != mjCNSTR_EQUALITY) continue;
    const std::string name = mj_id2name(model.get(), mjOBJ_EQUALITY, data->efc_id[i]);
    if (name.rfind("mimic:", 0) != 0) continue;
    EXPECT_NEAR(data->efc_pos[i], 0.05, 1e-12) << name;
    ++rows;
  }
  EXPECT_EQ(rows, mimics);
  for (int step = 0; step < 1000; ++step) mj_step(model.get(), data.get());  // 2 s
  for (const kinematics::Joint& j : hand.joints) {
    if (!j.is_mimic()) continue;
    const double mimic = data->qpos[model->jnt_qposadr[Id(model.get(), mjOBJ_JOINT, j.name)]];
    const double master =
        data->qpos[model->jnt_qposadr[Id(model.get(), mjOBJ_JOINT, hand.QName(j.q_index))]];
    EXPECT_LT(std::abs(mimic - (j.multiplier * master + j.offset)), 1e-4)
        << hand.name << " " << j.name;
  }
}

TEST_P(BundledHand, ForwardKinematicsEqualGraspq) {
  ExpectForwardKinematicsEqual(kinematics::LoadHand(GetParam()));
}
TEST_P(BundledHand, CollisionGeometryIsPlacedLikeGraspq) {
  ExpectGeometryPlaced(kinematics::LoadHand(GetParam()));
}
TEST_P(BundledHand, MimicJointsFollowTheirMaster) {
  ExpectMimicsFollow(kinematics::LoadHand(GetParam()));
}

// Actuator transmissions: the joint torque per unit of control (actuator_moment) is the actuator's
// ratios (adaptive) or ratios/|ratios|² (rigid linkage), graspq's statics' transmission; the
// control and force ranges are ±effort.
TEST_P(BundledHand, ActuatorsHaveTheSidecarTransmissionAndEfforts) {
  const HandModel hand = kinematics::LoadHand(GetParam());
  const MjModelPtr model = CompileMjcf(ExportMjcf(hand));
  const MjDataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  for (const kinematics::Actuator& a : hand.actuators) {
    const int u = Id(model.get(), mjOBJ_ACTUATOR, a.name);
    const Eigen::VectorXd t =
        a.adaptive ? a.ratios : Eigen::VectorXd(a.ratios / a.ratios.squaredNorm());
    for (size_t j = 0; j < hand.joints.size(); ++j) {
      const kinematics::Joint& joint = hand.joints[j];
      if (!joint.movable()) continue;
      const int dof = model->jnt_dofadr[Id(model.get(), mjOBJ_JOINT, joint.name)];
      const double expected = joint.is_mimic() ? 0.0 : t[joint.q_index];
      EXPECT_NEAR(data->actuator_moment[u * model->nv + dof], expected, 1e-15)
          << a.name << " " << joint.name;
    }
    if (std::isfinite(a.effort)) {
      EXPECT_EQ(model->actuator_ctrllimited[u], 1);
      EXPECT_EQ(model->actuator_ctrlrange[2 * u], -a.effort);
      EXPECT_EQ(model->actuator_ctrlrange[2 * u + 1], a.effort);
      EXPECT_EQ(model->actuator_forcerange[2 * u + 1], a.effort);
    } else {
      EXPECT_EQ(model->actuator_ctrllimited[u], 0);
    }
  }
  // Self-collision: a contact is possible exactly for graspq's pairs (MuJoCo excludes by body
  // pair).
  int excluded = 0;
  for (size_t a = 0; a < hand.links.size(); ++a) {
    for (size_t b = a + 1; b < hand.links.size(); ++b) {
      if (!hand.links[a].collisions.empty() && !hand.links[b].collisions.empty()) ++excluded;
    }
  }
  EXPECT_EQ(model->nexclude, excluded - static_cast<int>(hand.self_collision_pairs.size()));
}

INSTANTIATE_TEST_SUITE_P(AllBundledHands, BundledHand, ::testing::ValuesIn(BundledHandUrdfs()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return fs::path(info.param).stem().string();
                         });

std::string WriteUrdf(const std::string& name, const std::string& body) {
  const std::string path = ScratchDir() + name;
  std::ofstream(path) << "<?xml version=\"1.0\"?>\n<robot name=\"bad\">\n" << body << "</robot>\n";
  return path;
}

// A model graspq accepts but MuJoCo rejects: a link called 'world' clashes with MuJoCo's world
// body. The error names MuJoCo's complaint and the graspq element of the generated line.
TEST(MjcfExport, CompileErrorNamesTheGeneratedElement) {
  const std::string urdf = WriteUrdf("world_link.urdf", R"(
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="world"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="palm"/><child link="world"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)");
  const HandModel hand = kinematics::LoadHand(urdf);
  try {
    CompileMjcf(ExportMjcf(hand));
    FAIL() << "MuJoCo accepted a body called 'world'";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("could not compile the MJCF of hand 'bad'"), std::string::npos) << what;
    EXPECT_NE(what.find("generated element at line"), std::string::npos) << what;
    EXPECT_NE(what.find("link 'world'"), std::string::npos) << what;
  }
}

TEST(MjcfExport, FlatMeshIsRefusedNamingTheElement) {
  const std::string dir = ScratchDir();
  std::ofstream(dir + "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  const std::string urdf = WriteUrdf("tri_mesh.urdf", R"(
  <link name="palm"><collision><geometry><mesh filename="tri.obj"/></geometry></collision></link>
)");
  const HandModel hand = kinematics::LoadHand(urdf);
  try {
    ExportMjcf(hand);
    FAIL() << "a 3-point mesh was exported";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("link 'palm' <collision>"), std::string::npos) << what;
    EXPECT_NE(what.find("tri.obj"), std::string::npos) << what;
    EXPECT_NE(what.find("at least 4 points"), std::string::npos) << what;
  }
}

TEST(MjcfExport, OptionsAreValidated) {
  MjcfOptions o;
  o.density = 0;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.timestep = -1;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.joint_damping = std::nan("");
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_NO_THROW(MjcfOptions{}.Validate());
}

// A rigid (non-adaptive) linkage over two joints becomes an equality coupling about the open
// posture.
TEST(MjcfExport, RigidLinkageCouplesItsJoints) {
  const std::string dir = ScratchDir();
  const std::string urdf = WriteUrdf("linkage.urdf", R"(
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.02"/></geometry></collision></link>
  <link name="a"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="b"><collision><geometry><sphere radius="0.01"/></geometry></collision></link>
  <joint name="ja" type="revolute"><parent link="palm"/><child link="a"/><origin xyz="0 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="jb" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0 0.05"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
)");
  std::ofstream(dir + "linkage.actuation.yaml")
      << "format: graspq-actuation/1\nactuators:\n  - {name: m, ratios: {ja: 1, jb: 0.5}, effort: "
         "2, adaptive: false}\n"
      << "open_posture: {ja: 0.2, jb: 0.3}\n";
  const HandModel hand = kinematics::LoadHand(urdf);
  const MjModelPtr model = CompileMjcf(ExportMjcf(hand));
  ASSERT_EQ(model->neq, 1);
  const MjDataPtr data = MakeData(*model);
  // On the linkage through the open posture (0.2, 0.3) with direction (1, 0.5): residual 0; off it,
  // the offset.
  data->qpos[0] = 0.2 + 0.4;
  data->qpos[1] = 0.3 + 0.2;
  mj_forward(model.get(), data.get());
  ASSERT_EQ(data->efc_type[0], mjCNSTR_EQUALITY);
  EXPECT_NEAR(data->efc_pos[0], 0.0, 1e-12);
  data->qpos[1] += 0.1;
  mj_forward(model.get(), data.get());
  EXPECT_NEAR(data->efc_pos[0], 0.1, 1e-12);
  EXPECT_NEAR(data->actuator_moment[0], 1.0 / 1.25, 1e-15);
  EXPECT_NEAR(data->actuator_moment[1], 0.5 / 1.25, 1e-15);
}

// What the bundled hands lack: a continuous joint with a non-unit axis and rotated origins, a mimic
// of a mimic (chain composed with offsets), a prismatic joint along a skew axis, a link without
// geometry behind a fixed joint, and a mesh mirrored by a negative <mesh scale>.
TEST(MjcfExport, ContinuousJointsMimicChainsAndMirroredMeshes) {
  const std::string stl = std::string(GRASPQ_DATA_DIR) +
                          "/hands/graspq_gripper_2f_description/meshes/collision/proximal.stl";
  const std::string urdf = WriteUrdf("kitchen_sink.urdf", R"(
  <link name="palm"><collision><geometry><box size="0.1 0.08 0.02"/></geometry></collision></link>
  <link name="a"><collision><origin xyz="0.01 0 0" rpy="0.1 0.2 0.3"/><geometry><sphere radius="0.01"/></geometry></collision></link>
  <link name="b"><collision><origin xyz="0 0 0.02" rpy="1.2 0 -0.4"/><geometry><cylinder radius="0.008" length="0.04"/></geometry></collision></link>
  <link name="c"><collision><origin xyz="0.003 0 0.01" rpy="0 0.5 0"/><geometry><mesh filename=")" + stl +
                                                          R"(" scale="0.001 -0.001 0.001"/></geometry></collision></link>
  <link name="d"/>
  <link name="e"><collision><geometry><box size="0.01 0.02 0.03"/></geometry></collision></link>
  <joint name="spin" type="continuous"><parent link="palm"/><child link="a"/>
    <origin xyz="0.02 -0.01 0.03" rpy="0.3 -0.2 0.9"/><axis xyz="0.3 0.4 0.5"/></joint>
  <joint name="m1" type="revolute"><parent link="a"/><child link="b"/><origin xyz="0 0.02 0.01" rpy="0 0 0.5"/>
    <axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/><mimic joint="spin" multiplier="0.5" offset="0.1"/></joint>
  <joint name="m2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="0 0 0.04"/>
    <axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/><mimic joint="m1" multiplier="-2" offset="0.05"/></joint>
  <joint name="slide" type="prismatic"><parent link="palm"/><child link="d"/><origin xyz="-0.03 0 0" rpy="0.2 0.1 0"/>
    <axis xyz="0 1 1"/><limit lower="-0.02" upper="0.05" effort="3" velocity="1"/></joint>
  <joint name="weld" type="fixed"><parent link="d"/><child link="e"/><origin xyz="0 0 0.02" rpy="0 0.7 0"/></joint>
)");
  const HandModel hand = kinematics::LoadHand(urdf);
  ASSERT_EQ(hand.nq(), 2);
  ExpectForwardKinematicsEqual(hand);
  ExpectGeometryPlaced(hand);
  ExpectMimicsFollow(hand);
}

}  // namespace
}  // namespace graspq::simulation
