#pragma once
/// \file
/// The candidates formats of `graspq rank` (docs/formats/candidates.md), read one candidate at a time:
/// the candidates document ({"format", "defaults", "candidates": [...]} or a plain list; held in memory
/// as one JSON tree) and JSON Lines (one candidate per line, an optional first line {"defaults": {...}};
/// one line in memory at a time). Hand-configuration candidates that share hand, object, scene and
/// pre-shape settings share one loaded HandGroup.

#include <cstddef>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "graspq/experiments/hand_candidates.h"
#include "graspq/experiments/line_reader.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/planner.h"
#include "io/robustness_json.h"

namespace graspq::app {

/// Hand-configuration candidates that share hand, object, scene and planner options (immutable once built;
/// shared read-only by the worker threads).
struct HandGroup {
  std::unique_ptr<kinematics::HandModel> hand;
  std::unique_ptr<objects::ObjectModel> object;
  planner::PlanningScene scene;
  planner::PlannerOptions options;
  std::unique_ptr<planner::PlanningContext> context;
  std::string hand_path, object_spec;
  double object_scale = 1.0;      ///< object_scale as given (mesh units → m)
  std::string repair_mode;        ///< the object's repair mode (rank's --repair)
};

/// One candidate, parsed and validated.
struct Candidate {
  std::size_t index = 0;    ///< 0-based position among the candidates of the input.
  std::size_t line = 0;     ///< JSON Lines: 1-based line number (0 for the document format).
  nlohmann::json id;        ///< String or integer (default: index).
  std::string kind;         ///< "contacts" | "hand" | "invalid" (error set; --on-error skip).
  std::string where;        ///< "<file>: candidates[i]" or "<file>: line n", for messages.
  std::string error;        ///< Why the candidate is invalid (kind "invalid").
  nlohmann::json doc;       ///< Contact set: the grasp document. Hand: its fields with the defaults applied.
  const HandGroup* group = nullptr;  ///< Hand: its group (owned by the CandidateParser).
  experiments::HandConfiguration config;  ///< Hand.
};

/// Settings from the command line that enter the hand groups.
struct CandidateSettings {
  double friction = 0.5;         ///< μ of hand contacts unless the candidate gives one.
  RobustnessCliOptions robustness;  ///< PCR method and PGR budget overrides.
  std::string repair = "auto";     ///< Mesh-file objects: objects::RepairMode name (--repair).
  double object_size = 0.0;        ///< Mesh-file objects: > 0 scales the longest bounding-box edge to this [m].
};

/// Turns candidate JSON values into Candidates, loading (and caching) hand groups. Not thread-safe: one
/// reader thread; the groups it returns stay valid and unchanged for its lifetime.
class CandidateParser {
 public:
  /// `base`: directory that relative hand / object paths are relative to.
  CandidateParser(std::filesystem::path base, CandidateSettings settings);

  /// Sets the hand-configuration defaults. Throws InputError naming `where` and an unknown field.
  void SetDefaults(const nlohmann::json& defaults, const std::string& where);

  /// Parses and validates candidate `c`: contact sets with ParseGraspDocument and the robustness fields,
  /// hand configurations with their hand, object and joint / activation sizes. Throws InputError whose
  /// message starts with `where`.
  Candidate Parse(const nlohmann::json& c, std::size_t index, const std::string& where);

  std::size_t group_count() const { return groups_.size(); }

 private:
  const HandGroup& Group(const nlohmann::json& h, const std::string& where);
  std::filesystem::path base_;
  CandidateSettings settings_;
  nlohmann::json defaults_ = nlohmann::json::object();
  std::deque<HandGroup> groups_;  // a deque: references stay valid as groups are added
  std::map<std::string, const HandGroup*> group_of_;
};

/// Input formats.
enum class CandidatesFormat { kDocument, kJsonLines };

/// "jsonl" for names ending in .jsonl or .ndjson, else the document format.
CandidatesFormat GuessCandidatesFormat(const std::string& path);

/// Reads candidates one at a time from a file. In JSON Lines, blank lines are skipped, the first
/// non-blank line may be {"defaults": {...}} (not a candidate), every other line is one candidate and
/// errors name the line ("cands.jsonl: line 17: not valid JSON: ..."). `defaults_file` (may be empty)
/// is a JSON file holding the defaults object (or {"defaults": {...}}); it is an error to give both it
/// and a defaults line or document field.
class CandidateSource {
 public:
  /// `path`: the file; `display`: its name in messages. Throws InputError on unreadable files, and (the
  /// document format) invalid JSON or a wrong top level.
  CandidateSource(const std::string& path, const std::string& display, CandidatesFormat format,
                  const std::string& defaults_file, CandidateParser* parser);

  /// The next candidate, or nullopt at the end. With `keep_invalid`, a candidate that fails to parse is
  /// returned with kind "invalid" and its error; otherwise the InputError propagates.
  std::optional<Candidate> Next(bool keep_invalid);

 private:
  std::string display_;
  CandidatesFormat format_;
  CandidateParser* parser_;
  std::size_t next_index_ = 0;
  // Document format.
  nlohmann::json list_;
  // JSON Lines.
  std::unique_ptr<experiments::LineReader> lines_;
  bool first_line_ = true;
  bool has_defaults_file_ = false;
};

}  // namespace graspq::app
