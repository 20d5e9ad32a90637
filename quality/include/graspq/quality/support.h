#pragma once
/// \file
/// Support functions h(u) = max_{w ∈ GWS} u·w of the grasp wrench spaces, and a maximiser (a
/// support point), without enumerating any Minkowski points:
///   h_S(u) = max_j h_j(u),   h_F(u) = Σ_j h_j(u),   h_U(u) = Σ_a max_{j ∈ a} A_aj h_j(u),
/// where h_j(u) = max_{w ∈ W_j} u·w ≥ 0 is contact j's support (W_j contains the origin). For a
/// linear cone h_j(u) = max(0, max_k u·v_jk) over the vertices v_jk; for an exact cone it is the
/// closed form of ExactContactSupport applied to v = R_WCᵀ G_jᵀ u. Derivations: docs/measures.md.
///
/// All functions are pure and thread-safe.

#include <Eigen/Core>

#include "graspq/quality/grasp.h"
#include "graspq/quality/types.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::quality {

/// Maximiser of a contact's force set for one direction, in contact-frame components.
struct ContactSupportPoint {
  double value = 0.0;                                 ///< The support value (≥ 0).
  Eigen::Vector3d force_C = Eigen::Vector3d::Zero();  ///< Force (t1, t2, n components) [N].
  double torsion = 0.0;                               ///< Torsional moment about n [N·m].
};

/// Closed-form support of one contact's exact force set: the maximum of v·f + v_τ·τ_n over
///  - normal bound:    ‖f_t‖ ≤ μ f_n, 0 ≤ f_n ≤ f_max, |τ_n| ≤ γ f_n:
///        f_max · max(0, v_n + μ‖v_t‖ + γ|v_τ|)
///  - magnitude bound: ‖f_t‖ ≤ μ f_n, ‖f‖ ≤ f_max, |τ_n| ≤ γ f_n: with v'_n = v_n + γ|v_τ|,
///        f_max · ‖(v_t, v'_n)‖                            if ‖v_t‖ ≤ μ v'_n (inside the cone),
///        f_max · max(0, (v'_n + μ‖v_t‖) / √(1 + μ²))     otherwise,
/// where v = (v_t1, v_t2, v_n) are contact-frame components, v_t = (v_t1, v_t2), and γ = 0 for a
/// hard finger. Also returns a maximiser. Preconditions (not checked): μ, γ, f_max ≥ 0, finite.
ContactSupportPoint ExactContactSupport(const Eigen::Vector3d& v_C, double v_torsion,
                                        double friction, double torsional_friction,
                                        double max_force, ForceBound bound);

/// Support of one contact's wrench set W_j for wrench direction u: h_j(u) = max_{w ∈ W_j} u·w ≥ 0.
/// If `argmax` is not null it receives a maximiser (a vertex for a linear cone; the origin if h_j =
/// 0).
double ContactWrenchSupport(const ContactWrenchSet& set, ConeModel model, const Vector6d& u,
                            Vector6d* argmax = nullptr);

/// Support function of the wrench space `model` for any u ∈ R^6 (positively homogeneous: h(t·u) =
/// t·h(u), t ≥ 0). If `support_point` is not null it receives s(u) ∈ GWS with u·s(u) = h(u).
double EvaluateSupport(const WrenchSpaceModel& model, const Vector6d& u,
                       Vector6d* support_point = nullptr);

}  // namespace graspq::quality
