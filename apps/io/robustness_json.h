#pragma once
/// \file
/// The optional robustness fields of a grasp JSON file (PCR, PGR, internal forces; docs/robustness.md)
/// and the JSON form of their results. Units are converted here, at the file boundary: the file's
/// length unit (`length_to_m`, e.g. 0.001 for mm) scales J [length/rad], contact stiffness
/// [N/length], joint stiffness [N·length/rad] and the external moment [N·length]; forces are N.
///
/// Fields (all optional except that the measures need `hand_jacobian`):
///   "hand_jacobian":       3·nc × nq, list of rows, world components, contact-major
///   "synergies":           nq × nz_max, list of rows
///   "activated_synergies": integer nz (first nz columns; default all)
///   "joint_stiffness":     number k (k·I), list of nq numbers (diagonal) or nq × nq rows (SPD)
///   "contact_stiffness":   number k (k_t = k_n = k), {"tangential": k_t, "normal": k_n},
///                          list of nc [k_t, k_n] pairs, or 3·nc × 3·nc rows (world, SPD)
///   "min_force":           f_min [N] (default 0)
///   "external_wrench":     [fx, fy, fz, mx, my, mz] (N, N·length) about the reference point
///   "pcr_method":          "exact" | "bicchi_cost"
///   "bicchi_k":            k [N] of Bicchi's cost (default 0.001)
///   "pgr_budget":          {"max_evaluations": n, "time_limit_s": s}
///   "pgr_groups":          nc integer labels: contacts with the same label share one PGR contact state
///   "pgr_method":          "graspq" (default) | "syngrasp" (the SynGrasp toolbox's BruteForcePGR,
///                          reproduced with its quirks: quality/pgr_syngrasp.h)

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspq/quality/pgr_method.h"
#include "graspq/quality/robustness.h"

namespace graspq::app {

/// The robustness fields of one grasp, already in SI units.
struct RobustnessInput {
  bool has_hand_jacobian = false;  ///< The measures are computed only when J is given.
  Eigen::MatrixXd hand_jacobian;   ///< 3·nc × nq [m/rad].
  Eigen::MatrixXd synergies;       ///< nq × nz_max (empty: fully actuated).
  int activated_synergies = -1;    ///< −1: all columns.
  Eigen::MatrixXd joint_stiffness;  ///< nq × nq [N·m/rad] (empty: identity).
  quality::ContactStiffness contact_stiffness;  ///< [N/m].
  bool has_contact_stiffness = false;
  double min_force = 0.0;  ///< [N].
  quality::Vector6d external_wrench = quality::Vector6d::Zero();  ///< N, N·m.
  std::optional<quality::PcrMethod> pcr_method;
  std::optional<double> bicchi_k;
  std::optional<std::int64_t> pgr_max_evaluations;
  std::optional<double> pgr_time_limit_s;
  std::vector<int> pgr_groups;  ///< Empty: one PGR state per contact.
  std::optional<quality::PgrMethod> pgr_method;
};

/// Parses the robustness fields of `grasp` (a JSON object). `where` names the file in messages
/// ("grasp.json: hand_jacobian: ..."); `nc` is the number of contacts; `length_to_m` converts the
/// file's lengths to metres. Throws InputError on wrong types, ragged or non-finite matrices,
/// shapes that do not fit nc (J must have 3·nc rows), nz outside [0, columns of S], negative values.
RobustnessInput ParseRobustnessFields(const nlohmann::json& grasp, const std::string& where, int nc,
                                      double length_to_m = 1.0);

/// Assembles the library model from the contacts (SI), reference point, torque scale and the parsed
/// fields. Throws InputError (RobustnessModel::Validate) with the field named, prefixed by `where`.
quality::RobustnessModel MakeRobustnessModel(const std::vector<quality::Contact>& contacts,
                                             const Eigen::Vector3d& reference_point,
                                             double torque_scale, const RobustnessInput& input,
                                             const std::string& where);

/// The robustness fields of `model` in the form ParseRobustnessFields reads (SI units, "length_unit" m):
/// hand_jacobian, synergies and activated_synergies (when S is given), joint_stiffness (when given),
/// contact_stiffness (uniform, per contact or full), min_force, external_wrench (when non-zero). The
/// contacts, c and ρ are the grasp document's (GraspToJson). For reproducer files.
nlohmann::json RobustnessFieldsToJson(const quality::RobustnessModel& model);

/// {"value", "method", "status", "min_margin_N", "sigma_max_GKR", "internal_force_dimension",
///  "active_constraints": [{"contact", "margin", "value_N"}], "force_world_N": [[fx,fy,fz] per contact],
///  "internal_force_world_N": [...], "bicchi_cost" (bicchi only), "certificate": {"dual_bound_N",
///  "gap_N" (null when not finite), "primal_residual_N", "dual_residual", "solver_status",
///  "optimality_tolerance"}, "units", "conventions"}.
nlohmann::json PcrToJson(const quality::PcrResult& result, const quality::PcrOptions& options,
                         double torque_scale);

/// {"value", "method" (the PCR method of each combination), "pgr_method" ("graspq" | "syngrasp"), "status",
///  "best_combination": ["sticking", ...], "best_index", "best_pcr": {...},
///  "combinations": {"total", "evaluated", "pruned_rank", "pruned_bound", "unexplored"},
///  "upper_bound", "seconds"}.
nlohmann::json PgrToJson(const quality::PgrResult& result, const quality::PgrOptions& options,
                         double torque_scale);

/// {"dimension": d, "basis_world": 3·nc rows of d numbers (world components, contact-major),
///  "rank_grasp_matrix", "singular_values", "threshold"}.
nlohmann::json InternalForcesToJson(const quality::InternalForceBasis& basis);

/// Command-line overrides of the robustness settings (`graspq score`).
struct RobustnessCliOptions {
  std::string pcr_method;                 ///< "" (file, else exact) | exact | bicchi_cost.
  std::string pgr_method;                 ///< "" (file, else graspq) | graspq | syngrasp.
  std::int64_t pgr_max_evaluations = -1;  ///< < 0: the file's pgr_budget, else no limit.
  double pgr_time_limit_s = -1.0;         ///< < 0: the file's pgr_budget, else no limit.
  int threads = 1;                        ///< PGR worker threads.
  bool no_pgr = false;                    ///< Skip the PGR search.
};

/// Adds --pcr-method, --pgr-method, --pgr-max-evaluations, --pgr-time-limit, --pgr-threads and --no-pgr to `cmd`.
void AddRobustnessOptions(CLI::App& cmd, RobustnessCliOptions* options);

/// When `doc` gives "hand_jacobian": parses the robustness fields (see the file comment), computes
/// PCR, PGR and E, adds "PCR" and "PGR" to `*measures` and returns the "internal_forces" object.
/// Returns a null JSON value when the document has no hand_jacobian. `contacts` are the parsed
/// contacts (SI), `reference_point` / `torque_scale` the resolved conventions of the grasp (the same c
/// and ρ as Q_ε), `length_to_m` the file's length unit. Throws InputError naming `source` and the field.
nlohmann::json AddRobustnessMeasures(const nlohmann::json& doc, const std::string& source,
                                     const std::vector<quality::Contact>& contacts,
                                     const Eigen::Vector3d& reference_point, double torque_scale,
                                     double length_to_m, const RobustnessCliOptions& cli,
                                     nlohmann::json* measures);

/// A few human-readable lines (for `--format table`).
std::string RobustnessTable(const quality::PcrResult& pcr, const quality::PgrResult* pgr,
                            const quality::InternalForceBasis& basis);

}  // namespace graspq::app
