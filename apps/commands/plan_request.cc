#include "commands/plan_request.h"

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
  options.refinement.enabled = r.refine;
  options.approach.enabled = r.approach;
  options.preshape.mode = r.preshape;
  options.preshape.synergies = r.synergies;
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
