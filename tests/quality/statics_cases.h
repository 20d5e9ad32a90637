#pragma once
// Shared cases and brute-force helpers of the statics tests (statics_force_set_test.cc,
// statics_synergy_test.cc): random hand grasps, statics builders, vertex enumeration, explicit hull Q.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "graspq/quality/convex_hull.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/force_limits.h"
#include "graspq/quality/grasp.h"

namespace graspq::quality::statics_test {
constexpr double kInf = std::numeric_limits<double>::infinity();

// A random hand grasp: `fingers` fingers of `joints` joints each (finger f moves joints
// [f·joints, (f+1)·joints)), contacts on a unit sphere with normals tilted from radial.
struct Case {
  std::vector<Contact> contacts;
  std::vector<int> finger;  // finger of each contact
  std::vector<Eigen::MatrixXd> jacobians;
  int fingers = 0;
  int joints = 0;
};

inline Case RandomCase(std::mt19937& rng, int fingers, int joints, int per_finger) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.3, 1.0);
  Case c;
  c.fingers = fingers;
  c.joints = joints;
  const int nq = fingers * joints;
  for (int f = 0; f < fingers; ++f) {
    for (int k = 0; k < per_finger; ++k) {
      Eigen::Vector3d p(g(rng), g(rng), g(rng));
      p.normalize();
      Eigen::Vector3d n = -p + 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      Contact contact;
      contact.p_WC = p;
      contact.n_WC = n.normalized();
      contact.friction = 0.5;
      contact.finger = "f" + std::to_string(f);
      contact.link = contact.finger + "_c" + std::to_string(k);
      c.contacts.push_back(contact);
      c.finger.push_back(f);
      Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, nq);
      for (int q = 0; q < joints; ++q) {
        J.col(f * joints + q) = Eigen::Vector3d(g(rng), g(rng), g(rng)) * u(rng) * 0.1;
      }
      c.jacobians.push_back(J);
    }
  }
  return c;
}

constexpr double kCap = 3.0;  // per-link cap [N]: bounds the forces the links' structure resists

// Independent joints with the given limits, every link capped at kCap.
inline HandStatics JointStatics(const Case& c, const Eigen::VectorXd& limits) {
  HandStatics s;
  s.jacobians = c.jacobians;
  s.joint_torque_limits = limits;
  s.contact_caps = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(c.contacts.size()), kCap);
  return s;
}

// One adaptive tendon per finger: τ_finger = r·t, |t| ≤ effort (ratios r = 1, 0.7, 0.5, ...).
inline HandStatics TendonStatics(const Case& c, const Eigen::VectorXd& limits, double effort) {
  HandStatics s = JointStatics(c, limits);
  const int nq = c.fingers * c.joints;
  s.transmission = Eigen::MatrixXd::Zero(nq, c.fingers);
  for (int f = 0; f < c.fingers; ++f) {
    for (int q = 0; q < c.joints; ++q) s.transmission(f * c.joints + q, f) = 1.0 / (1.0 + 0.4 * q);
  }
  s.effort_lower = Eigen::VectorXd::Constant(c.fingers, -effort);
  s.effort_upper = Eigen::VectorXd::Constant(c.fingers, effort);
  return s;
}

inline Grasp StaticsGrasp(const Case& c, const HandStatics& s, int edges) {
  Grasp grasp;
  grasp.contacts = c.contacts;
  grasp.cone.edges = edges;
  grasp.reference_point = Eigen::Vector3d::Zero();
  grasp.torque_radius = 1.0;
  grasp.force_limits = ForceLimitModel::kStatics;
  grasp.statics = s;
  return grasp;
}

inline double Q(const Grasp& grasp, WrenchSpace space) {
  const EpsilonResult r = ComputeEpsilon(grasp, space);
  EXPECT_TRUE(r.status == EpsilonStatus::kForceClosure || r.status == EpsilonStatus::kNotForceClosure ||
              r.status == EpsilonStatus::kDegenerate)
      << ToString(r.status);
  if (r.status == EpsilonStatus::kForceClosure) {
    EXPECT_TRUE(r.converged);
  }
  return r.value;
}

// Splits contact i into k coincident copies (same point, normal, Jacobian).
inline Case Split(const Case& c, int i, int k) {
  Case out = c;
  for (int r = 1; r < k; ++r) {
    out.contacts.push_back(c.contacts[i]);
    out.finger.push_back(c.finger[i]);
    out.jacobians.push_back(c.jacobians[i]);
  }
  return out;
}

inline Case ForceClosureCase(std::uint32_t seed, int fingers, int joints, int per_finger, int edges) {
  std::mt19937 rng(seed);
  for (int attempt = 0; attempt < 200; ++attempt) {
    Case c = RandomCase(rng, fingers, joints, per_finger);
    const Grasp g = StaticsGrasp(c, JointStatics(c, Eigen::VectorXd::Ones(fingers * joints)), edges);
    if (ComputeEpsilon(g, WrenchSpace::kS).status == EpsilonStatus::kForceClosure) return c;
  }
  ADD_FAILURE() << "no force-closure case for seed " << seed;
  return {};
}

// ---- Independent reference: vertices of each group's force polytope by brute force. ----

// Polytope {x ∈ R^n : A_in x ≤ b_in, A_eq x = 0}; vertices by trying every set of n − rank(A_eq)
// active inequalities.
inline std::vector<Eigen::VectorXd> Vertices(const Eigen::MatrixXd& A_in, const Eigen::VectorXd& b_in,
                                      const Eigen::MatrixXd& A_eq) {
  const int n = static_cast<int>(A_in.cols());
  const int m = static_cast<int>(A_in.rows());
  const int need = n - static_cast<int>(A_eq.rows());
  std::vector<Eigen::VectorXd> out;
  std::vector<int> pick(static_cast<std::size_t>(need));
  for (int i = 0; i < need; ++i) pick[i] = i;
  if (need > m) return out;
  while (true) {
    Eigen::MatrixXd M(A_eq.rows() + need, n);
    Eigen::VectorXd rhs(A_eq.rows() + need);
    M.topRows(A_eq.rows()) = A_eq;
    rhs.head(A_eq.rows()).setZero();
    for (int i = 0; i < need; ++i) {
      M.row(A_eq.rows() + i) = A_in.row(pick[i]);
      rhs[A_eq.rows() + i] = b_in[pick[i]];
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    if (lu.rank() == n) {
      const Eigen::VectorXd x = lu.solve(rhs);
      if (((A_in * x).array() <= b_in.array() + 1e-10).all()) out.push_back(x);
    }
    int i = need - 1;
    while (i >= 0 && pick[i] == m - need + i) --i;
    if (i < 0) break;
    ++pick[i];
    for (int j = i + 1; j < need; ++j) pick[j] = pick[j - 1] + 1;
  }
  return out;
}

/// The wrenches Σ_j x_j w_j of the vertices x ∈ R^n of {x : rows·x ≤ rhs, A_eq x = 0} (the first nl entries
/// of x are the edge coefficients of the generators w; the rest are efforts or structure torques).
inline std::vector<Vector6d> VertexWrenches(const std::vector<Eigen::RowVectorXd>& rows, const std::vector<double>& rhs,
                                            const Eigen::MatrixXd& A_eq, const std::vector<Vector6d>& w, int nl,
                                            int n) {
  Eigen::MatrixXd A_in(static_cast<Eigen::Index>(rows.size()), n);
  Eigen::VectorXd b_in(static_cast<Eigen::Index>(rows.size()));
  for (std::size_t r = 0; r < rows.size(); ++r) {
    A_in.row(static_cast<Eigen::Index>(r)) = rows[r];
    b_in[static_cast<Eigen::Index>(r)] = rhs[r];
  }
  std::vector<Vector6d> out;
  for (const Eigen::VectorXd& x : Vertices(A_in, b_in, A_eq)) {
    Vector6d sum = Vector6d::Zero();
    for (int j = 0; j < nl; ++j) sum += x[j] * w[j];
    out.push_back(sum);
  }
  return out;
}

inline double HullQ(const std::vector<Vector6d>& pts) {
  Eigen::MatrixXd M(6, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) M.col(static_cast<Eigen::Index>(i)) = pts[i];
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const Eigen::VectorXd sv = svd.singularValues();
  if (sv.size() < 6 || sv[5] <= 1e-10 * sv[0]) return 0.0;  // flat: no ball inside
  return std::max(0.0, ComputeHull(M).nearest_facet.offset);
}

}  // namespace graspq::quality::statics_test
