#pragma once
/// \file
/// The user-facing options of a planning run (`graspq plan`'s flags, `graspq.plan`'s keyword arguments) and
/// their translation into planner::PlannerOptions and the planning scene, in one place so that the CLI and
/// the Python package plan with the same defaults and record the same options.

#include <cstdint>
#include <string>

#include "graspq/objects/object_model.h"
#include "graspq/planner/planner.h"

namespace graspq::app {

/// One planning request; defaults are `graspq plan`'s.
struct PlanRequest {
  std::string objective = "qu";  ///< qu, qf, qs, pcr, pgr or fc_pgr (planner::ParseObjective)
  int grasps = 5;                ///< distinct grasps to return
  double time = 30.0;            ///< time budget [s]
  int samples = 2000;            ///< sample budget
  std::uint64_t seed = 1;
  int threads = 0;               ///< 0: all cores
  double friction = 0.5;         ///< friction coefficient of every contact
  /// Force limits of the measures: "paper" (Sec. III-C scalars) or "statics" (the hand's statics;
  /// quality/force_limits.h). The planner's default stays paper: see docs/measures.md (issue 22).
  std::string force_limits = "paper";
  /// force_limits statics: "hand" (its actuators) or "synergies" (the pre-shape's nz synergies:
  /// the synergy-aware wrench space; ScoringOptions::statics_actuation).
  std::string statics_actuation = "hand";
  /// robust_qu: contact position uncertainty [m] (default: the closing's contact tolerance) and the floor
  /// of the normal uncertainty [rad] (ScoringOptions::uncertainty_position / uncertainty_normal_angle).
  double uncertainty_position = 1e-3;
  double uncertainty_normal_angle = 0.0;
  /// robust_qu: the object's pose error relative to the hand, translation [m] and rotation [rad]
  /// (ScoringOptions::uncertainty_object_pose).
  double uncertainty_object_translation = 0.0;
  double uncertainty_object_rotation = 0.0;
  bool table = true;             ///< the object rests on a table top (else it floats at the origin)
  double table_height = 0.0;     ///< table top height [m]
  bool refine = true;            ///< NLopt refinement
  bool approach = true;          ///< OMPL approach check
  std::string preshape = "auto"; ///< auto, actuators, or a synergy basis name
  int synergies = 0;             ///< nz of a synergy pre-shape (0: min(2, basis columns))
  /// How sampled pre-grasps are made collision-free: "clearance" (default) or "retreat" (before issue 17);
  /// planner::PlacementMode.
  std::string placement = "clearance";
  /// How adaptive fingers close after a touch: "block_link" (default) or "quasi_static";
  /// planner::AdaptiveClosing.
  std::string adaptive_closing = "block_link";
  /// Share of the surface proposals drawn as opposition samples (an antipodal pair of surface points the
  /// open fingers span, search_space.h), in [0, 1]; SamplerOptions::opposition_ratio.
  double opposition_ratio = 0.5;
  /// Share of the candidates drawn near the best grasps found so far (planner::LocalSearchOptions), in [0, 1).
  double local_search = 0.5;
};

/// The planner options of a request, validated (throws InputError naming the option).
planner::PlannerOptions MakePlannerOptions(const PlanRequest& request);

/// The scene of a request: the object on a table at `table_height`, or at the origin without a table.
planner::PlanningScene MakePlanningScene(const objects::ObjectModel& object, const PlanRequest& request);

}  // namespace graspq::app
