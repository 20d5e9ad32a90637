#pragma once
/// \file
/// The grasp JSON's contact uncertainty (docs/formats/grasp.md, "uncertainty") and the JSON of a worst-case
/// Q_ε (quality/uncertainty.h). A top-level object {"position": r, "normal_angle": θ, "samples", "seed",
/// "icr", "icr_threshold"} sets every contact's uncertainty; a contact's own "uncertainty" object
/// {"position", "normal_angle"} overrides either field for that contact. Lengths are in the file's length
/// unit (converted to m here), angles in radians.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/quality/uncertainty.h"

namespace graspq::app {

/// The uncertainty a grasp document states.
struct UncertaintySpec {
  std::vector<quality::ContactUncertainty> contacts;  ///< One per contact (SI).
  quality::WorstCaseOptions options;                  ///< samples, seed, icr, icr_threshold.
};

/// The document's uncertainty, or nullopt when neither the top level nor any contact gives one. Throws
/// InputError "<source>: uncertainty.position: must be a number >= 0, got -1" (and the like for every
/// field, per contact "contacts[2].uncertainty.normal_angle: ... below 90 degrees ...").
std::optional<UncertaintySpec> ParseUncertainty(const nlohmann::json& doc, const std::string& source,
                                                double length_to_m);

/// The "worst_case" object of one measure: ComputeWorstCaseEpsilon of `grasp` over `spec`, with `epsilon`
/// for the nominal and the sampled grasps (the same call in `graspq score` and `graspq rank`).
nlohmann::json WorstCaseMeasure(const quality::Grasp& grasp, quality::WrenchSpace space, const UncertaintySpec& spec,
                                const quality::EpsilonOptions& epsilon);

/// {"status", "lower", "upper", "support_shift", "samples", "worst_sample", "icr_radius_m" (if computed),
/// "witness" (kNotRobust), "uncertainty": {"position_m": [...], "normal_angle_rad": [...]}, "seed"}.
nlohmann::json WorstCaseToJson(const quality::WorstCaseResult& result, const quality::WorstCaseOptions& options);

}  // namespace graspq::app
