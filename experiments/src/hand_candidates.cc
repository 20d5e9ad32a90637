#include "graspq/experiments/hand_candidates.h"

#include <chrono>

#include "graspq/common/error.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/scoring.h"

namespace graspq::experiments {

HandEvaluation EvaluateHandConfiguration(const planner::PlanningContext& context,
                                         const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                         const planner::PlanningScene& scene, const planner::PlannerOptions& options,
                                         const HandConfiguration& config, bool robustness) {
  const auto t0 = std::chrono::steady_clock::now();
  GRASPQ_THROW_UNLESS(config.q.has_value() != config.activation.has_value(),
                      "hand candidate: give exactly one of joint values q and pre-shape activation");
  HandEvaluation e;
  if (config.activation) {
    GRASPQ_THROW_UNLESS(config.activation->size() == context.preshape().dimension(), "hand candidate: activation has ",
                        config.activation->size(), " entries, the ", context.preshape().kind_name(),
                        " pre-shape has ", context.preshape().dimension());
    planner::GraspSample sample;
    sample.X_WH = config.X_WH;
    sample.activation = *config.activation;
    const planner::CandidateEvaluation c = context.Evaluate(sample);
    e.closing_status = planner::ClosingStatusName(c.closing.status);
    e.retreat = c.retreat;
    e.q_preshape = c.closing.q_preshape;
    e.q = c.closing.q;
    e.X_WH = c.closing.X_WH;
    e.contacts = c.closing.contacts;
    if (c.model) e.model = c.model;
    if (c.closing.status == planner::ClosingStatus::kPreshapeHitsObject ||
        c.closing.status == planner::ClosingStatus::kPreshapeHitsObstacle) {
      e.status = e.closing_status;
    }
  } else {
    kinematics::CheckJointVector(hand, *config.q, "hand candidate q");
    e.q_preshape = *config.q;
    if (config.close) {
      const planner::ClosingResult c =
          planner::CloseHand(hand, object, context.collision(), config.X_WH, *config.q, options.closing);
      e.closing_status = planner::ClosingStatusName(c.status);
      e.q_preshape = c.q_preshape;
      e.q = c.q;
      e.X_WH = c.X_WH;
      e.contacts = c.contacts;
      if (c.status == planner::ClosingStatus::kPreshapeHitsObject ||
          c.status == planner::ClosingStatus::kPreshapeHitsObstacle) {
        e.status = e.closing_status;
      }
    } else {
      e.q = *config.q;
      e.X_WH = config.X_WH;
      e.contacts = planner::ExtractContacts(hand, object, context.collision(), config.X_WH, *config.q, options.closing);
    }
    if (e.status == "ok" && !e.contacts.empty()) {
      e.model = planner::BuildGraspModel(hand, object, scene.X_WO, e.X_WH, e.q, e.contacts, context.preshape(),
                                         options.scoring);
    }
  }
  if (e.status == "ok" && e.contacts.empty()) e.status = "no_contact";
  if (e.status == "ok" && e.model) e.measures = planner::ComputeMeasures(*e.model, options.scoring, robustness);
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

}  // namespace graspq::experiments
