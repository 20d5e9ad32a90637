#pragma once
/// \file
/// Robustness measures of compliant, underactuated or synergy-driven grasps (Pozzi, Malvezzi,
/// Prattichizzo, "On grasp quality measures: grasp robustness and contact force distribution in
/// underactuated and compliant robotic hands", RA-L 2(1):329–336, 2017, Sec. IV):
///  - PCR, potential contact robustness (eq. (18)): how far the best controllable contact force
///    distribution is from violating any contact constraint, per unit of external wrench;
///  - PGR, potential grasp robustness (eq. (19)): the best PCR over the 3^nc contact-state combinations
///    (sticking / sliding / detached);
///  - the controllable internal forces E (eq. (20)).
/// Everything works on plain values (contacts, J, stiffnesses, S); see docs/robustness.md for the exact
/// conventions, units, the solver and the PGR search with its proven bounds.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "graspq/quality/contact.h"
#include "graspq/quality/internal_forces.h"
#include "graspq/quality/pgr_method.h"
#include "graspq/quality/socp.h"
#include "graspq/quality/stiffness.h"
#include "graspq/quality/types.h"

namespace graspq::quality {

/// The inputs of the robustness measures, as plain values (SI units, world components).
struct RobustnessModel {
  /// Contacts: p_WC, inward n_WC, friction μ, max_force f_max [N] (the bound on ‖f‖ in d_max).
  std::vector<Contact> contacts;
  Eigen::Vector3d reference_point = Eigen::Vector3d::Zero();  ///< c [m], moments are about c.
  double torque_scale = 1.0;  ///< ρ [m]: G's moment rows are divided by ρ (ComputeGraspMatrix).
  /// Hand Jacobian J, 3·nc × nq [m/rad]: rows 3i..3i+2 are the world velocity of contact i.
  Eigen::MatrixXd hand_jacobian;
  /// Joint stiffness Kq, nq × nq [N·m/rad], SPD. Empty means the identity (1 N·m/rad per joint).
  Eigen::MatrixXd joint_stiffness;
  /// Contact stiffness Ks (default diag(1000, 1000, 1000) N/m per contact in its frame).
  ContactStiffness contact_stiffness;
  /// Synergy matrix S, nq × nz_max. Empty means fully actuated (S = I, nz = nq).
  Eigen::MatrixXd synergies;
  /// Number of activated synergies nz (the first nz columns of S); −1 means all columns.
  int activated_synergies = -1;
  double min_force = 0.0;  ///< f_min ≥ 0 [N] in the normal-force margin d_c = f_n − f_min.
  /// Nominal external wrench w on the object: force [N] then moment about c [N·m] (world axes);
  /// internally the moment is divided by ρ like G's rows.
  Vector6d external_wrench = Vector6d::Zero();
  /// Include the force-magnitude margin d_max = f_max − ‖f‖. When false, PCR can be unbounded.
  bool limit_force_magnitude = true;
  /// PGR state groups: empty (every contact has its own state), or one label per contact; contacts with
  /// the same label (e.g. the patch points of one link) share one contact state in the PGR search,
  /// which then ranges over 3^groups combinations (a subset of the 3^nc: the PGR is ≤ the ungrouped one).
  std::vector<int> pgr_groups;

  /// Throws InputError naming the field: contacts (Contact::Validate), J shape (3·nc rows), Kq shape and
  /// SPD, Ks (ContactStiffnessMatrix), nz outside [0, columns of S], S rows ≠ nq, f_min < 0, ρ ≤ 0,
  /// non-finite values.
  void Validate() const;
  /// Number of activated synergies (nq when fully actuated).
  int ActiveSynergyCount() const;
};

/// Contact states of the PGR (eq. (19)).
enum class ContactState : std::uint8_t {
  kSticking = 0,  ///< Full 3-D force; margins d_c, d_f, d_max.
  kSliding = 1,   ///< Normal force only: column G_i n_i, row n_iᵀ J_i, stiffness 1/(n_iᵀ Ks_i⁻¹ n_i)
                  ///< (= k_n for the contact-frame model); margins d_c and d_max = f_max − |f_n|.
  kDetached = 2,  ///< Removed.
};

/// "sticking", "sliding", "detached".
const char* ContactStateName(ContactState state);

/// How the PCR of one contact-state combination is computed.
enum class PcrMethod {
  kExact,       ///< eq. (18): max_y min_k d_k(f(y)) / σ_max(G_K^R), an SOCP solved to a certified gap.
  kBicchiCost,  ///< SynGrasp / the paper: 1 / (V*/nc) with Bicchi's barrier-like cost V (see below).
};

/// "exact", "bicchi_cost".
const char* PcrMethodName(PcrMethod method);
/// Parses "exact" / "bicchi_cost"; throws InputError naming `field` otherwise.
PcrMethod ParsePcrMethod(const std::string& text, const std::string& field = "pcr_method");

/// Options of the PCR.
struct PcrOptions {
  PcrMethod method = PcrMethod::kExact;
  /// k [N] of Bicchi's cost v(σ) = 1/(2σ²) for σ < −k, (3/(2k⁴))σ² + (4/k³)σ + 3/k² otherwise.
  double bicchi_k = 0.001;
  InternalForceOptions internal_forces;  ///< Rank decisions for E.
  /// Interior point settings; the gap tolerance is relative to the force scale max(f_max, f_min, ‖f₀‖).
  SocpOptions socp;
  /// A min margin t* ≤ feasibility_tolerance · force scale counts as "no feasible force".
  double feasibility_tolerance = 1e-9;
  /// Exact method: `optimal` / `no_feasible_force` need the certified gap (dual_bound − t*) and the
  /// primal residual ≤ optimality_tolerance · F and the dual residual ‖c + Aᵀζ‖∞ ≤ optimality_tolerance
  /// (F = the force scale; docs/robustness.md "Status"); otherwise `solver_failure`. The default
  /// matches the interior point certificate's accuracy (~1e-6 relative, see docs).
  double optimality_tolerance = 1e-5;
  /// Without d_max: the recession test calls the margins unbounded when a unit direction of E raises
  /// every margin by more than recession_tolerance · (the largest margin rate on the unit ball), and
  /// bounded when its certified bound is below minus that.
  double recession_tolerance = 1e-9;
  /// Without d_max, when the recession test is inconclusive: the optimum is searched in ‖y‖ ≤
  /// capped_radius · F and reported as a lower bound with status `capped`.
  double capped_radius = 1e6;
  /// A combination's G_c counts as rank 6 iff σ_6(G_c) > grasp_rank_tolerance · σ_1(G) (G of all
  /// contacts sticking; a fixed reference keeps the PGR's rank lattice monotone).
  double grasp_rank_tolerance = 1e-6;

  /// Throws InputError on bicchi_k ≤ 0, tolerances outside their ranges, capped_radius ≤ 0, bad
  /// internal-force or SOCP options.
  void Validate() const;
};

/// Outcome of a PCR evaluation.
enum class PcrStatus {
  /// A strictly feasible force exists; value > 0, certified: gap and residuals within
  /// PcrOptions::optimality_tolerance.
  kOptimal,
  /// max_y min_k d_k ≤ feasibility_tolerance · F (certified like kOptimal): no controllable force
  /// meets every constraint; value 0.
  kNoFeasibleForce,
  kRankDeficient,  ///< rank(G_c) < 6: the contacts cannot resist every wrench; value 0.
  /// Only with limit_force_magnitude = false: a direction of E raises every margin (certified by the
  /// margins recomputed along it); value +inf, force_world is that direction.
  kUnbounded,
  /// The certificate does not meet the tolerances (or a solve failed): value is a lower bound (the
  /// force reported achieves it), dual_bound an upper bound on t* when finite.
  kSolverFailure,
  /// Only with limit_force_magnitude = false: the recession test could neither prove the margins
  /// bounded nor unbounded (the best direction's rate is within tolerance of 0). value is the optimum
  /// within ‖y‖ ≤ capped_radius · F, a lower bound on the PCR (which may be larger or infinite).
  kCapped,
};

/// "optimal", "no_feasible_force", "rank_deficient", "unbounded", "solver_failure", "capped".
const char* PcrStatusName(PcrStatus status);

/// Which margin of eq. (15).
enum class MarginKind {
  kNormalForce,  ///< d_c = f_n − f_min.
  kFriction,     ///< d_f = (μ f_n − ‖f_t‖)/√(1+μ²).
  kMaxForce,     ///< d_max = f_max − ‖f‖ (sliding: f_max − |f_n|).
};

/// "normal_force", "friction", "max_force".
const char* MarginKindName(MarginKind kind);

/// One margin at the optimum.
struct Margin {
  int contact = 0;  ///< Index in the model's contact list.
  MarginKind kind = MarginKind::kNormalForce;
  double value = 0.0;   ///< [N].
  /// Dual weight of this margin in the optimality certificate (exact method; the weights sum to 1;
  /// a positive weight marks an active constraint).
  double weight = 0.0;
};

/// Result of ComputePcr / ComputeCombinationPcr.
struct PcrResult {
  PcrStatus status = PcrStatus::kRankDeficient;
  PcrMethod method = PcrMethod::kExact;
  /// kExact: max(0, t*) / σ_max(G_K^R) [N when ρ is a length: wrench components are N, N·m/ρ].
  /// kBicchiCost: nc_active / V* [N²], or 0 when no feasible force exists.
  double value = 0.0;
  double min_margin = 0.0;  ///< t* = max_y min_k d_k [N] (may be negative).
  double sigma_max_right_inverse = 0.0;  ///< σ_max(G_K^R) of the combination (0 if rank deficient).
  double bicchi_cost = 0.0;  ///< V*/nc [1/N²] (kBicchiCost only).
  int internal_force_dimension = 0;  ///< dim E of the combination.
  int rank_grasp_matrix = 0;         ///< rank(G_c).
  Eigen::VectorXd y;  ///< Optimal coordinates in E's basis [N] (dim E).
  /// Contact forces f = −G_K^R w + E y at the optimum, world components, 3·nc (detached contacts 0).
  Eigen::VectorXd force_world;
  /// The controllable internal part E y, world components, 3·nc.
  Eigen::VectorXd internal_force_world;
  std::vector<Margin> margins;  ///< Every margin at the optimum, contact by contact.
  std::vector<Margin> active;   ///< Margins within 1e-6·(force scale) of t*, smallest first.
  /// Exact method: certified upper bound on t* [N] from the SOCP's dual certificate with its residual
  /// terms bounded (docs/robustness.md "Status"): t* ≤ dual_bound. +inf when none could be derived
  /// (unbounded, capped, or a residual too large to bound).
  double dual_bound = 0.0;
  double gap = 0.0;              ///< dual_bound − min_margin [N] (≥ 0 up to rounding).
  double primal_residual = 0.0;  ///< Largest cone violation of the SOCP point, × F [N] (0 if feasible).
  double dual_residual = 0.0;    ///< ‖c + Aᵀζ‖∞ of the (scaled) SOCP certificate [dimensionless].
  /// How the main SOCP solve ended (kOptimal when no SOCP was needed, dim E = 0).
  SocpStatus solver_status = SocpStatus::kOptimal;
  int newton_steps = 0;                 ///< SOCP (+ Bicchi) Newton steps.
  std::vector<ContactState> states;     ///< The combination evaluated (all sticking for ComputePcr).
};

/// Controllable internal forces of the all-sticking grasp: basis in world components (3·nc × d),
/// with K = (Ks⁻¹ + J Kq⁻¹ Jᵀ)⁻¹ and S the first nz columns. Throws InputError on invalid models.
InternalForceBasis ComputeInternalForces(const RobustnessModel& model,
                                         const InternalForceOptions& options = {});

/// PCR (eq. (18)) of the all-sticking grasp. Throws InputError on an invalid model or options.
PcrResult ComputePcr(const RobustnessModel& model, const PcrOptions& options = {});

/// PCR of one contact-state combination (one state per contact; see ContactState). The reference
/// point, external wrench and all contact data stay those of the model (no re-centring).
/// Throws InputError on invalid input or a state vector of the wrong size.
PcrResult ComputeCombinationPcr(const RobustnessModel& model,
                                const std::vector<ContactState>& states,
                                const PcrOptions& options = {});

/// Options of the PGR search.
struct PgrOptions {
  /// Which PGR definition: graspq's (default) or the SynGrasp reproduction (pgr_syngrasp.h).
  PgrMethod method = PgrMethod::kGraspq;
  PcrOptions pcr;  ///< How each combination's PCR is computed.
  /// Budget: at most this many combinations whose PCR is evaluated (0 = no limit).
  std::int64_t max_evaluations = 0;
  /// Budget: wall-clock seconds (0 = no limit); checked between batches (not deterministic).
  double time_limit_seconds = 0.0;
  int threads = 1;  ///< Worker threads; the result does not depend on it.
  /// Rank-lattice and bound pruning. false = exhaustive: every combination is evaluated.
  bool prune = true;
  int batch_size = 32;     ///< Combinations per parallel batch (fixed: keeps counts deterministic).
  bool warm_start = true;  ///< Start each SOCP from the all-sticking optimum projected on its E.

  /// Throws InputError on negative budgets, threads < 1, batch_size < 1 or bad PCR options.
  void Validate() const;
};

/// How the PGR search ended.
enum class PgrStatus {
  kOptimal,           ///< Every combination was evaluated or provably pruned.
  kEvaluationBudget,  ///< max_evaluations reached: value is the best found so far.
  kTimeLimit,         ///< time_limit_seconds reached: value is the best found so far.
};

/// "optimal", "evaluation_budget", "time_limit".
const char* PgrStatusName(PgrStatus status);

/// Result of ComputePgr.
struct PgrResult {
  PgrStatus status = PgrStatus::kOptimal;
  double value = 0.0;  ///< PGR = max over combinations of their PCR (0 if none is feasible).
  /// The best combination (ties: the lowest index, contact 0 most significant, sticking < sliding
  /// < detached, i.e. SynGrasp's permn order); all sticking when value is 0.
  std::vector<ContactState> best_combination;
  std::int64_t best_index = 0;
  PcrResult best;  ///< Its PCR evaluation.
  std::int64_t total = 0;          ///< 3^groups (3^nc without RobustnessModel::pgr_groups).
  std::int64_t evaluated = 0;      ///< Combinations whose PCR was computed.
  std::int64_t pruned_rank = 0;    ///< Skipped because rank(G_c) < 6 (lattice pruning included).
  std::int64_t pruned_bound = 0;   ///< Skipped because an upper bound was below the best value.
  std::int64_t unexplored = 0;     ///< Left when a budget ended the search.
  /// Upper bound on the true PGR: value when optimal; otherwise the largest bound of what is left
  /// (+inf if not known).
  double upper_bound = 0.0;
  double seconds = 0.0;  ///< Wall time.
};

/// PGR (eq. (19)) by a pruned best-first search over the 3^g combinations of the g state groups
/// (RobustnessModel::pgr_groups; g = nc without groups); see docs/robustness.md for the bounds and why
/// they are valid. Combinations are indexed over the groups (best_index; best_combination is per
/// contact). The time budget is checked during the whole search. Throws InputError on invalid input
/// and when g > kMaxPgrGroups.
PgrResult ComputePgr(const RobustnessModel& model, const PgrOptions& options = {});

/// Most state groups ComputePgr accepts (3^39 < 2^63 indexes the combinations).
inline constexpr int kMaxPgrGroups = 39;

/// Index of a combination in permn order (contact 0 most significant, state codes 0/1/2).
std::int64_t CombinationIndex(const std::vector<ContactState>& states);
/// Inverse of CombinationIndex for nc contacts.
std::vector<ContactState> CombinationFromIndex(std::int64_t index, int nc);

}  // namespace graspq::quality
