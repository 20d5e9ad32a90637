// The measures of one planned grasp in the validation study (validation_study.h).
#include <chrono>
#include <cmath>
#include <exception>
#include <functional>
#include <limits>

#include "graspq/experiments/validation_study.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/robustness.h"

namespace graspq::experiments {
namespace {

constexpr const char* kFailure = "numerical_failure";
enum Index { kQS, kQF, kQU, kQFStatics, kQUStatics, kPCR, kPGR, kQUnit, kCount };

// Q of an ε-result: its value when force closure, else 0 (not force closure, degenerate,
// undecided).
double EpsilonValue(const quality::EpsilonResult& r) {
  return r.status == quality::EpsilonStatus::kForceClosure ? r.value : 0.0;
}

void SetEpsilon(ValidationMeasures* m, int i, const quality::EpsilonResult& r) {
  m->values[i] = EpsilonValue(r);
  m->status[i] = quality::ToString(r.status);
}

// Runs `f`; a throw makes the measures `indices` NaN / numerical_failure and keeps the first
// message.
void Guard(ValidationMeasures* m, std::initializer_list<int> indices,
           const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    for (int i : indices) {
      m->values[i] = std::numeric_limits<double>::quiet_NaN();
      m->status[i] = kFailure;
    }
    if (m->error.empty())
      m->error = std::string(ValidationMeasureNames()[*indices.begin()]) + ": " + e.what();
  }
}

// The grasp model under force_limits statics: the planned closing, with the links the closing
// blocked (the joint stops) from re-closing the grasp's sample.
planner::GraspModel StaticsModel(const kinematics::HandModel& hand,
                                 const objects::ObjectModel& object,
                                 const planner::PlanningScene& scene,
                                 const planner::PlannerOptions& options,
                                 const planner::PlanningContext& context,
                                 const planner::PlannedGrasp& g) {
  const planner::CandidateEvaluation e = context.Evaluate(g.sample);
  std::vector<int> blocked = e.closing.obstacle_links;
  blocked.insert(blocked.end(), e.closing.self_blocked_links.begin(),
                 e.closing.self_blocked_links.end());
  planner::ScoringOptions statics = options.scoring;
  statics.force_limits = quality::ForceLimitModel::kStatics;
  return planner::BuildGraspModel(hand, object, scene.X_WO, g.X_WH, g.q, g.contacts,
                                  context.preshape(), statics, blocked);
}

// GraspIt!'s epsilon: every contact's normal force bounded by 1, the union of the contacts' cones
// (GWS_S).
quality::EpsilonResult UnitForceEpsilon(const quality::Grasp& planned,
                                        const quality::EpsilonOptions& options) {
  quality::Grasp g = planned;
  for (quality::Contact& c : g.contacts) c.max_force = 1.0;
  g.force_bound = quality::ForceBound::kNormal;
  g.force_limits = quality::ForceLimitModel::kGiven;
  g.statics.reset();
  return quality::ComputeEpsilon(g, quality::WrenchSpace::kS, options);
}

}  // namespace

const std::vector<std::string>& ValidationMeasureNames() {
  static const std::vector<std::string> names = {"q_s",         "q_f", "q_u", "q_f_statics",
                                                 "q_u_statics", "pcr", "pgr", "q_unit"};
  return names;
}

ValidationMeasures ComputeValidationMeasures(const kinematics::HandModel& hand,
                                             const objects::ObjectModel& object,
                                             const planner::PlanningScene& scene,
                                             const planner::PlannerOptions& options,
                                             const planner::PlanningContext& context,
                                             const planner::PlannedGrasp& g) {
  ValidationMeasures m;
  m.values.assign(kCount, 0.0);
  m.status.assign(kCount, "");
  SetEpsilon(&m, kQS, g.measures.q_s);  // the planner computed them (force_limits paper)
  SetEpsilon(&m, kQF, g.measures.q_f);
  SetEpsilon(&m, kQU, g.measures.q_u);
  const quality::EpsilonOptions& eps = options.scoring.epsilon;
  Guard(&m, {kQFStatics, kQUStatics}, [&] {
    const planner::GraspModel s = StaticsModel(hand, object, scene, options, context, g);
    Guard(&m, {kQFStatics}, [&] {
      SetEpsilon(&m, kQFStatics, quality::ComputeEpsilon(s.grasp, quality::WrenchSpace::kF, eps));
    });
    Guard(&m, {kQUStatics}, [&] {
      SetEpsilon(&m, kQUStatics, quality::ComputeEpsilon(s.grasp, quality::WrenchSpace::kU, eps));
    });
  });
  Guard(&m, {kPCR}, [&] {
    const quality::PcrResult r = quality::ComputePcr(g.model.robustness, options.scoring.pcr);
    m.values[kPCR] = r.value;
    m.status[kPCR] = quality::PcrStatusName(r.status);
  });
  Guard(&m, {kPGR}, [&] {
    quality::PgrOptions po;
    po.pcr = options.scoring.pcr;
    po.max_evaluations = options.scoring.pgr_max_evaluations;
    po.threads = 1;  // the study runs grasps in parallel
    const quality::PgrResult r = quality::ComputePgr(g.model.robustness, po);
    m.values[kPGR] = r.value;
    m.status[kPGR] = quality::PgrStatusName(r.status);
    m.pgr_evaluated = r.evaluated;
    m.pgr_budget_hit = r.status != quality::PgrStatus::kOptimal;
  });
  Guard(&m, {kQUnit}, [&] { SetEpsilon(&m, kQUnit, UnitForceEpsilon(g.model.grasp, eps)); });
  return m;
}

}  // namespace graspq::experiments
