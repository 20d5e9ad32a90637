#pragma once
// Seeded random grasps for the robustness tests (PCR, PGR, internal forces): contacts on a sphere with
// inward normals, a random hand Jacobian, random SPD stiffnesses and an optional synergy matrix.

#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/QR>

#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/robustness.h"

namespace graspq::quality::testing {

struct RandomGraspSpec {
  int nc = 4;
  int nq = 16;
  int nz = -1;               // synergies: -1 = fully actuated, else S is nq × nz_max with nz active
  int nz_max = 0;
  double radius = 0.04;      // [m]
  bool per_contact_stiffness = true;
  bool full_stiffness = false;
  double min_force = 1.0;
  bool wrench = false;
};

inline Eigen::MatrixXd RandomMatrix(std::mt19937& rng, int r, int c, double sigma) {
  std::normal_distribution<double> g(0.0, sigma);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = g(rng);
  return m;
}

inline Eigen::MatrixXd RandomSpd(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  const Eigen::MatrixXd Q = RandomMatrix(rng, n, n, 1.0).householderQr().householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = u(rng);
  Eigen::MatrixXd m = Q * d.asDiagonal() * Q.transpose();
  return 0.5 * (m + m.transpose());
}

inline RobustnessModel RandomGrasp(unsigned seed, const RandomGraspSpec& spec) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RobustnessModel m;
  for (int i = 0; i < spec.nc; ++i) {
    Eigen::Vector3d d(g(rng), g(rng), g(rng));
    d.normalize();
    Contact c;
    c.p_WC = spec.radius * d + Eigen::Vector3d(0.01, -0.02, 0.03);
    c.n_WC = -d;
    c.friction = 0.4 + 0.6 * u(rng);
    c.max_force = 10.0 + 20.0 * u(rng);
    m.contacts.push_back(c);
  }
  m.reference_point = ContactCentroid(m.contacts);
  m.torque_scale = spec.radius;
  m.hand_jacobian = RandomMatrix(rng, 3 * spec.nc, spec.nq, 0.03);
  m.joint_stiffness = RandomSpd(rng, spec.nq, 0.5, 2.0);
  if (spec.full_stiffness) {
    m.contact_stiffness = ContactStiffness::Full(RandomSpd(rng, 3 * spec.nc, 300.0, 3000.0));
  } else if (spec.per_contact_stiffness) {
    for (int i = 0; i < spec.nc; ++i) {
      m.contact_stiffness.per_contact.emplace_back(300.0 + 1000.0 * u(rng), 500.0 + 2000.0 * u(rng));
    }
  }
  if (spec.nz >= 0) {
    const int nzm = std::max({spec.nz, spec.nz_max, 1});
    m.synergies = RandomMatrix(rng, spec.nq, nzm, 1.0);
    m.activated_synergies = spec.nz;
  }
  m.min_force = spec.min_force;
  if (spec.wrench) {
    for (int k = 0; k < 3; ++k) m.external_wrench[k] = 2.0 * g(rng);
    for (int k = 3; k < 6; ++k) m.external_wrench[k] = 0.05 * g(rng);
  }
  return m;
}

}  // namespace graspq::quality::testing
