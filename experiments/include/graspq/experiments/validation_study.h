#pragma once
/// \file
/// The measures of the validation study (`graspq study validation`, docs/validation.md): every
/// measure of one planned grasp under the study's conventions, one row per grasp with its simulated
/// outcome, and the statistics of each measure against the outcome (Spearman ρ, top-k success).
/// MuJoCo stays out of this module: the caller simulates and fills ValidationRow's outcome fields.

#include <cstdint>
#include <string>
#include <vector>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/planner.h"

namespace graspq::experiments {

/// Names of the study's measures, in the order of ValidationMeasures::values and the CSV columns:
///  - q_s, q_f, q_u: the planner's Q_S, Q_F, Q_U (force_limits paper) [N];
///  - q_f_statics, q_u_statics: Q_F, Q_U with force_limits statics (the grasp model rebuilt with
///    ScoringOptions::force_limits = statics, hand actuation) [N];
///  - pcr, pgr: PCR of the all-sticking grasp and PGR (the scoring's PCR method; PGR with the
///    scoring's evaluation budget) [N];
///  - q_unit: the unit-force Ferrari–Canny baseline: every contact's normal force bound f_max = 1
///    and Q over GWS_S (the convex hull of the union of the contacts' unit-normal-force cones), as
///    GraspIt!'s epsilon quality [dimensionless].
/// Not force closure, degenerate or undecided is 0 for the ε-measures.
const std::vector<std::string>& ValidationMeasureNames();

/// The measures of one grasp.
struct ValidationMeasures {
  std::vector<double> values;  ///< One per ValidationMeasureNames() entry (NaN where it threw).
  /// EpsilonStatus / PcrStatus / PgrStatus name, or "numerical_failure".
  std::vector<std::string> status;
  std::string error;            ///< what() of the first measure that threw ("" if none).
  long long pgr_evaluated = 0;  ///< PCR evaluations of the PGR search.
  bool pgr_budget_hit = false;  ///< The PGR stopped at its evaluation budget (a lower bound).
};

/// Computes the measures of `grasp`, planned with `options` by PlanGrasps on `object` in `scene`;
/// `context` must be a PlanningContext built with the same arguments (it re-closes the grasp's
/// sample for the links the closing blocked, which the statics' joint stops need). A measure that
/// throws is NaN with status "numerical_failure" and the message in `error`; the others are still
/// computed.
ValidationMeasures ComputeValidationMeasures(const kinematics::HandModel& hand,
                                             const objects::ObjectModel& object,
                                             const planner::PlanningScene& scene,
                                             const planner::PlannerOptions& options,
                                             const planner::PlanningContext& context,
                                             const planner::PlannedGrasp& grasp);

/// One grasp of the study.
struct ValidationRow {
  std::string object;  ///< Object label (ObjectLabel of its spec).
  int grasp = 0;       ///< Index among the object's planned grasps (0 = best by the planner's Q_U).
  std::uint64_t candidate = 0;  ///< Planner sample index.
  int contacts = 0;             ///< Contacts of the closing.
  ValidationMeasures measures;
  bool simulated = false;          ///< The simulation ran to the end.
  int tests = 0;                   ///< Tests (directions) simulated.
  int held = 0;                    ///< Tests passed.
  bool success = false;            ///< Every test passed.
  double max_displacement = 0;     ///< Largest centre-of-mass displacement over the tests [m].
  double settle_displacement = 0;  ///< Centre-of-mass motion while closing [m].
  std::string error;  ///< A measure or the simulation threw: its message (the row is a failure).
  double measure_seconds = 0;     ///< Wall time of the measures (not deterministic).
  double simulation_seconds = 0;  ///< Wall time of the simulation (not deterministic).
  /// held / tests (0 without tests).
  double HeldFraction() const { return tests > 0 ? static_cast<double>(held) / tests : 0.0; }
  /// Counted in the statistics: simulated, no error, every measure finite.
  bool Usable() const;
};

/// One measure's statistics over the usable rows.
struct MeasureStatistics {
  std::string measure;
  double spearman = 0;  ///< ρ(measure, held fraction), all usable rows (NaN if undefined).
  std::vector<double> spearman_object;  ///< Per object, in ValidationStatistics::objects order.
  /// Per k of ValidationStatistics::top_k: success rate (all tests held) of each object's top-k
  /// grasps by this measure (TopKMean, ties pro rata), averaged over the objects with usable rows.
  std::vector<double> top_k_success;
  std::vector<double> top_k_held;  ///< The same for the held fraction.
};

/// The statistics of the study.
struct ValidationStatistics {
  std::vector<std::string> objects;  ///< Distinct object labels in row order.
  std::vector<int> top_k;
  std::vector<MeasureStatistics> measures;  ///< In ValidationMeasureNames() order.
  int rows = 0, usable = 0, successes = 0;
  double success_rate = 0;  ///< successes / usable.
  /// Mean over the objects of their success rate: what a random pick of k grasps per object
  /// achieves on average (the base rate of MeasureStatistics::top_k_success).
  double object_success_rate = 0;
  double mean_held_fraction = 0;  ///< Over the usable rows.
};

/// Statistics of `rows` (rows that are not Usable() are left out). Throws InputError if a k < 1.
ValidationStatistics ComputeValidationStatistics(const std::vector<ValidationRow>& rows,
                                                 const std::vector<int>& top_k);

/// grasps.csv: a header, then one row per ValidationRow: object, grasp, candidate, contacts, every
/// measure and its status, pgr_evaluated, pgr_budget_hit, simulated, tests, held, held_fraction,
/// success, max_displacement, settle_displacement, error, measure_seconds, simulation_seconds.
std::string ValidationCsv(const std::vector<ValidationRow>& rows);

/// topk.csv (the plot's data): columns k, then the top-k success rate of each measure, then "all"
/// (the base rate, ValidationStatistics::object_success_rate); one line per k.
std::string ValidationTopKCsv(const ValidationStatistics& statistics);

}  // namespace graspq::experiments
