#pragma once
/// \file
/// Benchmarking actuation schemes (`graspq compare-actuation`): the same hand driven by different
/// actuation — its first nz postural synergies, one actuator per joint, its own actuators (tendons,
/// linkages), or a custom set of inputs — plans grasps on a set of objects with the planner, and the best
/// Q_U / PGR, the force-closure rate and the time of every (scheme, object) run are recorded.
/// docs/formats/schemes.md gives the schemes file; docs/planner.md the planner.
///
/// A scheme replaces the hand's actuators by its inputs (HandModel::actuators: transmission ratios per
/// joint), so that everything the planner derives from the actuation follows: the closing motion
/// (kinematics::ClosingVelocity), the actuation matrix A of Q_U (kinematics::ActuationMatrix) and the
/// synergy matrix S of the PCR/PGR. The pre-shape space is the scheme's synergy space (synergy schemes)
/// or its inputs (the others). An input's closing direction, when not given, is the sign of its
/// projection on the hand's own closing motion c = Σ_a closing_sign_a · ratios_a (0 if orthogonal).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/planner.h"

namespace graspq::experiments {

/// What a scheme is.
enum class SchemeKind {
  kSynergies,      ///< The first nz columns of a synergy basis of the hand.
  kFullyActuated,  ///< One input per independent joint.
  kActuators,      ///< The hand's own actuators (from its sidecar).
  kCustom,         ///< Inputs given in the schemes file (ratios per joint, or a matrix).
};

/// "synergies", "fully_actuated", "actuators", "custom".
const char* SchemeKindName(SchemeKind kind);

/// One input of a custom scheme.
struct SchemeInput {
  std::string name;                    ///< Actuator name in outputs.
  Eigen::VectorXd ratios;              ///< nq transmission ratios (q̇ = ratios · u̇).
  std::optional<double> closing_sign;  ///< +1, −1 or 0; default: projection on the hand's closing motion.
  bool adaptive = true;                ///< Adaptive transmission (see kinematics::Actuator).
};

/// One actuation scheme.
struct ActuationScheme {
  std::string name;  ///< Unique; used in runs.csv.
  SchemeKind kind = SchemeKind::kActuators;
  std::string basis;  ///< kSynergies: synergy basis name ("" = the hand's first basis).
  int synergies = 0;  ///< kSynergies: nz ≥ 1.
  std::vector<SchemeInput> inputs;  ///< kCustom.
};

/// Reads a schemes file (YAML or JSON; docs/formats/schemes.md) for `hand`. A synergy scheme whose
/// `synergies` is a list expands into one scheme per nz named "<name><nz>". Throws InputError naming the
/// file and field for unknown keys or kinds, duplicate names, unknown joints, wrong matrix sizes, nz
/// outside 1..columns of the basis, an unknown basis, or a custom input with all-zero ratios.
std::vector<ActuationScheme> LoadSchemes(const std::string& path, const kinematics::HandModel& hand);

/// The hand as the scheme actuates it, and the planner's pre-shape options for it.
struct SchemeHand {
  kinematics::HandModel hand;          ///< Copy of the hand with the scheme's inputs as actuators.
  planner::PreshapeOptions preshape;   ///< Synergy pre-shape (mode = basis, nz) or actuator pre-shape.
  int inputs = 0;                      ///< Number of actuation inputs (rows of A, columns of S).
};

/// Builds the SchemeHand (file comment). Throws InputError if the scheme does not fit the hand.
SchemeHand ApplyScheme(const kinematics::HandModel& hand, const ActuationScheme& scheme);

/// Planner budget and settings of every run.
struct BenchmarkOptions {
  planner::Objective objective = planner::Objective::kQU;  ///< What the planner maximises.
  int grasps = 3;            ///< K grasps per run.
  int samples = 200;         ///< Sample budget per run (the run is deterministic when it ends the search).
  double time_limit = 600;   ///< Time budget per run [s] (a safety net; ending by time is not reproducible).
  std::uint64_t seed = 1;    ///< Seed of every run (the same for every scheme and object).
  int threads = 0;           ///< Planner threads (0: all cores; does not change the results).
  double friction = 0.5;     ///< μ of every contact.
  bool table = true;         ///< The object rests on a table (planner::ObjectOnTable); false: floating at the origin.
  bool refine = false;       ///< NLopt refinement of the best candidates.
  bool robustness = true;    ///< Compute PCR/PGR of the returned grasps.
  std::int64_t pgr_max_evaluations = 400;  ///< PGR budget per grasp (as the planner's default).
  /// planner::PlannerOptions::before_objective of every run (fault injection in tests; empty: none).
  std::function<void(const planner::GraspModel&)> before_objective;
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// One (scheme, object) run: one row of runs.csv.
struct RunRecord {
  std::string scheme;      ///< ActuationScheme::name.
  std::string object;      ///< Object label (ObjectLabel).
  std::uint64_t seed = 0;  ///< Planner seed.
  int inputs = 0;                  ///< Actuation inputs of the scheme.
  std::string status;              ///< planner::PlanStatusName.
  int grasps = 0;                  ///< Grasps returned.
  int force_closure_grasps = 0;    ///< Of which force closure (Q_U > 0).
  double best_q_u = 0.0;           ///< Largest Q_U over the returned grasps [N] (0 if none).
  double best_q_f = 0.0;           ///< Largest Q_F [N].
  double best_pgr = 0.0;           ///< Largest PGR (planner's PCR method: exact, N) (NaN if not computed).
  std::uint64_t samples = 0;       ///< Candidates evaluated.
  std::uint64_t accepted = 0;      ///< Candidates with a positive objective (force closure for Q objectives).
  double force_closure_rate = 0.0; ///< accepted / samples.
  std::string stop_reason;         ///< "sample_budget" or "time_limit".
  double plan_seconds = 0.0;       ///< PlanGrasps wall time.
  double seconds = 0.0;            ///< Plan + robustness measures.
  /// Candidate evaluations that threw (planner::PlanResult::failures, plus robustness measures of returned
  /// grasps that threw): the run went on without them. runs.csv files without the column read as 0.
  std::uint64_t numerical_failures = 0;
};

/// Plans grasps for `scheme_hand` on `object` and summarises them. Deterministic when the sample budget
/// ends the search (RunRecord::stop_reason). Throws InputError on invalid options. Candidates whose
/// evaluation threw are counted (RunRecord::numerical_failures) and, when `failures` is given, appended to
/// it (planner order, then the robustness measures' failures with phase "robustness").
RunRecord RunBenchmark(const SchemeHand& scheme_hand, const std::string& scheme_name, const objects::ObjectModel& object,
                       const std::string& object_label, const BenchmarkOptions& options,
                       std::vector<planner::CandidateFailure>* failures = nullptr);

/// runs.csv: header line.
std::string RunsCsvHeader();
/// runs.csv: one line for `run`.
std::string RunCsvLine(const RunRecord& run);
/// Reads runs.csv text (the header must be RunsCsvHeader's). Throws InputError naming `what` and the
/// line on a wrong header, a wrong field count or an unparsable number.
std::vector<RunRecord> ParseRunsCsv(const std::string& text, const std::string& what);

/// Five-number summary of a sample (NaN entries ignored; all NaN when nothing is left).
struct Quartiles {
  int n = 0;  ///< Values summarised.
  double min = 0, q1 = 0, median = 0, q3 = 0, max = 0;  ///< Five-number summary.
};

/// Quartiles by linear interpolation between order statistics (type 7, as R and numpy's default).
Quartiles ComputeQuartiles(std::vector<double> values);

/// Per-scheme summary over its objects.
struct SchemeSummary {
  std::string scheme;  ///< Scheme name.
  int inputs = 0;      ///< Its actuation inputs.
  int runs = 0;        ///< Runs (objects) summarised.
  Quartiles best_q_u, best_pgr, force_closure_rate, seconds;  ///< Over the runs (RunRecord fields).
};

/// Summaries for the schemes in `order` (schemes without runs are reported with runs = 0).
std::vector<SchemeSummary> SummarizeRuns(const std::vector<RunRecord>& runs, const std::vector<std::string>& order);

/// summary.csv text: one row per scheme, columns <measure>_{n,min,q1,median,q3,max}.
std::string SummaryCsv(const std::vector<SchemeSummary>& summary);

}  // namespace graspq::experiments
