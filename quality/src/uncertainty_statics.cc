// The support shift of a force_limits statics wrench space under contact uncertainty (uncertainty.h,
// StaticsSupportShift); derived in docs/measures.md, "Uncertainty under statics" (Lemmas 6–8).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/LU>

#include "graspq/common/error.h"
#include "graspq/quality/statics_force_set.h"
#include "graspq/quality/uncertainty.h"

namespace graspq::quality {
namespace {

/// 2 sin(θ/2): the largest ‖R v − v‖ / ‖v‖ over rotations R by at most θ.
double Chord(double theta) { return 2.0 * std::sin(0.5 * theta); }

/// |[T N]⁻¹| entry-wise (rows: the actuators, then the structure columns) when [T N] is square and
/// invertible; nullopt otherwise (then the balance rows include equalities τ ∈ range[T N] that a moved
/// contact does not keep). The inverse is rounded up by a relative 1e-9 (its floating-point error is of
/// the order of cond·ε, and the statics LP's rows are themselves computed to that accuracy).
std::optional<Eigen::MatrixXd> AbsoluteBalanceInverse(const HandStatics& statics) {
  const Eigen::Index nq = statics.joint_torque_limits.size();
  const Eigen::Index ne = statics.transmission.cols();
  const Eigen::Index ns = statics.structure.cols();
  if (ne + ns != nq) return std::nullopt;
  Eigen::MatrixXd M(nq, nq);
  if (ne > 0) M.leftCols(ne) = statics.transmission;
  if (ns > 0) M.rightCols(ns) = statics.structure;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  lu.setThreshold(1e-10);
  if (!lu.isInvertible()) return std::nullopt;
  return Eigen::MatrixXd(lu.inverse().cwiseAbs() * (1.0 + 1e-9));
}

/// The limits lo ≤ x ≤ hi of each balance unknown (actuator efforts, then structure torques).
void BalanceLimits(const HandStatics& statics, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const Eigen::Index ne = statics.transmission.cols();
  const Eigen::Index ns = statics.structure.cols();
  lo->setConstant(ne + ns, -kInf);
  hi->setConstant(ne + ns, kInf);
  if (ne > 0) {
    lo->head(ne) = statics.effort_lower;
    hi->head(ne) = statics.effort_upper;
  }
  if (ns > 0 && statics.structure_lower.size() == ns) {
    lo->tail(ns) = statics.structure_lower;
    hi->tail(ns) = statics.structure_upper;
  }
}

/// σ ≤ x̄ / (x̄ + d) for a limit x̄ (≥ 0) that a quantity within x̄ may exceed by d after the perturbation;
/// nullopt if x̄ = 0 < d (no scaling keeps it: a one-sided reaction at 0, for instance).
std::optional<double> LimitScale(double limit, double d) {
  if (!std::isfinite(limit) || d <= 0.0) return 1.0;
  if (limit <= 0.0) return std::nullopt;
  return limit / (limit + d);
}

/// The largest σ ≤ 1 for which σ·(a nominal force set) is feasible for every perturbed hand whose joint
/// torques move by at most `extra` (Lemma 6; with `inverse`, also the efforts and structure torques,
/// Lemma 8); nullopt if none is.
std::optional<double> FeasibleScale(const HandStatics& statics, const Eigen::VectorXd& extra,
                                    const std::optional<Eigen::MatrixXd>& inverse) {
  double scale = 1.0;
  for (Eigen::Index k = 0; k < extra.size(); ++k) {
    scale = std::min(scale, *LimitScale(statics.joint_torque_limits[k], extra[k]));
  }
  if (!inverse) return scale;
  const Eigen::VectorXd d = *inverse * extra;
  Eigen::VectorXd lo, hi;
  BalanceLimits(statics, &lo, &hi);
  for (Eigen::Index a = 0; a < d.size(); ++a) {
    for (double limit : {hi[a], -lo[a]}) {
      const std::optional<double> s = LimitScale(limit, d[a]);
      if (!s) return std::nullopt;
      scale = std::min(scale, *s);
    }
  }
  return scale;
}

}  // namespace

StaticsShift StaticsSupportShift(const WrenchSpaceModel& model, const std::vector<Contact>& contacts,
                                 const HandStatics& statics, const std::vector<ContactUncertainty>& uncertainty) {
  GRASPQ_THROW_UNLESS(model.statics != nullptr, "StaticsSupportShift: the wrench space is not force_limits statics");
  const std::size_t nc = model.contacts.size();
  GRASPQ_THROW_UNLESS(uncertainty.size() == nc && contacts.size() == nc,
                      "uncertainty: one entry per contact expected (", nc, "), got ", uncertainty.size());
  GRASPQ_THROW_UNLESS(statics.angular_jacobians.size() == nc,
                      "statics.angular_jacobians (hand_angular_jacobian in a grasp file): the worst case under "
                      "force_limits statics needs the angular Jacobian of every contact's link, got ",
                      statics.angular_jacobians.size(), " for ", nc, " contacts");
  StaticsShift out;
  // S and U keep the balance rows of a transmission or structure (docs/measures.md, Lemma 8): covered when
  // [T N] is square and invertible (efforts e = [T N]⁻¹τ, no equalities), not otherwise.
  std::optional<Eigen::MatrixXd> inverse;
  if (model.space != WrenchSpace::kF && !statics.IndependentJoints()) {
    inverse = AbsoluteBalanceInverse(statics);
    if (!inverse) {
      out.certifiable = false;
      return out;
    }
  }
  const StaticsSpace& space = *model.statics;
  const double rho = model.conventions.torque_radius;
  const Eigen::Vector3d& c = model.conventions.reference_point;
  const Eigen::Index nq = statics.joint_torque_limits.size();
  // Per contact j: the largest ‖f‖ per unit of its edge coefficients (the edges' length), and per unit ‖f‖
  // the wrench shift (ContactWrenchShifts for a hard finger) and each joint's torque shift
  // |J_k·(R − I) f| + |(Δp × J_ω,k)·R f| ≤ (‖J_k‖·2 sin(θ/2) + ‖J_ω,k‖·r)·‖f‖.
  std::vector<double> edge(nc, 0.0), wrench(nc, 0.0);  // indexed by Grasp::contacts, as StaticsBlock
  std::vector<Eigen::VectorXd> torque(nc, Eigen::VectorXd::Zero(nq));
  for (std::size_t j = 0; j < nc; ++j) {
    const ContactWrenchSet& set = model.contacts[j];
    const auto i = static_cast<std::size_t>(set.contact_index);
    const double chord = Chord(uncertainty[i].normal_angle);
    const double r = uncertainty[i].position;
    const double arm = (contacts[i].p_WC - c).norm();
    edge[i] = set.force_bound == ForceBound::kNormal ? std::sqrt(1.0 + set.friction * set.friction) : 1.0;
    wrench[i] = std::hypot(chord, (r + arm * chord) / rho);
    torque[i] = statics.jacobians[i].colwise().norm().transpose() * chord +
                statics.angular_jacobians[i].colwise().norm().transpose() * r;
  }
  // Minkowski sums load every block at once, so their torque shifts add on a joint two blocks reach (a
  // moved contact may reach a joint its nominal Jacobian does not); a union (S) loads one block at a time.
  double scale = 1.0;
  Eigen::VectorXd total = Eigen::VectorXd::Zero(nq);
  for (const StaticsBlock& b : space.blocks) {
    if (!b.bounded) {
      out.shift = std::numeric_limits<double>::infinity();
      return out;
    }
    double shift = 0.0;
    Eigen::VectorXd extra = Eigen::VectorXd::Zero(nq);
    for (int j : b.contacts) {
      shift = std::max(shift, edge[j] * wrench[j]);
      extra = extra.cwiseMax(edge[j] * torque[j]);
    }
    shift *= b.coefficient_bound;
    extra *= b.coefficient_bound;
    out.shift = space.minkowski_sum ? out.shift + shift : std::max(out.shift, shift);
    if (space.minkowski_sum) {
      total += extra;
      continue;
    }
    const std::optional<double> s = FeasibleScale(statics, extra, inverse);
    if (!s) {
      out.certifiable = false;
      return out;
    }
    scale = std::min(scale, *s);
  }
  if (space.minkowski_sum) {
    const std::optional<double> s = FeasibleScale(statics, total, inverse);
    if (!s) {
      out.certifiable = false;
      return out;
    }
    scale = *s;
  }
  // Rounding: Δ up (a sum of a few products), σ down.
  out.shift *= 1.0 + 1e-12;
  out.scale = scale * (1.0 - 1e-12);
  return out;
}

}  // namespace graspq::quality
