#pragma once
/// \file
/// Q_ε under contact uncertainty (the paper's Sec. VI future work; docs/measures.md, "Quality under
/// uncertainty"): a certified lower bound on the worst Q_ε over every grasp whose contacts lie within r_j
/// of their nominal points and whose contact frames are turned by at most θ_j (the friction cone and force
/// bound travel with the normal), an upper bound on that worst case from explicit perturbed grasps, and
/// the independent-contact-region radius: the largest uniform r for which the certified worst case stays
/// above a threshold (force closure by default).
///
/// The reference point c and torque radius ρ are those of the nominal grasp and held fixed (the object
/// does not move with the contacts); the force bounds f_max,j and the actuation matrix are held fixed.
/// Under force_limits statics the hand's posture is held fixed and a contact that moves by Δp on its
/// link has the Jacobian J − [Δp]× J_ω (HandStatics::angular_jacobians); the bound is then
/// σ·(L − Δ) with σ ≤ 1 the scale at which every nominal force set, turned with its normals and
/// moved with its points, stays within the joint limits (docs/measures.md, "Uncertainty under statics").

#include <cstdint>
#include <optional>
#include <vector>

#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::quality {

/// How far one contact may be from its nominal placement.
struct ContactUncertainty {
  double position = 0.0;      ///< r ≥ 0 [m]: the contact point is anywhere within r of the nominal one.
  double normal_angle = 0.0;  ///< θ ∈ [0, π/2) [rad]: the contact frame is turned by at most θ.
  /// Throws InputError naming "contact <index>: uncertainty.position" / ".normal_angle" and the value.
  void Validate(int index) const;
};

/// How far the object may be from its nominal pose relative to the hand: its reference point c within
/// τ of the nominal one and its orientation turned by at most φ about c. Seen from the object (where c
/// is fixed), every contact then moves by at most τ + 2 sin(φ/2)·‖p_j − c‖ and its frame turns by at most
/// φ (docs/measures.md, "Object-pose uncertainty").
struct ObjectPoseUncertainty {
  double translation = 0.0;  ///< τ ≥ 0 [m].
  double rotation = 0.0;     ///< φ ∈ [0, π/2) [rad].
  bool Active() const { return translation > 0.0 || rotation > 0.0; }
  /// Throws InputError naming "uncertainty.object_pose.translation" / ".rotation" and the value.
  void Validate() const;
};

/// The per-contact set that covers the contacts' own uncertainty `uncertainty` and the object-pose
/// uncertainty `pose` together, about reference point c: r_j + τ + 2 sin(φ/2)·‖p_j − c‖ and θ_j + φ.
/// Throws InputError naming the contact if some θ_j + φ reaches π/2, or on a size mismatch.
std::vector<ContactUncertainty> CombineObjectPoseUncertainty(const std::vector<Contact>& contacts,
                                                             const Eigen::Vector3d& c,
                                                             const std::vector<ContactUncertainty>& uncertainty,
                                                             const ObjectPoseUncertainty& pose);

/// Options of ComputeWorstCaseEpsilon.
struct WorstCaseOptions {
  EpsilonOptions epsilon;     ///< For the nominal grasp and every perturbed grasp.
  int samples = 32;           ///< Perturbed grasps for the upper bound (extreme points of the set); ≥ 0.
  std::uint64_t seed = 1;     ///< Seed of the sampled perturbations (deterministic given the seed).
  bool icr = false;           ///< Also compute the independent-contact-region radius.
  double icr_threshold = 0.0; ///< The ICR keeps the certified worst-case Q above this [N] (≥ 0).
  /// Part of the uncertainty set: the object's pose error, on top of every contact's own uncertainty
  /// (the bound covers CombineObjectPoseUncertainty; the samples move the object rigidly, then each contact).
  ObjectPoseUncertainty object_pose;
  /// Throws InputError naming the field if an option is out of range.
  void Validate() const;
};

/// What the worst case is known to be.
enum class WorstCaseStatus {
  kCertified,        ///< Every grasp of the set is force closure with Q ≥ lower > 0.
  /// The certified bound is ≤ 0 (the set is too large for it to prove anything) and no sampled grasp
  /// lost force closure: 0 ≤ worst Q ≤ upper.
  kVacuous,
  kNotRobust,        ///< A sampled grasp of the set is not force closure: the worst Q is 0 (witness kept).
  kNotForceClosure,  ///< The nominal grasp is not force closure (or degenerate): worst Q = 0.
  kUndecided,        ///< The nominal Q_ε is undecided (exact cones at the boundary): 0 ≤ worst Q ≤ upper.
  /// force_limits statics with a transmission or structure (T, N) in GWS_S or GWS_U: the force set has
  /// equality rows (τ ∈ range[T N]) that a moved contact does not keep, so no bound is certified
  /// (0 ≤ worst Q ≤ upper from the samples). An underactuated finger whose contact moves is in
  /// general not in equilibrium: physics, not a missing bound.
  kNotCertifiable,
};

/// "certified" / "vacuous" / "not_robust" / "not_force_closure" / "undecided" / "not_certifiable".
const char* ToString(WorstCaseStatus status);

/// Result of ComputeWorstCaseEpsilon. Wrench quantities in N (moments divided by ρ).
struct WorstCaseResult {
  WrenchSpace space = WrenchSpace::kF;
  WorstCaseStatus status = WorstCaseStatus::kNotForceClosure;
  double lower = 0.0;  ///< Certified: every grasp of the set has Q_ε ≥ lower (0 unless kCertified).
  double upper = 0.0;  ///< min over the nominal and the sampled grasps of their certified upper bounds.
  /// Δ: the bound on how far any support value of the GWS can move within the set (lower = L_nominal − Δ).
  double support_shift = 0.0;
  /// σ ∈ (0, 1]: lower = σ·(L_nominal − Δ). 1 unless force_limits statics (StaticsSupportShift).
  double force_scale = 1.0;
  EpsilonResult nominal;             ///< Q_ε of the nominal grasp.
  int samples = 0;                   ///< Perturbed grasps evaluated.
  int worst_sample = -1;             ///< The sample that gave `upper` (-1: the nominal grasp).
  /// kNotRobust: the contact points and inward normals of the witness grasp (world, SI).
  std::vector<Contact> witness;
  /// WorstCaseOptions::icr: the largest uniform contact radius r [m] (0: none); an object-pose uncertainty
  /// stays on top of it.
  std::optional<double> icr_radius;
  std::vector<ContactUncertainty> uncertainty;  ///< The contacts' own set, one per contact.
  /// The set the bound covers: `uncertainty` combined with the object pose (CombineObjectPoseUncertainty).
  std::vector<ContactUncertainty> combined;
  ObjectPoseUncertainty object_pose;  ///< WorstCaseOptions::object_pose.
  WrenchConventions conventions;     ///< Of the nominal grasp (held fixed over the set).
};

/// δ_j for every contact of `model`: a bound [N] on how far any point of contact j's wrench set W_j can
/// move when the contact moves within its uncertainty (Hausdorff distance between W_j and any perturbed
/// W'_j). docs/measures.md derives it: δ_j = F̄_j·√((2 sin(θ_j/2))² + ((r_j + ‖p_j − c‖·2 sin(θ_j/2))/ρ)²)
/// + γ_j F̄_j·2 sin(θ_j/2)/ρ with F̄_j the largest ‖f‖ of the contact's force set.
std::vector<double> ContactWrenchShifts(const WrenchSpaceModel& model, const std::vector<Contact>& contacts,
                                        const std::vector<ContactUncertainty>& uncertainty);

/// Δ = Σ_groups max_{j ∈ group} w_j δ_j: no support value h(u), ‖u‖ = 1, of the GWS moves by more
/// within the set. Throws InputError for force_limits statics (see StaticsSupportShift).
double SupportShiftBound(const WrenchSpaceModel& model, const std::vector<Contact>& contacts,
                         const std::vector<ContactUncertainty>& uncertainty);

/// force_limits statics: every grasp of the uncertainty set has h'(u) ≥ scale·(h(u) − shift) for every
/// unit u, where h is the nominal statics GWS's support (docs/measures.md, "Uncertainty under statics").
struct StaticsShift {
  /// False (kNotCertifiable) for S / U when [T N] is not square and invertible (equality balance rows) or
  /// when a moved contact could push a one-sided reaction (a joint stop) or a zero effort limit across 0.
  bool certifiable = true;
  double scale = 1.0;       ///< σ ∈ (0, 1].
  double shift = 0.0;       ///< Δ [N].
};

/// The StaticsShift of a statics `model` for the hand's statics `statics` (with angular_jacobians) and
/// one ContactUncertainty per contact. Throws InputError naming "statics.angular_jacobians"
/// (hand_angular_jacobian in a grasp file) when they are missing, or if the model is not statics.
StaticsShift StaticsSupportShift(const WrenchSpaceModel& model, const std::vector<Contact>& contacts,
                                 const HandStatics& statics, const std::vector<ContactUncertainty>& uncertainty);

/// The certified worst-case lower bound L − Δ of a nominal certified lower bound L and a support shift Δ,
/// with the rounding of Δ's evaluation covered (may be ≤ 0: then it certifies nothing).
double CertifiedWorstCaseLower(double nominal_lower, double support_shift);

/// The certified worst-case lower bound over the set `combined` (one entry per contact, object pose
/// included) of `model` = BuildWrenchSpace(grasp, ·) with nominal certified lower bound L: L − Δ, or
/// σ·(L − Δ) under force_limits statics (≤ 0: certifies nothing); std::nullopt when the statics set is
/// not certifiable (kNotCertifiable). Throws as SupportShiftBound / StaticsSupportShift.
std::optional<double> WorstCaseLowerBound(const WrenchSpaceModel& model, const Grasp& grasp,
                                          const std::vector<ContactUncertainty>& combined, double nominal_lower);

/// `nominal` with contact j moved by dp[j] (world, m) and its frame turned by R[j] (normal R n, tangent R t1),
/// the reference point and torque radius fixed at `conventions`. Under force_limits statics each contact's
/// Jacobian becomes J_j − [dp_j]× J_ω,j (the point moves on its link; needs angular_jacobians).
Grasp PerturbGrasp(const Grasp& nominal, const WrenchConventions& conventions,
                   const std::vector<Eigen::Vector3d>& dp, const std::vector<Eigen::Matrix3d>& R);

/// The worst-case Q_ε of GWS_space over the uncertainty set (one ContactUncertainty per contact).
/// Throws InputError for invalid input (as ComputeEpsilon, a size mismatch, invalid uncertainty or
/// options, force_limits statics without angular Jacobians) and InternalError with the case if a sampled grasp's certified upper
/// bound falls below the certified worst-case lower bound (a defect, never hidden).
WorstCaseResult ComputeWorstCaseEpsilon(const Grasp& grasp, WrenchSpace space,
                                        const std::vector<ContactUncertainty>& uncertainty,
                                        const WorstCaseOptions& options = {});

}  // namespace graspq::quality
