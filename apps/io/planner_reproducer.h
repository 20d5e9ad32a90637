#pragma once
/// \file
/// The failed candidates of a planner run (planner::PlanResult::failures) in `graspq plan`'s and `graspq
/// compare-actuation`'s JSON, and their reproducer files: the grasp document `graspq score` reads
/// (ScoreableGraspJson, apps/io/plan_json.h), written with io/reproducer.h. docs/planner.md ("Failures
/// stay local").

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/planner/planner.h"
#include "graspq/planner/scoring.h"

namespace graspq::app {

/// Reproducer files written per run at most (every failure is still listed and counted).
inline constexpr std::size_t kMaxReproducerFiles = 100;

/// One item per failure: {"candidate", "phase", "status": "numerical_failure", "error", "X_WH",
/// "activation"} (no file is written).
nlohmann::json PlannerFailuresJson(const std::vector<planner::CandidateFailure>& failures);

/// Writes a reproducer for each of the first kMaxReproducerFiles failures that have a grasp model, as
/// `dir`/`prefix`failure_<k>_candidate_<i>.grasp.json, and adds "reproducer" (path) and "reproduce"
/// (command) to (*items)[k] (the PlannerFailuresJson list of the same failures). A failure before the
/// model was built (in the closing) has no file: the seed and its "candidate" reproduce it with the
/// planner. A file that cannot be written is left out (never throws for it).
void WritePlannerReproducers(const std::vector<planner::CandidateFailure>& failures,
                             const planner::ScoringOptions& scoring, const std::string& dir,
                             const std::string& prefix, nlohmann::json* items);

}  // namespace graspq::app
