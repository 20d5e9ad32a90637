#include "graspq/quality/support.h"

#include <cmath>

#include "graspq/quality/statics_force_set.h"

namespace graspq::quality {

ContactSupportPoint ExactContactSupport(const Eigen::Vector3d& v_C, double v_torsion,
                                        double friction, double torsional_friction,
                                        double max_force, ForceBound bound) {
  ContactSupportPoint out;
  if (max_force <= 0.0) return out;
  const double mu = friction;
  const Eigen::Vector2d vt = v_C.head<2>();
  const double nt = vt.norm();
  // A soft finger's torsion adds γ|v_τ| per unit normal force: |τ_n| ≤ γ f_n is used at its bound
  // with the sign of v_τ, so the problem reduces to the force set with v_n replaced by v_n +
  // γ|v_τ|.
  const double vn = v_C.z() + torsional_friction * std::abs(v_torsion);
  const double tau_sign = v_torsion > 0.0 ? 1.0 : (v_torsion < 0.0 ? -1.0 : 0.0);
  if (bound == ForceBound::kNormal) {
    const double val = vn + mu * nt;
    if (!(val > 0.0)) return out;
    out.value = max_force * val;
    if (nt > 0.0) out.force_C.head<2>() = (mu * max_force / nt) * vt;
    out.force_C.z() = max_force;
  } else {
    if (vn >= 0.0 &&
        nt <= mu * vn) {  // v' = (v_t, v'_n) in the cone: the maximiser is f_max·v'/‖v'‖
      const double norm = std::hypot(nt, vn);
      if (!(norm > 0.0)) return out;
      out.value = max_force * norm;
      out.force_C.head<2>() = (max_force / norm) * vt;
      out.force_C.z() = max_force * vn / norm;
    } else {  // on the cone's boundary ray towards v_t, at length f_max
      const double s = 1.0 / std::sqrt(1.0 + mu * mu);
      const double val = (vn + mu * nt) * s;
      if (!(val > 0.0)) return out;
      out.value = max_force * val;
      if (nt > 0.0) out.force_C.head<2>() = (mu * max_force * s / nt) * vt;
      out.force_C.z() = max_force * s;
    }
  }
  out.torsion = tau_sign * torsional_friction * out.force_C.z();
  return out;
}

double ContactWrenchSupport(const ContactWrenchSet& set, ConeModel model, const Vector6d& u,
                            Vector6d* argmax) {
  if (model == ConeModel::kLinear) {
    double best = 0.0;
    Eigen::Index best_k = -1;
    for (Eigen::Index k = 0; k < set.vertices.cols(); ++k) {
      const double d = set.vertices.col(k).dot(u);
      if (d > best) {
        best = d;
        best_k = k;
      }
    }
    if (argmax != nullptr) {
      if (best_k >= 0) {
        *argmax = set.vertices.col(best_k);
      } else {
        argmax->setZero();
      }
    }
    return best;
  }
  const Eigen::Vector3d v_W = set.force_map.transpose() * u;
  const Eigen::Vector3d v_C = set.frame.transpose() * v_W;
  const double v_tau = set.torsion_map.dot(u);
  const ContactSupportPoint p = ExactContactSupport(
      v_C, v_tau, set.friction, set.torsional_friction, set.max_force, set.force_bound);
  if (argmax != nullptr) {
    if (p.value > 0.0) {
      *argmax = set.force_map * (set.frame * p.force_C) + p.torsion * set.torsion_map;
    } else {
      argmax->setZero();
    }
  }
  return p.value;
}

double EvaluateSupport(const WrenchSpaceModel& model, const Vector6d& u, Vector6d* support_point) {
  if (model.statics) return StaticsSupport(*model.statics, u, support_point);
  const ConeModel cone = model.conventions.cone.model;
  double total = 0.0;
  Vector6d point = Vector6d::Zero();
  Vector6d candidate;
  for (const ActuatorGroup& group : model.groups) {
    double best = 0.0;
    Vector6d best_point = Vector6d::Zero();
    for (std::size_t k = 0; k < group.contacts.size(); ++k) {
      const double w = group.weights[k];
      const double h = w * ContactWrenchSupport(model.contacts[group.contacts[k]], cone, u,
                                                support_point != nullptr ? &candidate : nullptr);
      if (h > best) {
        best = h;
        if (support_point != nullptr) best_point = w * candidate;
      }
    }
    total += best;
    if (support_point != nullptr) point += best_point;
  }
  if (support_point != nullptr) *support_point = point;
  return total;
}

}  // namespace graspq::quality
