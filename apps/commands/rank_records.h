#pragma once
/// \file
/// `graspq rank`'s per-candidate work and records: scoring one candidate (contact set as `graspq score`,
/// hand configuration as `graspq plan`) into a JSON record, the records of invalid and failed candidates
/// with their reproducer files, and the CSV form of a record. Format: docs/formats/candidates.md.

#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "io/candidates_json.h"
#include "io/robustness_json.h"

namespace graspq::app {

/// `--sort-by Q_F_worst` (Q_S, Q_U likewise) ranks by the certified worst case under the candidates' contact
/// uncertainty ("uncertainty" in a contact set, docs/formats/grasp.md); candidates without one sort last.
inline constexpr const char* kWorstCaseSuffix = "_worst";

/// "Q_F" for "Q_F_worst" (any name ending in kWorstCaseSuffix), "" for any other name.
std::string WorstCaseBase(const std::string& measure);

/// Measures in output order.
const std::vector<std::string>& RankMeasureNames();

/// Scoring settings from the command line.
struct RankScoring {
  std::set<std::string> measures;  ///< Subset of RankMeasureNames().
  // Contact sets: the overrides of `graspq score`.
  std::string cone, force_bound;   ///< "" = the file's.
  int edges = 0;                   ///< 0 = the file's.
  double tolerance = -1.0;         ///< < 0: the default.
  int max_queries = 20000;
  RobustnessCliOptions robustness;
  int test_fail_contacts = -1;  ///< Hidden fault injection (InjectFailureIfContacts) for the failure tests.
};

/// The record of a valid candidate: {"index", "id", "kind", "status", "contacts", "measures": {name:
/// score-style object}, "seconds", kind-specific fields; "line" for JSON Lines input}. Throws what the
/// scoring throws (InputError for bad values found only while scoring; anything else is a failure).
nlohmann::json ScoreCandidate(const Candidate& c, const RankScoring& s);

/// The record of a candidate that could not be parsed (--on-error skip): status "invalid_input", "error".
nlohmann::json InvalidRecord(const Candidate& c);

/// The record of a candidate whose evaluation threw: status "numerical_failure", "error", and
/// "reproducer" (path) + "reproduce" (command) when `reproducer` is not empty.
nlohmann::json FailureRecord(const Candidate& c, const std::string& message, const std::string& reproducer,
                             const RankScoring& s);

/// Writes a file that reproduces the failure of `c` into directory `dir` (created if needed) and returns
/// its path: for a contact set the grasp document with the command-line cone / force-bound overrides
/// applied (feed it to `graspq score`), for a hand configuration a one-candidate candidates document
/// (feed it to `graspq rank`). Returns "" (and does not throw) if the file cannot be written.
std::string WriteReproducer(const Candidate& c, const RankScoring& s, const std::string& dir);

/// The command that reproduces a failure from its reproducer file.
std::string ReproduceCommand(const Candidate& c, const std::string& reproducer, const RankScoring& s);

/// Value of `measure` in a record, NaN when absent or not a number (ranks last).
double RecordScore(const nlohmann::json& record, const std::string& measure);

/// CSV header: ["rank" when ranked], index, id, kind, status, contacts, M, M_status per measure, seconds.
std::vector<std::string> RecordCsvHeader(const std::vector<std::string>& columns, bool ranked);
/// CSV fields of a record in the order of RecordCsvHeader (rank taken from the record's "rank" when ranked).
std::vector<std::string> RecordCsvFields(const nlohmann::json& record, const std::vector<std::string>& columns,
                                         bool ranked);

}  // namespace graspq::app
