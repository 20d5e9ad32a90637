#pragma once
/// \file
/// The JSON report of `graspq simulate` (docs/formats/simulation.md): the source plan, the conventions
/// (MuJoCo version, timestep, integrator, solver, friction, condim, k, thresholds, durations), one entry per
/// simulated grasp and a summary. Wall-clock times are only under "timings_s" keys (per grasp and in the
/// summary), so that two runs' reports are equal once those are removed.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands/simulate_input.h"
#include "graspq/simulation/grasp_simulation.h"

namespace graspq::app {

/// The conventions block of a report.
nlohmann::json SimulationConventionsJson(const simulation::SimulationOptions& options);

/// One grasp's entry: {"index", "rank", "planned_measures", "success", "tests": [...], "settled": {...},
/// "warnings", "steps", "simulated_time_s", "timings_s": {"wall"}}.
nlohmann::json SimulatedGraspJson(const PlannedHandConfiguration& grasp, const simulation::SimulationResult& result);

/// The whole report.
nlohmann::json SimulationReportJson(const SimulationProblem& problem, const simulation::SimulationOptions& options,
                                    const std::vector<simulation::SimulationResult>& results, double total_seconds);

/// `--format table`: one row per grasp, one column per test.
std::string SimulationReportTable(const nlohmann::json& report);

}  // namespace graspq::app
