#include "quasi_static_step.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "graspq/kinematics/jacobian.h"
#include "least_distance.h"

namespace graspq::planner::internal {
namespace {

Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& d) {
  const Eigen::Vector3d other = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(other).normalized();
}

struct ContactRows {
  Eigen::VectorXd normal, tangent_u, tangent_v;  // over the free coordinates, step units
  // Normal rows: "push" keeps the point at the hover gap (moves it out when closer); "hold" only keeps
  // it from approaching (used when pushing out is not admissible: a sticking point whose normal
  // leaves the plane its joints move it in cannot move along the normal alone).
  double b_push = 0, b_hold = 0, b_u = 0, b_v = 0;
  bool has_u = false, has_v = false;
  // The link's other probe points near the surface: they must not approach it beyond their gap
  // (a link pivoting about its nearest point would otherwise turn its pad into the object).
  std::vector<Eigen::VectorXd> patch;
  std::vector<double> b_patch_push, b_patch_hold;
};

}  // namespace

SlideOutcome ProjectSlidingStep(const SlideState& state, const std::vector<bool>& free_k, std::vector<int>* sliding_links,
                                Eigen::VectorXd* dq, ClosingStats* stats) {
  const kinematics::HandModel& hand = state.hand;
  const objects::ObjectModel& object = state.object;
  const CollisionScene& scene = state.scene;
  const ClosingOptions& options = state.options;
  const kinematics::LinkPoses& Xw = state.Xw;
  const Eigen::VectorXd& q = state.q;
  const Eigen::VectorXd& lower = state.lower;
  const Eigen::VectorXd& upper = state.upper;
  const Eigen::VectorXd& unit_step = state.unit_step;
  const double hover = state.hover;
  const int nq = hand.nq();
  const Eigen::Isometry3d X_OW = scene.X_WO().inverse();
  const Eigen::Matrix3d R_WO = scene.X_WO().linear();
  std::vector<int>& sliding = *sliding_links;
  ClosingStats& st = *stats;
  std::vector<int> fk;
  for (int k = 0; k < nq; ++k) {
    if (free_k[static_cast<std::size_t>(k)]) fk.push_back(k);
  }
  const auto nf = static_cast<Eigen::Index>(fk.size());
  // Row over the free coordinates (step units) and the fixed coordinates' share of a·dq.
  auto split = [&](const Eigen::VectorXd& a, Eigen::VectorXd* row, double* fixed) {
    row->resize(nf);
    *fixed = 0;
    for (int k = 0; k < nq; ++k) {
      if (!free_k[static_cast<std::size_t>(k)]) *fixed += a[k] * (*dq)[k];
    }
    for (Eigen::Index c = 0; c < nf; ++c) {
      const int k = fk[static_cast<std::size_t>(c)];
      (*row)[c] = a[k] * unit_step[k];
    }
  };
  std::vector<ContactRows> contact_rows;
  {
    const auto t0 = std::chrono::steady_clock::now();
    for (std::size_t i = 0; i < sliding.size();) {
      const int l = sliding[i];
      const LinkObjectProximity prox = scene.ObjectProximity(l, Xw[static_cast<std::size_t>(l)], &st.fcl);
      ++st.collision_checks;
      if (prox.distance > options.contact_tolerance) {
        sliding.erase(sliding.begin() + static_cast<std::ptrdiff_t>(i));
        continue;
      }
      const objects::SurfacePoint sp = object.ClosestPoint(X_OW * prox.p_W_object);
      const Eigen::Vector3d m_W = (R_WO * sp.n_O).normalized();  // outward
      const Eigen::Vector3d t_u = AnyOrthogonal(m_W), t_v = m_W.cross(t_u);
      const Eigen::Matrix3Xd J = kinematics::PointJacobian(hand, Xw, l, prox.p_W_link);
      ContactRows cr;
      double fixed = 0;
      split(J.transpose() * m_W, &cr.normal, &fixed);
      cr.b_push = hover - prox.distance - fixed;
      cr.b_hold = std::min(0.0, hover - prox.distance) - fixed;
      split(J.transpose() * t_u, &cr.tangent_u, &fixed);
      cr.b_u = -fixed;
      cr.has_u = cr.tangent_u.norm() > 1e-9;  // directions the free joints cannot move the point in
      split(J.transpose() * t_v, &cr.tangent_v, &fixed);
      cr.b_v = -fixed;
      cr.has_v = cr.tangent_v.norm() > 1e-9;
      const Eigen::Isometry3d& X_WL = Xw[static_cast<std::size_t>(l)];
      for (const Eigen::Vector3d& p_L : scene.Probes(l)) {
        const Eigen::Vector3d p_W = X_WL * p_L;
        if ((p_W - prox.p_W_object).dot(m_W) > options.contact_tolerance) continue;  // far above the tangent plane
        const objects::SurfacePoint pp = object.ClosestPoint(X_OW * p_W);
        if (pp.signed_distance > options.contact_tolerance) continue;
        const Eigen::Vector3d mp_W = (R_WO * pp.n_O).normalized();
        Eigen::VectorXd row;
        split(kinematics::PointJacobian(hand, Xw, l, p_W).transpose() * mp_W, &row, &fixed);
        cr.patch.push_back(row);
        cr.b_patch_push.push_back(hover - pp.signed_distance - fixed);
        cr.b_patch_hold.push_back(std::min(0.0, hover - pp.signed_distance) - fixed);
      }
      contact_rows.push_back(cr);
      ++i;
    }
    st.collision_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  std::vector<Eigen::VectorXd> limit_rows;
  std::vector<double> limit_b;
  for (Eigen::Index c = 0; c < nf; ++c) {
    const int k = fk[static_cast<std::size_t>(c)];
    Eigen::VectorXd row = Eigen::VectorXd::Zero(nf);
    if (upper[k] - q[k] < 2 * unit_step[k]) {
      row[c] = -unit_step[k];
      limit_rows.push_back(row);
      limit_b.push_back(q[k] - upper[k]);
    }
    if (q[k] - lower[k] < 2 * unit_step[k]) {
      row[c] = unit_step[k];
      limit_rows.push_back(row);
      limit_b.push_back(lower[k] - q[k]);
    }
  }
  Eigen::VectorXd r(nf);
  for (Eigen::Index c = 0; c < nf; ++c) r[c] = (*dq)[fk[static_cast<std::size_t>(c)]] / unit_step[fk[static_cast<std::size_t>(c)]];
  // Solve with every link sticking, then let the links whose force leaves the cone slip (twice at most).
  std::vector<bool> slip(contact_rows.size(), false);
  internal::LeastDistanceResult y;
  bool push = true;
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<Eigen::VectorXd> rows;
    std::vector<double> rhs;
    std::vector<int> first_row;  // per contact: index of its normal row
    for (std::size_t i = 0; i < contact_rows.size(); ++i) {
      const ContactRows& cr = contact_rows[i];
      first_row.push_back(static_cast<int>(rows.size()));
      rows.push_back(cr.normal);
      rhs.push_back(push ? cr.b_push : cr.b_hold);
      for (std::size_t k = 0; k < cr.patch.size(); ++k) {
        rows.push_back(cr.patch[k]);
        rhs.push_back(push ? cr.b_patch_push[k] : cr.b_patch_hold[k]);
      }
      if (slip[i]) continue;
      // Tangential sticking as pairs of inequalities (u+, u−, v+, v−); absent directions are zero rows.
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nf);
      rows.push_back(cr.has_u ? cr.tangent_u : zero);
      rhs.push_back(cr.has_u ? cr.b_u : 0.0);
      rows.push_back(cr.has_u ? Eigen::VectorXd(-cr.tangent_u) : zero);
      rhs.push_back(cr.has_u ? -cr.b_u : 0.0);
      rows.push_back(cr.has_v ? cr.tangent_v : zero);
      rhs.push_back(cr.has_v ? cr.b_v : 0.0);
      rows.push_back(cr.has_v ? Eigen::VectorXd(-cr.tangent_v) : zero);
      rhs.push_back(cr.has_v ? -cr.b_v : 0.0);
    }
    rows.insert(rows.end(), limit_rows.begin(), limit_rows.end());
    rhs.insert(rhs.end(), limit_b.begin(), limit_b.end());
    Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), nf);
    Eigen::VectorXd b(static_cast<Eigen::Index>(rows.size()));
    for (std::size_t i = 0; i < rows.size(); ++i) {
      A.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
      b[static_cast<Eigen::Index>(i)] = rhs[i];
    }
    y = internal::ProjectOntoPolyhedron(A, b, r);
    if (!y.feasible) {
      if (!push) return SlideOutcome::kBlocked;
      push = false;  // retry holding the gaps instead of restoring them
      continue;
    }
    bool changed = false;
    for (std::size_t i = 0; i < contact_rows.size(); ++i) {
      if (slip[i]) continue;
      const auto& lam = y.multipliers;
      const int j = first_row[i];
      const int np = static_cast<int>(contact_rows[i].patch.size());
      double f_n = lam[j];
      for (int k = 0; k < np; ++k) f_n += lam[j + 1 + k];
      const double f_u = lam[j + 1 + np] - lam[j + 2 + np], f_v = lam[j + 3 + np] - lam[j + 4 + np];
      if (std::hypot(f_u, f_v) > options.friction * f_n + 1e-12) {
        slip[i] = true;
        changed = true;
      }
    }
    if (!changed) break;
  }
  bool others_move = false;
  for (int k = 0; k < nq; ++k) {
    if (!free_k[static_cast<std::size_t>(k)] && std::abs((*dq)[k]) > 1e-12) others_move = true;
  }
  for (Eigen::Index c = 0; c < nf; ++c) {
    (*dq)[fk[static_cast<std::size_t>(c)]] = y.x[c] * unit_step[fk[static_cast<std::size_t>(c)]];
  }
  return !others_move && (nf == 0 || y.x.cwiseAbs().maxCoeff() < options.settle_fraction) ? SlideOutcome::kSettled
                                                                                   : SlideOutcome::kStep;
}

}  // namespace graspq::planner::internal
