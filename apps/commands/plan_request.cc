#include "commands/plan_request.h"

#include <optional>

#include "graspq/common/error.h"
#include "graspq/quality/force_limits.h"

namespace graspq::app {

planner::PlannerOptions MakePlannerOptions(const PlanRequest& r) {
  planner::PlannerOptions options;
  options.objective = planner::ParseObjective(r.objective);
  options.grasps = r.grasps;
  options.time_limit = r.time;
  options.max_samples = r.samples;
  options.seed = r.seed;
  options.threads = r.threads;
  options.scoring.friction = r.friction;
  const std::optional<quality::ForceLimitModel> limits = quality::ParseForceLimitModel(r.force_limits);
  GRASPQ_THROW_UNLESS(limits && *limits != quality::ForceLimitModel::kGiven, "force_limits: expected \"paper\" or "
                      "\"statics\", got \"", r.force_limits, "\"");
  options.scoring.force_limits = *limits;
  options.scoring.statics_actuation = planner::ParseStaticsActuation(r.statics_actuation);
  options.scoring.uncertainty_position = r.uncertainty_position;
  options.scoring.uncertainty_normal_angle = r.uncertainty_normal_angle;
  options.scoring.uncertainty_object_pose = {r.uncertainty_object_translation, r.uncertainty_object_rotation};
  options.refinement.enabled = r.refine;
  options.approach.enabled = r.approach;
  options.preshape.mode = r.preshape;
  options.preshape.synergies = r.synergies;
  options.placement = planner::ParsePlacementMode(r.placement);
  options.closing.adaptive = planner::ParseAdaptiveClosing(r.adaptive_closing);
  options.sampler.opposition_ratio = r.opposition_ratio;
  options.local_search.ratio = r.local_search;
  options.Validate();
  return options;
}

planner::PlanningScene MakePlanningScene(const objects::ObjectModel& object, const PlanRequest& r) {
  if (!r.table) {
    planner::PlanningScene scene;
    scene.X_WO = Eigen::Isometry3d::Identity();
    return scene;
  }
  return planner::ObjectOnTable(object, r.table_height);
}

}  // namespace graspq::app
