#pragma once
// Shared helpers of the graspq::quality tests: seeded random grasps, rigid transforms and
// permutations of a whole grasp, and the reusable invariants check every wrench-space measure
// passes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

#include "graspq/quality/contact.h"
#include "graspq/quality/grasp.h"

namespace graspq::quality::testing {

/// A random unit vector.
inline Eigen::Vector3d RandomUnit(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Vector3d v(g(rng), g(rng), g(rng));
  while (v.norm() < 1e-6) v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  return v.normalized();
}

/// A random rotation (uniform enough for tests).
inline Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

/// Parameters of RandomGrasp.
struct RandomGraspSpec {
  int contacts = 4;
  double radius = 0.05;       ///< contacts near a sphere of this radius [m]
  double normal_noise = 0.3;  ///< perturbation of the inward normals (0: through the centre)
  double min_friction = 0.2, max_friction = 1.0;
  double min_force = 0.5, max_force = 2.0;
};

/// Contacts on a sphere around (0.1, -0.2, 0.3) with perturbed inward normals: a mix of
/// force-closure and non-force-closure grasps.
inline Grasp RandomGrasp(const RandomGraspSpec& spec, std::mt19937& rng) {
  std::uniform_real_distribution<double> mu(spec.min_friction, spec.max_friction);
  std::uniform_real_distribution<double> f(spec.min_force, spec.max_force);
  const Eigen::Vector3d centre(0.1, -0.2, 0.3);
  Grasp grasp;
  for (int i = 0; i < spec.contacts; ++i) {
    Contact c;
    const Eigen::Vector3d d = RandomUnit(rng);
    c.p_WC = centre + spec.radius * d;
    c.n_WC = (-d + spec.normal_noise * RandomUnit(rng)).normalized();
    c.friction = mu(rng);
    c.max_force = f(rng);
    c.finger = "f" + std::to_string(i);
    grasp.contacts.push_back(c);
  }
  return grasp;
}

/// A random actuation matrix in which every contact belongs to exactly one of n_a actuators (0/1).
inline Eigen::MatrixXd RandomPartition(int nc, int na, std::mt19937& rng) {
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(na, nc);
  std::vector<int> owner(nc);
  for (int j = 0; j < nc; ++j) owner[j] = j < na ? j : static_cast<int>(rng() % na);
  std::shuffle(owner.begin(), owner.end(), rng);
  for (int j = 0; j < nc; ++j) A(owner[j], j) = 1.0;
  return A;
}

/// Makes every contact's tangent explicit (DefaultTangent), so that a rigid transform of the grasp
/// moves the linear cone edges with it (the default rule depends on the world axes).
inline void FreezeTangents(Grasp* grasp) {
  for (Contact& c : grasp->contacts) {
    if (!c.t1_WC) c.t1_WC = ContactFrame(c).col(0);
  }
}

/// The whole grasp moved by (R, t): contacts, tangents, reference point, object centre of mass.
inline Grasp Transformed(const Grasp& grasp, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Grasp out = grasp;
  FreezeTangents(&out);
  for (Contact& c : out.contacts) {
    c.p_WC = R * c.p_WC + t;
    c.n_WC = R * c.n_WC;
    c.t1_WC = R * *c.t1_WC;
  }
  if (out.reference_point) out.reference_point = R * *out.reference_point + t;
  if (out.object) out.object->p_WCm = R * out.object->p_WCm + t;
  return out;
}

/// Contacts reordered: new contact k is old contact perm[k]; actuation columns follow.
inline Grasp Permuted(const Grasp& grasp, const std::vector<int>& perm) {
  Grasp out = grasp;
  for (std::size_t k = 0; k < perm.size(); ++k) out.contacts[k] = grasp.contacts[perm[k]];
  if (grasp.actuation) {
    for (std::size_t k = 0; k < perm.size(); ++k) {
      out.actuation->col(static_cast<Eigen::Index>(k)) = grasp.actuation->col(perm[k]);
    }
  }
  return out;
}

/// A measure: grasp → value (e.g. Q_F by support queries).
using Measure = std::function<double(const Grasp&)>;

/// The invariants check every wrench-space quality measure passes (house style: a reusable check):
///  - invariance under a rigid transform of the whole grasp (contacts, tangents, reference point);
///  - invariance under the order of the contacts (with the actuation columns);
///  - linear scaling with a common factor on every f_max;
///  - monotone in μ (raising every friction coefficient never decreases the measure) when
///    `monotone_in_friction` (false for the magnitude-bound linear cone, see docs/measures.md).
/// `tolerance` is relative to max(value, 1e-12).
inline void ExpectMeasureInvariants(const Measure& measure, const Grasp& grasp, std::mt19937& rng,
                                    double tolerance, bool monotone_in_friction = true) {
  Grasp base = grasp;
  FreezeTangents(&base);
  const double q = measure(base);
  const double scale = std::max(std::abs(q), 1e-12);
  // Rigid transform.
  const Eigen::Matrix3d R = RandomRotation(rng);
  const Eigen::Vector3d t = 0.3 * RandomUnit(rng);
  EXPECT_NEAR(measure(Transformed(base, R, t)), q, tolerance * scale) << "rigid transform";
  // Contact order.
  std::vector<int> perm(base.contacts.size());
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  EXPECT_NEAR(measure(Permuted(base, perm)), q, tolerance * scale) << "contact order";
  // Common force scaling.
  Grasp scaled = base;
  const double k = 3.7;
  for (Contact& c : scaled.contacts) c.max_force *= k;
  EXPECT_NEAR(measure(scaled), k * q, tolerance * k * scale) << "force scaling";
  // Friction monotonicity.
  if (monotone_in_friction) {
    Grasp rougher = base;
    for (Contact& c : rougher.contacts) c.friction *= 1.3;
    EXPECT_GE(measure(rougher), q - tolerance * scale) << "raising friction decreased the measure";
  }
}

}  // namespace graspq::quality::testing
