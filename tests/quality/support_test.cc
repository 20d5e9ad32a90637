#include "graspq/quality/support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "graspq/quality/wrench_space.h"
#include "quality_test_util.h"

namespace graspq::quality {
namespace {

using testing::RandomGrasp;
using testing::RandomGraspSpec;
using testing::RandomPartition;

struct ForceSetCase {
  double mu, gamma, fmax;
  ForceBound bound;
};

bool InForceSet(const ContactSupportPoint& p, const ForceSetCase& c, double tol) {
  const double fn = p.force_C.z();
  const double ft = p.force_C.head<2>().norm();
  bool ok = fn >= -tol && ft <= c.mu * fn + tol && std::abs(p.torsion) <= c.gamma * fn + tol;
  if (c.bound == ForceBound::kNormal) ok = ok && fn <= c.fmax + tol;
  if (c.bound == ForceBound::kMagnitude) ok = ok && p.force_C.norm() <= c.fmax + tol;
  return ok;
}

// Brute force: the largest v·f + v_τ τ over a dense sampling of the set's extreme points (origin,
// rim or spherical cap, torsion at ±γ f_n) and random interior points. Returns the sampled maximum.
double SampledMax(const Eigen::Vector3d& v, double vt, const ForceSetCase& c, std::mt19937& rng) {
  double best = 0.0;  // the origin
  auto consider = [&](const Eigen::Vector3d& f) {
    for (double s : {-1.0, 1.0}) best = std::max(best, v.dot(f) + vt * s * c.gamma * f.z());
  };
  const int nphi = 720;
  if (c.bound == ForceBound::kNormal) {
    for (int k = 0; k < nphi; ++k) {
      const double phi = 2.0 * M_PI * k / nphi;
      consider(c.fmax * Eigen::Vector3d(c.mu * std::cos(phi), c.mu * std::sin(phi), 1.0));
    }
  } else {
    const double alpha_max = std::atan(c.mu);
    const int nalpha = 200;
    for (int a = 0; a <= nalpha; ++a) {
      const double alpha = alpha_max * a / nalpha;
      for (int k = 0; k < nphi; ++k) {
        const double phi = 2.0 * M_PI * k / nphi;
        consider(c.fmax * Eigen::Vector3d(std::sin(alpha) * std::cos(phi),
                                          std::sin(alpha) * std::sin(phi), std::cos(alpha)));
      }
    }
  }
  // Random interior points (never above the support).
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double fn = c.fmax * u(rng);
    const double r = c.mu * fn * std::sqrt(u(rng));
    const double phi = 2.0 * M_PI * u(rng);
    Eigen::Vector3d f(r * std::cos(phi), r * std::sin(phi), fn);
    if (c.bound == ForceBound::kMagnitude && f.norm() > c.fmax) f *= c.fmax / f.norm();
    consider(f);
  }
  return best;
}

TEST(ExactContactSupport, MatchesBruteForceForEveryBoundAndFingerModel) {
  std::mt19937 rng(101);
  std::normal_distribution<double> g;
  const ForceSetCase cases[] = {
      {0.5, 0.0, 1.0, ForceBound::kNormal},  {0.8, 0.0, 2.5, ForceBound::kMagnitude},
      {0.3, 0.02, 1.5, ForceBound::kNormal}, {1.2, 0.05, 0.7, ForceBound::kMagnitude},
      {0.0, 0.0, 1.0, ForceBound::kNormal},  {0.0, 0.03, 1.0, ForceBound::kMagnitude},
  };
  for (const ForceSetCase& c : cases) {
    for (int trial = 0; trial < 40; ++trial) {
      // A few directions along the axes, where ‖v_t‖ or v_n vanish exactly.
      const Eigen::Vector3d special[] = {{0, 0, 1}, {0, 0, -1}, {1, 0, 0}, {0, -2, 0}};
      const Eigen::Vector3d v =
          trial < 4 ? special[trial] : Eigen::Vector3d(g(rng), g(rng), g(rng));
      const double vt = c.gamma > 0.0 && trial >= 4 ? 20.0 * g(rng) : 0.0;
      const ContactSupportPoint p = ExactContactSupport(v, vt, c.mu, c.gamma, c.fmax, c.bound);
      const double brute = SampledMax(v, vt, c, rng);
      // Every sampled point of the set is below the closed form ...
      EXPECT_LE(brute, p.value + 1e-12) << "mu " << c.mu << " bound " << ToString(c.bound);
      // ... the grid comes within its resolution of it ...
      EXPECT_NEAR(brute, p.value, 2e-4 * (1.0 + p.value));
      // ... and the returned maximiser is in the set and attains it exactly.
      EXPECT_TRUE(InForceSet(p, c, 1e-12));
      EXPECT_NEAR(v.dot(p.force_C) + vt * p.torsion, p.value, 1e-12 * (1.0 + p.value));
    }
  }
}

TEST(ExactContactSupport, ClosedFormsOnKnownDirections) {
  // Normal bound: f_max·max(0, v_n + μ‖v_t‖).
  EXPECT_DOUBLE_EQ(ExactContactSupport({3, 4, -1}, 0, 0.5, 0, 2.0, ForceBound::kNormal).value,
                   2.0 * (-1 + 0.5 * 5));
  EXPECT_EQ(ExactContactSupport({3, 4, -3}, 0, 0.5, 0, 2.0, ForceBound::kNormal).value, 0.0);
  // Magnitude bound, inside the cone: f_max‖v‖.
  EXPECT_DOUBLE_EQ(ExactContactSupport({0.1, 0, 1}, 0, 0.5, 0, 2.0, ForceBound::kMagnitude).value,
                   2.0 * std::hypot(0.1, 1.0));
  // Magnitude bound, outside: f_max (v_n + μ‖v_t‖)/√(1+μ²).
  EXPECT_DOUBLE_EQ(ExactContactSupport({1, 0, 0}, 0, 0.5, 0, 2.0, ForceBound::kMagnitude).value,
                   2.0 * 0.5 / std::sqrt(1.25));
  // Polar cone: 0 (also on the axis of a frictionless contact, where ‖v_t‖ ≤ μ v_n reads 0 ≤ −0).
  EXPECT_EQ(ExactContactSupport({0, 0, -1}, 0, 0.0, 0, 2.0, ForceBound::kMagnitude).value, 0.0);
  EXPECT_EQ(ExactContactSupport({0, 0, -1}, 0, 0.5, 0, 2.0, ForceBound::kMagnitude).value, 0.0);
  EXPECT_EQ(ExactContactSupport({1, 0, -3}, 0, 0.5, 0, 2.0, ForceBound::kMagnitude).value, 0.0);
  // Soft finger adds γ|v_τ| per unit normal force.
  EXPECT_DOUBLE_EQ(ExactContactSupport({0, 0, 1}, -10, 0.5, 0.01, 2.0, ForceBound::kNormal).value,
                   2.0 * (1 + 0.1));
  EXPECT_EQ(ExactContactSupport({1, 1, 1}, 1, 0.5, 0.1, 0.0, ForceBound::kNormal).value, 0.0);
}

// The support of GWS_S, GWS_F, GWS_U equals the brute-force maximum over the explicit point set.
TEST(EvaluateSupport, EqualsMaximumOverExplicitPoints) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 20; ++trial) {
    RandomGraspSpec spec;
    spec.contacts = 2 + trial % 3;
    Grasp grasp = RandomGrasp(spec, rng);
    grasp.cone.edges = 3 + trial % 4;
    if (trial % 4 == 1) grasp.force_bound = ForceBound::kMagnitude;
    if (trial % 5 == 2) {
      grasp.contacts[0].model = ContactModel::kSoftFinger;
      grasp.contacts[0].torsional_friction = 0.01;
    }
    Eigen::MatrixXd A = RandomPartition(spec.contacts, 1 + trial % spec.contacts, rng);
    A(0, 0) = 0.5 + trial * 0.1;  // a transmission ratio (non-0/1 weight)
    grasp.actuation = A;
    for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU}) {
      const WrenchSpaceModel model = BuildWrenchSpace(grasp, space);
      const Matrix6Xd pts = ExplicitWrenchPoints(model, 1'000'000);
      for (int k = 0; k < 10; ++k) {
        Vector6d u;
        for (int i = 0; i < 6; ++i) u[i] = g(rng);
        Vector6d s;
        const double h = EvaluateSupport(model, u, &s);
        const double brute = (u.transpose() * pts).maxCoeff();
        EXPECT_NEAR(h, brute, 1e-12 * (1.0 + std::abs(brute))) << MeasureName(space);
        EXPECT_NEAR(u.dot(s), h, 1e-12 * (1.0 + std::abs(h)));
        // The support point is one of the explicit points.
        EXPECT_LT((pts.colwise() - s).colwise().norm().minCoeff(), 1e-12);
        // Positive homogeneity.
        EXPECT_NEAR(EvaluateSupport(model, 2.5 * u), 2.5 * h, 1e-12 * (1.0 + h));
      }
    }
  }
}

TEST(EvaluateSupport, GroupFormulas) {
  std::mt19937 rng(8);
  std::normal_distribution<double> g;
  RandomGraspSpec spec;
  spec.contacts = 5;
  Grasp grasp = RandomGrasp(spec, rng);
  grasp.cone.model = ConeModel::kExact;
  Eigen::MatrixXd A(2, 5);
  A << 1, 0, 2, 0, 0.5,  //
      0, 1, 0, 1, 1;
  grasp.actuation = A;
  const WrenchSpaceModel S = BuildWrenchSpace(grasp, WrenchSpace::kS);
  const WrenchSpaceModel F = BuildWrenchSpace(grasp, WrenchSpace::kF);
  const WrenchSpaceModel U = BuildWrenchSpace(grasp, WrenchSpace::kU);
  for (int k = 0; k < 50; ++k) {
    Vector6d u;
    for (int i = 0; i < 6; ++i) u[i] = g(rng);
    std::vector<double> h(5);
    for (int j = 0; j < 5; ++j) h[j] = ContactWrenchSupport(F.contacts[j], ConeModel::kExact, u);
    double sum = 0.0, mx = 0.0;
    for (double v : h) {
      sum += v;
      mx = std::max(mx, v);
    }
    const double hu = std::max({h[0], 2 * h[2], 0.5 * h[4]}) + std::max({h[1], h[3], h[4]});
    EXPECT_NEAR(EvaluateSupport(S, u), mx, 1e-13);
    EXPECT_NEAR(EvaluateSupport(F, u), sum, 1e-13);
    EXPECT_NEAR(EvaluateSupport(U, u), hu, 1e-13);
  }
}

// A linear cone is inscribed in the exact one and contains the exact cone of friction μ cos(π/m)
// (normal bound): h_exact(μ cos(π/m)) ≤ h_linear(μ) ≤ h_exact(μ) for every direction.
TEST(ContactWrenchSupport, LinearConeIsSandwichedBetweenExactCones) {
  std::mt19937 rng(9);
  std::normal_distribution<double> g;
  RandomGraspSpec spec;
  spec.contacts = 1;
  for (int trial = 0; trial < 30; ++trial) {
    Grasp grasp = RandomGrasp(spec, rng);
    grasp.torque_radius = 0.05;
    const int m = 3 + trial % 6;
    grasp.cone.edges = m;
    const double mu = grasp.contacts[0].friction;
    Grasp exact = grasp;
    exact.cone.model = ConeModel::kExact;
    Grasp inner = exact;
    inner.contacts[0].friction = mu * std::cos(M_PI / m);
    const auto lin = BuildWrenchSpace(grasp, WrenchSpace::kF).contacts[0];
    const auto out = BuildWrenchSpace(exact, WrenchSpace::kF).contacts[0];
    const auto in = BuildWrenchSpace(inner, WrenchSpace::kF).contacts[0];
    for (int k = 0; k < 40; ++k) {
      Vector6d u;
      for (int i = 0; i < 6; ++i) u[i] = g(rng);
      const double hl = ContactWrenchSupport(lin, ConeModel::kLinear, u);
      EXPECT_LE(hl, ContactWrenchSupport(out, ConeModel::kExact, u) + 1e-12);
      EXPECT_GE(hl, ContactWrenchSupport(in, ConeModel::kExact, u) - 1e-12);
    }
  }
}

}  // namespace
}  // namespace graspq::quality
