#pragma once
/// \file
/// summary.json of `graspq study validation` (docs/validation.md): the conventions of every
/// measure and each measure's Spearman ρ and top-k success rates (the simulation protocol's conventions are
/// SimulationConventionsJson's, simulation_json.h).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/experiments/validation_study.h"
#include "graspq/planner/planner.h"

namespace graspq::app {

/// What the study planned on one object.
struct ValidationObjectRecord {
  std::string spec;   ///< As given to --objects.
  std::string label;  ///< ObjectLabel (the CSV's object column).
  std::size_t triangles = 0;
  std::string plan_status;  ///< PlanStatusName.
  int grasps = 0;           ///< Grasps the planner returned (simulated).
  std::uint64_t samples = 0;
  std::uint64_t distinct_force_closure = 0;
  std::string stop_reason;  ///< "sample_budget" (reproducible) or "time_limit".
  double plan_seconds = 0;
};

/// The conventions block: force limits of each measure, torque scale, cone, reference point,
/// friction, the planner's options and the unit-force baseline's definition.
nlohmann::json ValidationConventionsJson(const planner::PlannerOptions& options);

/// The statistics: counts, base rates, and per measure {measure, spearman, spearman_per_object,
/// top_k: [{k, success_rate, held_fraction}]}.
nlohmann::json ValidationStatisticsJson(const experiments::ValidationStatistics& statistics);

}  // namespace graspq::app
