#pragma once
// The benchmarks' seeded grasps, shared by bench_quality and bench_uncertainty so that their rows
// describe the same contacts.
#include <algorithm>
#include <random>

#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp.h"

namespace graspq::quality::bench {

// A seeded force-closure grasp: nc contacts near a 40 mm sphere, inward normals perturbed, μ = 0.5,
// f_max = 10 N, two or three contacts per actuator ("fingers"). The same nc gives the same contacts
// for every m and space, so rows of one run compare methods on the same grasp.
inline Grasp BenchGrasp(int nc, int m) {
  std::mt19937 rng(1000 + nc);
  std::normal_distribution<double> g;
  for (;;) {
    Grasp grasp;
    for (int i = 0; i < nc; ++i) {
      Contact c;
      Eigen::Vector3d d(g(rng), g(rng), g(rng));
      d.normalize();
      c.p_WC = 0.04 * d;
      c.n_WC = (-d + 0.2 * Eigen::Vector3d(g(rng), g(rng), g(rng))).normalized();
      c.friction = 0.5;
      c.max_force = 10.0;
      grasp.contacts.push_back(c);
    }
    const int na = std::max(1, (nc + 1) / 2);
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(na, nc);
    for (int j = 0; j < nc; ++j) A(std::min(j / 2, na - 1), j) = 1.0;
    grasp.actuation = A;
    grasp.cone.model = ConeModel::kExact;
    if (ComputeEpsilon(grasp, WrenchSpace::kS).status != EpsilonStatus::kForceClosure) continue;
    if (m > 0) {
      grasp.cone.model = ConeModel::kLinear;
      grasp.cone.edges = m;
    }
    return grasp;
  }
}

}  // namespace graspq::quality::bench
