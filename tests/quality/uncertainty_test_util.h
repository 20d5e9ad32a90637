#pragma once
// Helpers shared by the worst-case tests (uncertainty_test.cc, uncertainty_statics_test.cc).
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "graspq/quality/uncertainty.h"

namespace graspq::quality {

inline std::vector<ContactUncertainty> Uniform(std::size_t n, double r, double theta) {
  return std::vector<ContactUncertainty>(n, ContactUncertainty{r, theta});
}

/// Random perturbations inside the set (not only on its boundary): displacement ≤ r, rotation angle ≤ θ
/// about any axis (spins about the normal included).
inline Grasp RandomPerturbation(const Grasp& g, const WrenchConventions& conv, double r, double theta, std::mt19937_64& rng,
                         bool extreme) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3d> dp;
  std::vector<Eigen::Matrix3d> R;
  for (std::size_t j = 0; j < g.contacts.size(); ++j) {
    Eigen::Vector3d d(n01(rng), n01(rng), n01(rng));
    Eigen::Vector3d axis(n01(rng), n01(rng), n01(rng));
    const double rr = extreme ? r : r * std::cbrt(u01(rng));
    const double aa = extreme ? theta : theta * u01(rng);
    dp.push_back(rr * d.normalized());
    R.push_back(Eigen::AngleAxisd(aa, axis.normalized()).toRotationMatrix());
  }
  return PerturbGrasp(g, conv, dp, R);
}

}  // namespace graspq::quality
