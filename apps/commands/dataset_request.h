#pragma once
/// \file
/// The "planner" section of a dataset manifest (docs/formats/dataset.md) as a PlanRequest: the same options
/// and defaults as `graspq plan` (commands/plan_request.h), checked key by key from a table, except that the
/// seed is each job's own (dataset/jobs.h) and the time budget defaults to an hour, so that the sample budget,
/// not the clock, ends a job and its grasps are reproducible.

#include <string>

#include <nlohmann/json.hpp>

#include "commands/plan_request.h"

namespace graspq::app {

/// The default time budget of a dataset job [s] (the sample budget should end it first).
inline constexpr double kDatasetDefaultTime = 3600.0;

/// The request of a manifest's "planner" object, validated (MakePlannerOptions runs on it). Throws InputError
/// naming `where` and the key ("small.json: planner.grasp: unknown key (allowed: ...)") for an unknown key, a
/// wrong type or an invalid value; "seed" and "threads" are refused (the job seed and --threads set them).
PlanRequest PlanRequestFromManifest(const nlohmann::json& planner, const std::string& where);

}  // namespace graspq::app
