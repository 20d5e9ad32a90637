#include "graspq/experiments/hand_candidates.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/kinematics/urdf_loader.h"

namespace graspq::experiments {
namespace {

TEST(HandCandidatesTest, ReproducesThePlannersEvaluation) {
  const kinematics::HandModel hand =
      kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf");
  const objects::ObjectModel object = LoadObjectSpec("cylinder:0.03x0.1");
  planner::PlanningScene scene;  // floating object at the origin
  planner::PlannerOptions options;
  options.threads = 1;
  const planner::PlanningContext ctx(hand, object, scene, options);
  int with_contacts = 0, compared_q = 0;
  for (std::uint64_t i = 0; i < 40 && with_contacts < 4; ++i) {
    const planner::GraspSample s = ctx.Sample(i);
    const planner::CandidateEvaluation ref = ctx.Evaluate(s);
    HandConfiguration c;
    c.X_WH = s.X_WH;
    c.activation = s.activation;
    const HandEvaluation e = EvaluateHandConfiguration(ctx, hand, object, scene, options, c, false);
    ASSERT_EQ(e.closing_status, planner::ClosingStatusName(ref.closing.status)) << i;
    ASSERT_EQ(e.contacts.size(), ref.closing.contacts.size()) << i;
    if (!ref.model) {
      EXPECT_FALSE(e.measures.has_value());
      continue;
    }
    ++with_contacts;
    ASSERT_TRUE(e.measures.has_value());
    const planner::GraspMeasures m = planner::ComputeMeasures(*ref.model, options.scoring, false);
    EXPECT_EQ(e.measures->q_u.value, m.q_u.value) << i;
    EXPECT_EQ(e.measures->q_f.value, m.q_f.value) << i;
    EXPECT_EQ(e.measures->q_s.value, m.q_s.value) << i;
    // The closed posture given as joint values (no closing) gives the same contacts and measures.
    HandConfiguration q;
    q.X_WH = ref.closing.X_WH;
    q.q = ref.closing.q;
    q.close = false;
    const HandEvaluation eq = EvaluateHandConfiguration(ctx, hand, object, scene, options, q, false);
    if (eq.contacts.size() == ref.closing.contacts.size()) {
      ++compared_q;
      EXPECT_NEAR(eq.measures->q_u.value, m.q_u.value, 1e-9 * (1 + m.q_u.value)) << i;
    }
  }
  EXPECT_GE(with_contacts, 1);
  EXPECT_GE(compared_q, 1);
}

TEST(HandCandidatesTest, BadConfigurationsThrow) {
  const kinematics::HandModel hand =
      kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf");
  const objects::ObjectModel object = LoadObjectSpec("sphere:0.03");
  planner::PlanningScene scene;
  planner::PlannerOptions options;
  const planner::PlanningContext ctx(hand, object, scene, options);
  HandConfiguration none;
  EXPECT_THROW(EvaluateHandConfiguration(ctx, hand, object, scene, options, none, false), InputError);
  HandConfiguration both;
  both.q = Eigen::VectorXd::Zero(hand.nq());
  both.activation = Eigen::VectorXd::Zero(ctx.preshape().dimension());
  EXPECT_THROW(EvaluateHandConfiguration(ctx, hand, object, scene, options, both, false), InputError);
  HandConfiguration wrong;
  wrong.activation = Eigen::VectorXd::Zero(ctx.preshape().dimension() + 1);
  EXPECT_THROW(EvaluateHandConfiguration(ctx, hand, object, scene, options, wrong, false), InputError);
  // Far away from the object: no contact.
  HandConfiguration far;
  far.X_WH.translation() = Eigen::Vector3d(1, 1, 1);
  far.q = hand.open_posture;
  const HandEvaluation e = EvaluateHandConfiguration(ctx, hand, object, scene, options, far, false);
  EXPECT_EQ(e.status, "no_contact");
  EXPECT_FALSE(e.measures.has_value());
}

}  // namespace
}  // namespace graspq::experiments
