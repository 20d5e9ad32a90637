#pragma once
/// \file
/// From the contacts of a closed hand to a scored grasp: builds the quality::Grasp (contacts with
/// friction and realizable force bounds, actuation matrix A, reference point and torque radius) and the
/// quality::RobustnessModel (hand Jacobian, stiffness, synergy matrix), then evaluates the planner's
/// objective with early rejection.
///
/// Conventions (recorded in every output, docs/planner.md):
///  - reference point c = the object's centre of mass in world; torque radius ρ = the object's torque
///    radius (largest distance from the centre of mass to the surface); both stored explicitly;
///  - every contact has friction `friction`, contact model `contact_model`; its f_max is the realizable
///    normal force from the joint torque limits (quality::ComputeRealizableForces, per finger);
///    contacts no torque limit bounds get `default_max_force`; contacts on links no joint moves (the
///    palm) get `palm_max_force`;
///  - A = kinematics::ActuationMatrix of the hand's actuators for the contact links, plus a row
///    "wrist" for contacts that no actuator reaches (the palm: the arm pushes it);
///  - the robustness model uses J from kinematics (3·nc × nq, world), Kq = diag(joint_stiffness),
///    contact stiffness `contact_stiffness`, and S = the pre-shape's synergy columns for a synergy
///    pre-shape, else the actuation synergy matrix (actuator transmission ratios, nq × n_a).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/preshape.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp.h"
#include "graspq/quality/realizable_forces.h"
#include "graspq/quality/robustness.h"
#include "graspq/quality/uncertainty.h"

namespace graspq::planner {

/// What the planner maximises.
enum class Objective {
  kQU,  ///< Q_U (Ferrari–Canny over GWS_U with the hand's actuation matrix). Default.
  kQF,  ///< Q_F (every contact bounded on its own).
  kQS,  ///< Q_S (the sum of contact forces bounded).
  kPCR, ///< PCR of the all-sticking grasp (exact method), evaluated when the wrench space has rank 6.
  kPGR, ///< PGR, evaluated when the wrench space has rank 6.
  /// Lexicographic "force closure first, then PGR": grasps that are not force closure under Q_U are
  /// rejected; the survivors are ranked by PGR.
  kForceClosureThenPGR,
  /// The certified worst case of Q_U over the contact uncertainty (ScoringOptions::uncertainty_position,
  /// the patch's normal spread): Q_U's certified lower bound less the support shift Δ
  /// (quality/uncertainty.h); grasps whose worst case is not certified positive are rejected.
  kRobustQU,
};

/// "qu", "qf", "qs", "pcr", "pgr", "fc_pgr", "robust_qu".
const char* ObjectiveName(Objective objective);
/// Inverse of ObjectiveName; throws InputError listing the valid names.
Objective ParseObjective(const std::string& name);
/// True for the objectives that need the robustness measures (pcr, pgr, fc_pgr).
bool NeedsRobustness(Objective objective);

/// What drives the hand under force_limits = statics.
enum class StaticsActuation {
  kHand,       ///< The hand's actuators (or independent joints).
  kSynergies,  ///< The pre-shape's nz postural synergies.
};

/// "hand" / "synergies".
const char* StaticsActuationName(StaticsActuation actuation);
/// Inverse of StaticsActuationName; throws InputError naming the valid values.
StaticsActuation ParseStaticsActuation(const std::string& name);

/// Options of the grasp model and the measures.
struct ScoringOptions {
  double friction = 0.5;  ///< μ of every contact (≥ 0).
  quality::ContactModel contact_model = quality::ContactModel::kHardFinger;
  double torsional_friction = 0.0;  ///< γ [m] for soft-finger contacts (≥ 0).
  quality::ForceBound force_bound = quality::ForceBound::kNormal;
  quality::ConeOptions cone;          ///< Linear, 8 edges by default.
  double default_max_force = 10.0;    ///< f_max [N] of contacts no joint torque limit bounds (> 0).
  double palm_max_force = 10.0;       ///< f_max [N] of contacts on links no joint moves (> 0).
  /// Force-limit model of Q_S/Q_F/Q_U: kPaper (default for now: Sec. III-C scalars,
  /// default_max_force / palm_max_force as above) or kStatics (the hand's statics, hand_statics.h;
  /// not yet the default: see notes/22.md, the Q_ε loop can fail to converge on LP supports).
  /// kGiven is refused.
  quality::ForceLimitModel force_limits = quality::ForceLimitModel::kPaper;
  /// kStatics: cap [N] of the normal force on each moving link (its contacts share it): the force
  /// the link's structure, not a joint, resists (without it, a force in the null space of Jᵀ is
  /// unbounded). Palm links are capped at palm_max_force. > 0.
  double link_force_cap = 100.0;
  /// kStatics: what drives the hand. kHand: its actuators (hand_statics.h). kSynergies: the nz
  /// postural synergies of a synergy pre-shape (the synergy-aware wrench space: τ = S e, Q changes
  /// with nz); needs a synergy pre-shape (InputError otherwise).
  StaticsActuation statics_actuation = StaticsActuation::kHand;
  /// kStatics: joints the closing left at a position limit get a one-sided structure reaction (the
  /// mechanical stop; JointsAtStops, HandStaticsOptions::stops). What holds an underactuated finger
  /// whose distal joints have no contact (docs/measures.md).
  bool joint_stops = true;
  quality::EpsilonOptions epsilon;    ///< Q_ε computation (the same defaults as `graspq score`).
  quality::ContactStiffness contact_stiffness;  ///< Ks for PCR/PGR (default 1000 N/m).
  double min_force = 0.0;             ///< f_min [N] of the PCR margins (≥ 0).
  quality::PcrOptions pcr;            ///< PCR method and solver.
  /// PGR budget of combination evaluations during the search (0 = none: exhaustive with pruning).
  std::int64_t pgr_max_evaluations = 400;
  /// Contact uncertainty of robust_qu (ContactUncertaintyOf): every contact anywhere within this radius
  /// [m] of where the closing put it (default: the closing's default contact tolerance, 1 mm), ≥ 0.
  double uncertainty_position = 1e-3;
  /// Floor [rad] of each contact's normal uncertainty, which is otherwise the spread of the normals of its
  /// link's patch points (the surface's normal variation over the patch); in [0, π/2).
  double uncertainty_normal_angle = 0.0;
  /// robust_qu: the object's pose error relative to the hand (translation [m], rotation [rad] about the
  /// grasp's reference point), on top of the contact uncertainty (quality::CombineObjectPoseUncertainty).
  quality::ObjectPoseUncertainty uncertainty_object_pose;
  /// Also compute the worst case (with 8 sampled extreme grasps and the ICR radius) in ComputeMeasures
  /// (GraspMeasures::q_u_worst). The planner sets it for robust_qu.
  bool report_uncertainty = false;
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// A grasp ready for the measures.
struct GraspModel {
  quality::Grasp grasp;  ///< Contacts (finger and link labels, f_max), A, c, ρ, cone, force bound, object.
  std::vector<int> contact_links;               ///< Hand link of each contact.
  std::vector<std::string> contact_actuators;   ///< Label of each contact's row of A.
  /// Row labels of A: one row per actuator group (contacts moved by the same actuators,
  /// kinematics::GroupContactsByInputs), labelled with those actuators' names '+'-joined; maybe "wrist".
  std::vector<std::string> actuator_labels;
  quality::RealizableForces realizable;         ///< From the joint torque limits.
  Eigen::MatrixXd hand_jacobian;                ///< J, 3·nc × nq (world).
  Eigen::VectorXd joint_torque_limits;          ///< nq torque limits used [N·m] (+inf where none).
  /// force_limits = statics: per actuator "actuator_effort" / "joint_efforts" (fallback), and how
  /// the transmission was modelled (HandStaticsModel::transmission).
  std::vector<std::string> actuator_effort_source;
  std::string statics_transmission;
  int statics_stops_used = 0;     ///< One-sided joint stops in the statics (HandStaticsModel).
  int statics_stops_dropped = 0;  ///< Stops left out (in the span of the actuation).
  quality::RobustnessModel robustness;          ///< Filled for PCR/PGR (see the file comment).
};

/// Builds the grasp model of the hand at (X_WH, q) with the given contacts (from CloseHand).
/// `blocked_links`: links the closing stopped on an obstacle or another link (ClosingResult), for the
/// joint stops of force_limits statics (BlockedLinkStops).
/// Throws InputError if there are no contacts or sizes differ.
GraspModel BuildGraspModel(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                           const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_WH,
                           const Eigen::VectorXd& q, const std::vector<HandContact>& contacts,
                           const PreshapeModel& preshape, const ScoringOptions& options,
                           const std::vector<int>& blocked_links = {});

/// Why a candidate was dropped by EvaluateObjective ("" when it was not).
inline constexpr const char* kRejectDegenerate = "degenerate_wrench_space";
inline constexpr const char* kRejectNotForceClosure = "not_force_closure";
inline constexpr const char* kRejectBound = "upper_bound_below_kth_best";
inline constexpr const char* kRejectZeroRobustness = "zero_robustness";
inline constexpr const char* kRejectWorstCaseNotCertified = "worst_case_not_certified";

/// Value of the objective for one grasp.
struct ObjectiveValue {
  double score = 0.0;          ///< The objective (Q [N], PCR [N], PGR [N]); 0 when rejected.
  bool force_closure = false;  ///< Q_U > 0 (known for qu/fc_pgr, Q_F/Q_S for qf/qs; false if not computed).
  double upper_bound = 0.0;    ///< Certified upper bound of Q from the cheap support queries (qu/qf/qs/fc_pgr).
  std::string rejection;       ///< Rejection reason constant, "" if accepted.
  std::optional<quality::EpsilonResult> epsilon;  ///< The Q_ε computed, if any.
  std::optional<quality::PcrResult> pcr;          ///< kPCR.
  std::optional<quality::PgrResult> pgr;          ///< kPGR, kForceClosureThenPGR.
  int support_queries = 0;     ///< Support-function evaluations, bound included.
};

/// The contact uncertainty of a grasp model: position radius options.uncertainty_position for every
/// contact; normal angle the largest angle between the contact's normal and the normals of the other
/// contacts on its link (its patch points), at least options.uncertainty_normal_angle, below π/2.
std::vector<quality::ContactUncertainty> ContactUncertaintyOf(const GraspModel& model, const ScoringOptions& options);

/// The options of a returned grasp's worst case (GraspMeasures::q_u_worst): the scoring's Q_ε options, 8
/// sampled extreme grasps (seed 1) for the upper bound, and the ICR radius.
quality::WorstCaseOptions WorstCaseOptionsOf(const ScoringOptions& options);

/// Evaluates `objective`. For qu/qf/qs (and the force-closure stage of fc_pgr): rank test of the wrench
/// space (degenerate → rejected), then the certified upper bound min_u h(u) over the 12 directions ±e_i;
/// if it is ≤ `threshold` the grasp cannot beat the current k-th best and is rejected without computing
/// Q; otherwise Q_ε is computed. For pcr/pgr the rank test filters and the robustness measure is computed.
ObjectiveValue EvaluateObjective(const GraspModel& model, Objective objective, const ScoringOptions& options,
                                 double threshold = 0.0);

/// Every measure of a returned grasp: Q_S, Q_F, Q_U always; PCR and PGR when `robustness` is true.
struct GraspMeasures {
  quality::EpsilonResult q_s, q_f, q_u;
  /// ScoringOptions::report_uncertainty: the worst case of Q_U over ContactUncertaintyOf.
  std::optional<quality::WorstCaseResult> q_u_worst;
  std::optional<quality::PcrResult> pcr;
  std::optional<quality::PgrResult> pgr;
};

/// Computes GraspMeasures with the options' conventions.
GraspMeasures ComputeMeasures(const GraspModel& model, const ScoringOptions& options, bool robustness);

}  // namespace graspq::planner
