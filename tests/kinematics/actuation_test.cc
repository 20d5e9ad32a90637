#include "graspq/kinematics/actuation.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::LoadBundled;

std::vector<int> Links(const HandModel& model, const std::vector<std::string>& names) {
  std::vector<int> out;
  for (const auto& n : names) out.push_back(model.LinkIndex(n));
  return out;
}

// Row/column of S by names: S(q of joint, actuator).
double S_at(const HandModel& model, const Eigen::MatrixXd& S, const std::string& joint, int actuator) {
  return S(model.QIndex(joint), actuator);
}

TEST(Actuation, AdaptiveGripperSynergyMatrixIsTheTransmission) {
  const HandModel model = LoadBundled("adaptive_gripper_3f");
  ASSERT_EQ(model.nq(), 10);
  ASSERT_EQ(model.na(), 4);
  const Eigen::MatrixXd S = ActuationSynergyMatrix(model);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(10, 4);
  const char* fingers[3] = {"finger_a", "finger_b", "finger_c"};
  const double ratios[3] = {1.0, 0.8, 0.6};
  for (int f = 0; f < 3; ++f) {
    for (int k = 0; k < 3; ++k) {
      expected(model.QIndex(std::string(fingers[f]) + "_j" + std::to_string(k + 1)), f) = ratios[k];
    }
  }
  expected(model.QIndex("scissor_b"), 3) = 1.0;  // scissor_c is its mimic: not in q
  EXPECT_EQ(S, expected) << S;
  EXPECT_THROW(model.QIndex("scissor_c"), InputError);
}

// Paper Fig. 3b: two contacts on each of three fingers, one actuator per finger.
TEST(Actuation, Fig3bPowerGraspActuationMatrix) {
  const HandModel model = LoadBundled("adaptive_gripper_3f");
  const std::vector<int> links = Links(model, {"finger_a_link1", "finger_a_link3", "finger_b_link2",
                                               "finger_b_link3", "finger_c_link1", "finger_c_link3"});
  Eigen::MatrixXd incidence(4, 6);
  incidence << 1, 1, 0, 0, 0, 0,  //
      0, 0, 1, 1, 0, 0,           //
      0, 0, 0, 0, 1, 1,           //
      0, 0, 1, 1, 1, 1;           // the scissor moves fingers b and c (c through the mimic)
  EXPECT_EQ(ActuatorContactIncidence(model, ActuationSynergyMatrix(model), links), incidence);
  // Grouped by actuator set ({a}, {b, scissor}, {c, scissor}): exactly the paper's matrix.
  const Eigen::MatrixXd A = ActuationMatrix(model, links);
  Eigen::MatrixXd expected(3, 6);
  expected << 1, 1, 0, 0, 0, 0,  //
      0, 0, 1, 1, 0, 0,          //
      0, 0, 0, 0, 1, 1;
  EXPECT_EQ(A, expected) << A;
  const ActuationGroups groups = GroupContactsByInputs(incidence);
  EXPECT_EQ(groups.inputs, (std::vector<std::vector<int>>{{0}, {1, 3}, {2, 3}}));
  const std::vector<std::string> labels = ContactFingerLabels(model, links);
  EXPECT_EQ(labels, (std::vector<std::string>{"finger_a", "finger_a", "finger_b", "finger_b", "finger_c",
                                              "finger_c"}));
}

// The same matrix for the anthropomorphic hand with one input per finger (thumb, index, middle).
TEST(Actuation, Fig3bWithPerFingerInputsOnTheAnthropomorphicHand) {
  const HandModel model = LoadBundled("anthropomorphic20");
  EXPECT_EQ(ActuationSynergyMatrix(model), Eigen::MatrixXd::Identity(20, 20));  // fully actuated
  Eigen::MatrixXd S_in = Eigen::MatrixXd::Zero(20, 3);
  for (int f = 0; f < 3; ++f) S_in.block(4 * f, f, 4, 1).setOnes();
  const std::vector<int> links = Links(model, {"thumb_link3", "thumb_link4", "index_link3", "index_link4",
                                               "middle_link3", "middle_link4"});
  Eigen::MatrixXd expected(3, 6);
  expected << 1, 1, 0, 0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 1, 1;
  EXPECT_EQ(ActuationMatrix(model, S_in, links), expected);
  // Fully actuated: M(joint, contact) = 1 for the joints proximal to the contact.
  const std::vector<int> two = Links(model, {"index_link3", "palm"});
  const Eigen::MatrixXd M = ActuatorContactIncidence(model, ActuationSynergyMatrix(model), two);
  ASSERT_EQ(M.rows(), 20);
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(M(k, 0), (k >= 4 && k <= 6) ? 1.0 : 0.0) << k;  // index j1..j3 move link3
    EXPECT_EQ(M(k, 1), 0.0);
  }
  // ... and A has one group for link3 and a zero column for the palm.
  EXPECT_EQ(ActuationMatrix(model, two), (Eigen::MatrixXd(1, 2) << 1, 0).finished());
  // Contacts on different links of a fully actuated hand are independent: A = I, so Q_U = Q_F.
  const std::vector<int> six = Links(model, {"thumb_link3", "thumb_link4", "index_link3", "index_link4",
                                             "middle_link3", "middle_link4"});
  EXPECT_EQ(ActuationMatrix(model, six), Eigen::MatrixXd::Identity(6, 6));
  // Two contacts on one link share its joints: one group.
  EXPECT_EQ(ActuationMatrix(model, Links(model, {"index_link4", "index_link4"})), Eigen::MatrixXd::Ones(1, 2));
}

// Every contact an input reaches is in exactly one group; equal incidence columns share a group.
TEST(Actuation, GroupsPartitionTheReachedContacts) {
  Eigen::MatrixXd M(3, 5);
  M << 1, 0, 1, 0, 0,  //
      1, 1, 1, 0, 0,   //
      0, 1, 0, 0, 1;
  const ActuationGroups g = GroupContactsByInputs(M);
  Eigen::MatrixXd expected(3, 5);
  expected << 1, 0, 1, 0, 0,  //
      0, 1, 0, 0, 0,          //
      0, 0, 0, 0, 1;
  EXPECT_EQ(g.matrix, expected);
  EXPECT_EQ(g.inputs, (std::vector<std::vector<int>>{{0, 1}, {1, 2}, {2}}));
  EXPECT_EQ(GroupContactsByInputs(Eigen::MatrixXd::Zero(2, 3)).matrix.rows(), 0);
}

TEST(Actuation, BarrettSpreadAndCoupling) {
  const HandModel model = LoadBundled("barrett_like");
  ASSERT_EQ(model.nq(), 7);
  const Eigen::MatrixXd S = ActuationSynergyMatrix(model);
  ASSERT_EQ(S.cols(), 4);
  for (int f = 0; f < 3; ++f) {
    const std::string n = "finger_" + std::to_string(f + 1);
    EXPECT_EQ(S_at(model, S, n + "_j1", f), 1.0);
    EXPECT_NEAR(S_at(model, S, n + "_j2", f), 1.0 / 3.0, 1e-16);
    EXPECT_EQ(S.col(f).cwiseAbs().sum(), 1.0 + S_at(model, S, n + "_j2", f));
  }
  EXPECT_EQ(S_at(model, S, "spread_1", 3), 1.0);
  EXPECT_EQ(S.col(3).cwiseAbs().sum(), 1.0);
  const Eigen::MatrixXd A = ActuationMatrix(model, Links(model, {"finger_1_distal", "finger_2_proximal",
                                                                 "finger_3_distal", "palm"}));
  // Incidence rows f1, f2, f3, spread: the spread moves fingers 1 and 2 (2 through the mimic), not the
  // fixed finger 3; grouped by actuator set: {f1, spread}, {f2, spread}, {f3}, palm unreached.
  Eigen::MatrixXd expected(3, 4);
  expected << 1, 0, 0, 0,  //
      0, 1, 0, 0,          //
      0, 0, 1, 0;
  EXPECT_EQ(A, expected) << A;
}

TEST(Actuation, ParallelJawOneActuatorBothJaws) {
  const HandModel model = LoadBundled("parallel_jaw");
  EXPECT_EQ(ActuationSynergyMatrix(model), Eigen::MatrixXd::Ones(1, 1));
  const Eigen::MatrixXd A = ActuationMatrix(model, Links(model, {"left_jaw", "right_jaw"}));
  EXPECT_EQ(A, Eigen::MatrixXd::Ones(1, 2));
  EXPECT_EQ(EffortLimits(model)[0], 60.0);
}

TEST(Actuation, SoftHandSingleSynergyDrivesAllFingers) {
  const HandModel model = LoadBundled("softhand_like");
  ASSERT_EQ(model.nq(), 19);
  ASSERT_EQ(model.na(), 1);
  const Eigen::MatrixXd S = ActuationSynergyMatrix(model);
  EXPECT_NEAR(S.col(0).norm(), 1.0, 1e-15);
  EXPECT_LT((S - SynergyMatrix(model, "soft_synergy", 1)).norm(), 1e-15);
  EXPECT_EQ(S_at(model, S, "middle_j1", 0), 0.0);  // passive ab/adduction
  for (const char* f : {"thumb", "index", "middle", "ring", "little"}) {
    EXPECT_GT(S_at(model, S, std::string(f) + "_j2", 0), 0.0) << f;
  }
  const Eigen::MatrixXd A = ActuationMatrix(model, Links(model, {"thumb_link3", "index_link4", "middle_link2",
                                                                 "little_link3", "palm"}));
  Eigen::MatrixXd expected(1, 5);
  expected << 1, 1, 1, 1, 0;
  EXPECT_EQ(A, expected);
}

TEST(Actuation, ClosingVelocityIsAdaptive) {
  const HandModel model = LoadBundled("adaptive_gripper_3f");
  const Eigen::VectorXd q = model.open_posture;
  std::vector<bool> blocked(10, false);
  const Eigen::VectorXd free = ClosingVelocity(model, q, blocked);
  EXPECT_EQ(free[model.QIndex("finger_a_j1")], 1.0);
  EXPECT_EQ(free[model.QIndex("finger_b_j2")], 0.8);
  EXPECT_EQ(free[model.QIndex("scissor_b")], 0.0);  // the scissor does not close
  blocked[static_cast<size_t>(model.QIndex("finger_a_j1"))] = true;
  const Eigen::VectorXd v = ClosingVelocity(model, q, blocked);
  EXPECT_EQ(v[model.QIndex("finger_a_j1")], 0.0);
  EXPECT_EQ(v[model.QIndex("finger_a_j2")], 0.8);  // distal joints keep closing
  EXPECT_EQ(v[model.QIndex("finger_a_j3")], 0.6);
  EXPECT_EQ(v[model.QIndex("finger_b_j1")], 1.0);
  // A joint at its upper limit is blocked too.
  Eigen::VectorXd q2 = q;
  q2[model.QIndex("finger_b_j2")] = UpperLimits(model)[model.QIndex("finger_b_j2")];
  const Eigen::VectorXd v2 = ClosingVelocity(model, q2, std::vector<bool>(10, false));
  EXPECT_EQ(v2[model.QIndex("finger_b_j2")], 0.0);
  EXPECT_EQ(v2[model.QIndex("finger_b_j3")], 0.6);
  // Only the selected actuators close.
  const Eigen::VectorXd v3 = ClosingVelocity(model, q, std::vector<bool>(10, false), {false, true, false, false});
  EXPECT_EQ(v3[model.QIndex("finger_a_j1")], 0.0);
  EXPECT_EQ(v3[model.QIndex("finger_b_j1")], 1.0);
  EXPECT_THROW(ClosingVelocity(model, q, std::vector<bool>(3, false)), InputError);
}

TEST(Actuation, NonAdaptiveActuatorStopsWhenBlocked) {
  const HandModel model = LoadBundled("parallel_jaw");
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(1);
  EXPECT_EQ(ClosingVelocity(model, q, {false})[0], 1.0);
  EXPECT_EQ(ClosingVelocity(model, q, {true})[0], 0.0);
  const HandModel anthro = LoadBundled("anthropomorphic20");
  const Eigen::VectorXd v = ClosingVelocity(anthro, anthro.open_posture, std::vector<bool>(20, false));
  EXPECT_EQ(v[anthro.QIndex("thumb_j1")], -1.0);  // thumb rotates into opposition
  EXPECT_EQ(v[anthro.QIndex("index_j1")], 0.0);   // ab/adduction does not close
  EXPECT_EQ(v[anthro.QIndex("index_j2")], 1.0);
}

TEST(Actuation, WrongSizesThrow) {
  const HandModel model = LoadBundled("barrett_like");
  EXPECT_THROW(ActuationMatrix(model, Eigen::MatrixXd::Zero(3, 2), {1}), InputError);
  EXPECT_THROW(ActuatorContactIncidence(model, Eigen::MatrixXd::Zero(3, 2), {1}), InputError);
  EXPECT_THROW(ActuationMatrix(model, {99}), InputError);
  EXPECT_THROW(ContactFingerLabels(model, {-2}), InputError);
}

}  // namespace
}  // namespace graspq::kinematics
