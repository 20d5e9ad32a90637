#pragma once
/// \file
/// The grasp JSON format (docs/formats/grasp.md, JSON Schema docs/formats/grasp.schema.json): parse
/// and serialise a quality::Grasp, and the JSON form of wrench-space results. Used by `graspq
/// score` and by every command that reads or writes grasps (plan, rank, ...).
///
/// Units are converted here, at the file boundary: the file may state "length_unit": "m" (default),
/// "cm" or "mm"; lengths (positions, reference point, torque radius, object summary, torsional
/// friction γ), the hand Jacobian [length/rad] and joint torque limits [N·length] are converted to
/// SI. Forces are always N. Every parse error is a graspq::InputError whose message starts with the
/// source name and names the field, e.g. "grasp.json: contacts[2].friction: must be a number >= 0,
/// got -0.5".

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/quality/epsilon.h"
#include "graspq/quality/explicit_epsilon.h"
#include "graspq/quality/grasp.h"
#include "graspq/quality/realizable_forces.h"

namespace graspq::app {

/// Where a contact's force bound came from.
enum class MaxForceSource {
  kFile,        ///< "max_force" in the file.
  kDefault,     ///< Absent: 1 N.
  kRealizable,  ///< Absent, and the file gives hand_jacobian + joint_torque_limits (Sec. III-C).
  kStaticsCap,   ///< force_limits statics: the file's max_force, a cap of the contact's link.
  kStaticsNone,  ///< force_limits statics, no max_force: only the hand's statics limit the force.
};

/// "file" / "default" / "realizable" / "statics_cap" / "statics_none".
const char* ToString(MaxForceSource source);

/// Top-level fields ParseGraspDocument reads (docs/formats/grasp.md).
const std::vector<std::string>& GraspFieldNames();
/// Fields of one contact object.
const std::vector<std::string>& ContactFieldNames();
/// Top-level fields of a grasp document that the robustness reader (apps/io/robustness_json.h)
/// owns; commands that read both pass them as GraspParseOptions::extra_fields ("hand_jacobian" is
/// read by both: here for realizable forces).
const std::vector<std::string>& RobustnessFieldNames();

/// Options of ParseGraspDocument.
struct GraspParseOptions {
  /// Top-level fields that other parsers of the same document own (e.g. the robustness fields of
  /// apps/io/robustness_json.h). They are accepted and left alone; any other unknown field is an
  /// error (a misspelt "torque_raduis" must not silently fall back to a default).
  std::vector<std::string> extra_fields;
  /// Accept any unknown top-level field (for documents that embed a grasp among other data).
  bool allow_unknown_fields = false;
};

/// A parsed grasp file with what the Grasp value alone does not record.
struct ParsedGrasp {
  quality::Grasp grasp;                          ///< SI units, validated.
  std::vector<MaxForceSource> max_force_source;  ///< One per contact.
  double length_to_m = 1.0;                      ///< The file's length unit in metres.
  /// Set when the file gives hand_jacobian and joint_torque_limits.
  std::optional<quality::RealizableForces> realizable;
};

/// Parses a grasp document (a JSON object). `source_name` starts every error message. Throws
/// graspq::InputError for missing or mistyped fields, non-finite numbers, a zero-length normal, a
/// tangent parallel to the normal, negative μ, f_max or γ, wrong matrix shapes, invalid actuation
/// matrices, unknown fields, or an unbounded realizable force for a contact without max_force.
ParsedGrasp ParseGraspDocument(const nlohmann::json& doc, const std::string& source_name,
                               const GraspParseOptions& options = {});

/// The grasp of ParseGraspDocument.
quality::Grasp ParseGrasp(const nlohmann::json& doc, const std::string& source_name,
                          const GraspParseOptions& options = {});

/// Parses JSON text (syntax errors and out-of-range numbers such as 1e999 become InputError
/// "<source>: not valid JSON: ..."; JSON has no NaN/Inf literals).
nlohmann::json ParseJsonText(const std::string& text, const std::string& source_name);

/// The file's length unit in metres ("length_unit"; 1 when absent). Throws InputError for an
/// unknown unit. For other parsers of the same document (robustness fields).
double LengthToMetres(const nlohmann::json& doc, const std::string& source_name);

/// Serialises a grasp in the input format (SI units, "length_unit" omitted), so that
/// ParseGrasp(GraspToJson(g)) reproduces g.
nlohmann::json GraspToJson(const quality::Grasp& grasp);

/// {"reference_point", "reference_point_source", "torque_radius", "torque_radius_source",
///  "force_bound", "cone": {"model", "edges"}, "force_limits", "wrench", "units"}.
nlohmann::json ConventionsToJson(const quality::WrenchConventions& conventions);

/// One Q_ε result: {"value", "lower", "upper", "status", "converged", "weakest_direction",
///  "certificate" (not force closure / degenerate), "certificate_support", "support_queries",
///  "hull_vertices", "hull_facets", "rank", "relative_tolerance", "seconds", "method", "units"}.
nlohmann::json QualityResultToJson(const quality::EpsilonResult& result);

/// The explicit method's result: {"value", "status", "weakest_direction", "points",
/// "hull_vertices",
///  "hull_facets", "rank", "seconds", "method"}.
nlohmann::json QualityResultToJson(const quality::ExplicitEpsilonResult& result);

/// Per contact: {"index", "finger", "link", "model", "friction", "torsional_friction", "max_force",
///  "max_force_source", "realizable_max_force" (when computed)}.
nlohmann::json ContactsToJson(const ParsedGrasp& parsed);

}  // namespace graspq::app
