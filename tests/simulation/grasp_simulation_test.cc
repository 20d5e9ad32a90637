// The grasp-validation protocol on analytic cases: a symmetric parallel-jaw grasp of a box holds in
// every direction at μ = 0.5 and fails at μ = 0.01 (friction 2·μ·30 N below the 2 N weight); an open
// hand lets the object fall under gravity; results repeat exactly; bad inputs are refused.
#include <gtest/gtest.h>

#include <cmath>

#include "graspq/common/error.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/objects/primitives.h"
#include "graspq/simulation/grasp_simulation.h"

namespace {

using namespace graspq::simulation;
using graspq::kinematics::HandModel;

const std::string kJaw = std::string(GRASPQ_DATA_DIR) + "/hands/parallel_jaw/parallel_jaw.urdf";

// The hand points down (H = X rotated by π about x: the palm on top, as in a grasp from above). A 6 x 7 x 5
// cm box (1000 kg/m³: 0.21 kg, weight 2.06 N) is centred between the jaws (pads at y_H = ±0.045, from 1 mm
// to 51 mm below the palm), 5 mm from the palm.
Eigen::Isometry3d TopDown() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  return X;
}

// graspq's object as MuJoCo gets it: its surface and mass properties, at X_WO.
SimulationObject FromModel(const graspq::objects::ObjectModel& model, const std::string& name,
                           const Eigen::Vector3d& p_WO) {
  SimulationObject o;
  o.name = name;
  o.vertices_O = model.mesh().vertices;
  o.triangles = model.mesh().triangles;
  o.mass = model.mass_properties().mass;
  o.p_OCm = model.mass_properties().p_OCm;
  o.I_Cm_O = model.mass_properties().I_Cm_O;
  o.X_WO.translation() = p_WO;
  return o;
}

SimulationObject Box() {
  return FromModel(graspq::objects::MakeBox(Eigen::Vector3d(0.06, 0.07, 0.05)), "box 6x7x5 cm",
                   TopDown() * Eigen::Vector3d(0, 0, 0.03));
}

struct Fixture : ::testing::Test {
  HandModel hand = graspq::kinematics::LoadHand(kJaw);
  SimulationObject box = Box();
  GraspConfiguration grasp{TopDown(), hand.open_posture};
  MjcfCompiler compiler;
  SimulationOptions Short() const {
    SimulationOptions o;
    o.close_time = 0.3;
    o.settle_time = 0.1;
    o.test_time = 0.3;
    return o;
  }
};

TEST_F(Fixture, SymmetricBoxGraspHoldsInEveryDirection) {
  const SimulationResult r = SimulateGrasp(hand, box, {}, grasp, Short(), compiler);
  ASSERT_EQ(r.tests.size(), 6u);
  EXPECT_TRUE(r.success);
  EXPECT_NEAR(r.object_mass, 0.06 * 0.07 * 0.05 * 1000, 1e-9);
  for (const SimulationTest& t : r.tests) {
    EXPECT_TRUE(t.success) << t.name << " moved " << t.displacement << " m, " << t.rotation << " rad";
    EXPECT_LT(t.displacement, 2e-3) << t.name;
    EXPECT_NEAR(t.force_W.norm(), r.weight, 1e-12) << t.name;
    EXPECT_GE(t.object_contacts_at_end, 2) << t.name;
  }
  // The jaws closed onto the box: each jaw travelled (0.09 - 0.07)/2 = 0.01 m (give or take MuJoCo's
  // contact penetration), the box stayed centred. The actuator's 60 N drives q, the travel of both jaws
  // (the right one mimics the left 1:1): its virtual work 60·δq = (F_left + F_right)·δq, so each jaw
  // presses with 30 N.
  ASSERT_FALSE(r.joint_positions.empty());
  for (const auto& [name, q] : r.joint_positions) EXPECT_NEAR(q, 0.01, 1e-3) << name;
  EXPECT_LT(r.settle_displacement, 1e-3);
  double left = 0, right = 0;
  for (const SimContact& c : r.contacts) {
    const std::string other = c.body1 == kObjectBody ? c.body2 : c.body1;
    (other == "left_jaw" ? left : other == "right_jaw" ? right : left) += c.normal_force;
  }
  EXPECT_NEAR(left, 30.0, 0.5);
  EXPECT_NEAR(right, 30.0, 0.5);
  ASSERT_EQ(r.actuator_forces.size(), 1);
  EXPECT_DOUBLE_EQ(r.actuator_forces[0], 60.0);
  EXPECT_TRUE(r.warnings.empty());
}

TEST_F(Fixture, TheSameGraspWithFrictionOneHundredthFails) {
  SimulationOptions o = Short();
  o.friction = 0.01;  // friction capacity 2 · 0.01 · 30 N = 0.6 N < the 2.06 N test force
  const SimulationResult r = SimulateGrasp(hand, box, {}, grasp, o, compiler);
  EXPECT_FALSE(r.success);
  for (const SimulationTest& t : r.tests) {
    // Along the grip axis (±y) the actuator holds the box, and towards the palm (+z: the hand points down)
    // the palm stops it after the 5 mm gap; across the grip (±x) and away from the palm only friction does.
    const bool held = t.name == "+y" || t.name == "-y" || t.name == "+z";
    EXPECT_EQ(t.success, held) << t.name << " moved " << t.displacement << " m";
    if (!held) {
      EXPECT_GT(t.displacement, o.max_displacement) << t.name;
    }
    if (t.name == "+z") {
      EXPECT_NEAR(t.displacement, 0.005, 1e-3);
    }
  }
}

TEST_F(Fixture, AnOpenHandDropsTheObject) {
  SimulationOptions o = Short();
  o.close = false;
  o.tests = {"gravity"};
  const SimulationResult r = SimulateGrasp(hand, box, {}, grasp, o, compiler);
  ASSERT_EQ(r.tests.size(), 1u);
  EXPECT_FALSE(r.success);
  // Nothing touches the box: it falls freely for 0.3 s, g t²/2 = 0.441 m (Euler: 1 step of difference).
  EXPECT_NEAR(r.tests[0].displacement, 0.5 * 9.81 * 0.3 * 0.3, 0.01);
  EXPECT_EQ(r.tests[0].object_contacts_at_end, 0);
}

TEST_F(Fixture, SameInputsSameResult) {
  const SimulationResult a = SimulateGrasp(hand, box, {}, grasp, Short(), compiler);
  const SimulationResult b = SimulateGrasp(hand, box, {}, grasp, Short(), compiler);
  ASSERT_EQ(a.tests.size(), b.tests.size());
  for (std::size_t i = 0; i < a.tests.size(); ++i) {
    EXPECT_EQ(a.tests[i].displacement, b.tests[i].displacement);
    EXPECT_EQ(a.tests[i].rotation, b.tests[i].rotation);
  }
  EXPECT_EQ(a.X_WO_settled.matrix(), b.X_WO_settled.matrix());
  EXPECT_EQ(a.steps, b.steps);
}

TEST_F(Fixture, RefusesBadInput) {
  SimulationOptions o = Short();
  o.tests = {"+w"};
  EXPECT_THROW(SimulateGrasp(hand, box, {}, grasp, o, compiler), graspq::InputError);
  o = Short();
  o.condim = 5;
  EXPECT_THROW(SimulateGrasp(hand, box, {}, grasp, o, compiler), graspq::InputError);
  GraspConfiguration bad = grasp;
  bad.q_start = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(SimulateGrasp(hand, box, {}, bad, Short(), compiler), graspq::InputError);
  SimulationObject light = box;
  light.mass = 0;
  EXPECT_THROW(SimulateGrasp(hand, light, {}, grasp, Short(), compiler), graspq::InputError);
}

}  // namespace

namespace {

// A Barrett-like pre-shape from `graspq plan` (bundled cylinder r 30 mm on a table, seed 1, grasp 2): the
// spread at 1.40 rad turns fingers 1 and 2 so that their proximal links intersect each other and finger 3
// (the planner ignores self-collisions present in the pre-shape). Simulated from that pre-shape, the
// intersecting pairs are not collided (else MuJoCo pushes them apart and throws the object by metres), and
// the spread, a posture actuator (closing_sign 0), holds its start value instead of swinging under the
// fingers' reaction torques.
TEST(BarrettPreShape, OverlappingFingersDoNotThrowTheObjectAndTheSpreadHolds) {
  const HandModel hand =
      graspq::kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/barrett_like/barrett_like.urdf");
  const SimulationObject o =
      FromModel(graspq::objects::MakeCylinder(0.03, 0.1), "cylinder", Eigen::Vector3d(0, 0, 0.05));
  SimulationObstacle table;
  table.name = "table";
  GraspConfiguration grasp;
  grasp.X_WH.linear() = Eigen::Quaterniond(0.600232763067, 0.6595864047568674, 0.30046796817818683,
                                           0.33820911415829213).normalized().toRotationMatrix();
  grasp.X_WH.translation() = Eigen::Vector3d(-0.08633932009080368, 0.07466998540538834, 0.0943408455088406);
  grasp.q_start.resize(7);
  grasp.q_start << 0.8641965380061988, 0.2880655126687329, 0.15809209032243604, 0.05269736344081201,
      0.8264236450256331, 0.2754745483418777, 1.4020948479000526;
  SimulationOptions opt;
  opt.close_time = 0.3;
  opt.settle_time = 0.1;
  opt.test_time = 0.05;
  const MjcfCompiler compiler;
  const SimulationResult held = SimulateGrasp(hand, o, {table}, grasp, opt, compiler);
  EXPECT_GE(held.start_self_collisions.size(), 2u);
  EXPECT_LT(held.settle_displacement, 0.005);
  double spread = NAN;
  for (const auto& [name, q] : held.joint_positions) {
    if (name == "spread_1") spread = q;
  }
  EXPECT_NEAR(spread, 1.4020948479000526, 0.05);
  opt.hold_posture = false;
  const SimulationResult passive = SimulateGrasp(hand, o, {table}, grasp, opt, compiler);
  for (const auto& [name, q] : passive.joint_positions) {
    if (name == "spread_1") {
      EXPECT_GT(std::abs(q - 1.4020948479000526), 0.1) << "a passive spread swings";
    }
  }
}

}  // namespace
