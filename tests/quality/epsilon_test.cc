#include "graspq/quality/epsilon.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "graspq/common/error.h"
#include "graspq/quality/explicit_epsilon.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/support.h"
#include "quality_test_util.h"

namespace graspq::quality {
namespace {

using testing::ExpectMeasureInvariants;
using testing::RandomGrasp;
using testing::RandomGraspSpec;
using testing::RandomPartition;

constexpr WrenchSpace kSpaces[] = {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU};

double Q(const Grasp& g, WrenchSpace space) { return ComputeEpsilon(g, space).value; }

// ---------------------------------------------------------------------------------------------------
// Support-function Q_ε equals the explicit method on ≥ 100 seeded random grasps (nc ≤ 5, m ≤ 6).
TEST(ComputeEpsilon, EqualsExplicitMethodOnRandomGrasps) {
  std::mt19937 rng(20240613);
  int compared = 0, force_closure = 0, not_force_closure = 0, degenerate = 0;
  for (int i = 0; i < 112; ++i) {
    RandomGraspSpec spec;
    // nc = 2 (10 grasps), 3 (56, m = 3…6), 4 (42, m = 3 or 4), 5 (4, m = 3): the explicit F hull
    // has at most 1024 points, which keeps this test to ~10 s of CPU.
    spec.contacts = i < 10 ? 2 : i < 66 ? 3 : i < 108 ? 4 : 5;
    spec.normal_noise = 0.2 + 0.4 * (i % 3) / 2.0;
    Grasp g = RandomGrasp(spec, rng);
    g.cone.edges = spec.contacts == 2   ? 6
                   : spec.contacts == 3 ? 3 + i % 4
                   : spec.contacts == 4 ? (i % 7 == 0 ? 4 : 3)
                                        : 3;
    if (i % 3 == 1) g.force_bound = ForceBound::kMagnitude;
    if (i % 7 == 3) {
      g.contacts[0].model = ContactModel::kSoftFinger;
      g.contacts[0].torsional_friction = 0.005;
    }
    Eigen::MatrixXd A =
        RandomPartition(spec.contacts, 1 + static_cast<int>(rng() % spec.contacts), rng);
    if (i % 5 == 0) A(0, spec.contacts - 1) += 0.7;  // a transmission ratio / a shared contact
    g.actuation = A;
    for (WrenchSpace space : kSpaces) {
      const EpsilonResult fast = ComputeEpsilon(g, space);
      const ExplicitEpsilonResult ref = ComputeEpsilonExplicit(g, space);
      ASSERT_EQ(ToString(fast.status), std::string(ToString(ref.status)))
          << "case " << i << " " << MeasureName(space);
      EXPECT_NEAR(fast.value, ref.value, 1e-9 * (1.0 + ref.value))
          << "case " << i << " " << MeasureName(space);
      EXPECT_TRUE(fast.converged);
      EXPECT_LE(fast.lower, fast.upper);
      ++compared;
      force_closure += fast.status == EpsilonStatus::kForceClosure;
      not_force_closure += fast.status == EpsilonStatus::kNotForceClosure;
      degenerate += fast.status == EpsilonStatus::kDegenerate;
    }
  }
  EXPECT_EQ(compared, 336);
  // The sample exercises every outcome.
  EXPECT_GT(force_closure, 60);
  EXPECT_GT(not_force_closure, 30);
  EXPECT_GE(degenerate, 20);
}

// ---------------------------------------------------------------------------------------------------
// Analytic cases.

// Twelve frictionless contacts on a cube of half-size s, two per face, offset by ±a along one axis
// so that face pair k spans the plane (force_k, moment_{k+1}). The GWS is a product of three
// identical planar sets with generators (±1, ±a/ρ)·f_max, so with a' = a/ρ:
//   Q_S = f_max·min(1, a')/√3         (conv of three rectangles in orthogonal planes)
//   Q_F = f_max·2a'/√(1 + a'²)        (product of rhombi with vertices (±2, 0), (0, ±2a'))
//   Q_U = f_max·min(1, 2a'/√(1+a'²))  (one actuator per face: product of hexagons)
Grasp FrictionlessCube(double s, double a, double rho, double fmax) {
  Grasp g;
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
    Contact c;
    c.p_WC = p;
    c.n_WC = n;
    c.friction = 0.0;
    c.max_force = fmax;
    g.contacts.push_back(c);
  };
  for (double sg : {1.0, -1.0}) {
    for (double off : {a, -a}) {
      add({sg * s, 0, off}, {-sg, 0, 0});
      add({off, sg * s, 0}, {0, -sg, 0});
      add({0, off, sg * s}, {0, 0, -sg});
    }
  }
  g.reference_point = Eigen::Vector3d::Zero();
  g.torque_radius = rho;
  // One actuator per face: contacts come in the order (sg, off, axis).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 12);
  for (int j = 0; j < 12; ++j) {
    const int sg = j / 6, axis = j % 3;
    A(3 * sg + axis, j) = 1.0;
  }
  g.actuation = A;
  return g;
}

TEST(ComputeEpsilon, FrictionlessCubeClosedForms) {
  const double s = 0.05, a = 0.03, rho = 0.05, fmax = 2.0;
  const double ap = a / rho;  // 0.6
  const double qs = fmax * std::min(1.0, ap) / std::sqrt(3.0);
  const double qf = fmax * 2 * ap / std::sqrt(1 + ap * ap);
  const double qu = fmax * std::min(1.0, 2 * ap / std::sqrt(1 + ap * ap));
  for (ConeModel cone : {ConeModel::kLinear, ConeModel::kExact}) {
    for (ForceBound bound : {ForceBound::kNormal, ForceBound::kMagnitude}) {
      Grasp g = FrictionlessCube(s, a, rho, fmax);
      g.cone.model = cone;
      g.force_bound = bound;
      const double tol = cone == ConeModel::kLinear ? 1e-12 : 1e-6;
      const EpsilonResult S = ComputeEpsilon(g, WrenchSpace::kS);
      const EpsilonResult F = ComputeEpsilon(g, WrenchSpace::kF);
      const EpsilonResult U = ComputeEpsilon(g, WrenchSpace::kU);
      EXPECT_EQ(S.status, EpsilonStatus::kForceClosure);
      EXPECT_NEAR(S.value, qs, tol * qs);
      EXPECT_NEAR(F.value, qf, tol * qf);
      EXPECT_NEAR(U.value, qu, tol * qu);
      EXPECT_LE(S.lower, qs * (1 + 1e-12));
      EXPECT_GE(S.upper, qs * (1 - 1e-12));
      EXPECT_LE(F.lower, qf * (1 + 1e-12));
      EXPECT_GE(F.upper, qf * (1 - 1e-12));
    }
  }
  // The explicit method agrees (12 contacts, but μ = 0 collapses every cone to one edge: F has
  // 2^12).
  const Grasp g = FrictionlessCube(s, a, rho, fmax);
  EXPECT_NEAR(ComputeEpsilonExplicit(g, WrenchSpace::kS).value, qs, 1e-12);
  EXPECT_NEAR(ComputeEpsilonExplicit(g, WrenchSpace::kU).value, qu, 1e-12);
  EXPECT_NEAR(ComputeEpsilonExplicit(g, WrenchSpace::kF).value, qf, 1e-12);
}

// Six frictionless soft fingers at the face centres of a cube: contact k gives f_n n and a torsion
// τ n / ρ with |τ| ≤ γ f_n, so face pair k spans (force_k, moment_k). With γ' = γ/ρ:
//   Q_S = f_max·min(1, γ')/√3,   Q_F = f_max·min(1, 2γ'/√(1 + γ'²)).
TEST(ComputeEpsilon, SoftFrictionlessFaceCentresClosedForms) {
  const double s = 0.04, gamma = 0.02, rho = 0.05, fmax = 1.5;
  const double gp = gamma / rho;  // 0.4
  Grasp g;
  for (int k = 0; k < 3; ++k) {
    for (double sg : {1.0, -1.0}) {
      Contact c;
      c.p_WC = sg * s * Eigen::Vector3d::Unit(k);
      c.n_WC = -sg * Eigen::Vector3d::Unit(k);
      c.friction = 0.0;
      c.model = ContactModel::kSoftFinger;
      c.torsional_friction = gamma;
      c.max_force = fmax;
      g.contacts.push_back(c);
    }
  }
  g.torque_radius = rho;
  const double qs = fmax * std::min(1.0, gp) / std::sqrt(3.0);
  const double qf = fmax * std::min(1.0, 2 * gp / std::sqrt(1 + gp * gp));
  for (ConeModel cone : {ConeModel::kLinear, ConeModel::kExact}) {
    g.cone.model = cone;
    const double tol = cone == ConeModel::kLinear ? 1e-12 : 1e-6;
    EXPECT_NEAR(Q(g, WrenchSpace::kS), qs, tol * qs);
    EXPECT_NEAR(Q(g, WrenchSpace::kF), qf, tol * qf);
  }
  // Without torsion the same contacts cannot resist any moment.
  for (Contact& c : g.contacts) c.model = ContactModel::kHardFinger;
  EXPECT_EQ(ComputeEpsilon(g, WrenchSpace::kF).status, EpsilonStatus::kDegenerate);
}

// Two hard-finger contacts never resist the moment about the line through them: Q = 0 (degenerate),
// with a certificate orthogonal to the wrench span.
TEST(ComputeEpsilon, TwoContactGraspsHaveZeroQuality) {
  std::mt19937 rng(31);
  RandomGraspSpec spec;
  spec.contacts = 2;
  spec.normal_noise = 0.0;  // antipodal-ish
  spec.min_friction = 1.0;
  spec.max_friction = 2.0;
  for (int k = 0; k < 5; ++k) {
    Grasp g = RandomGrasp(spec, rng);
    g.actuation = Eigen::MatrixXd::Ones(1, 2);
    for (ConeModel cone : {ConeModel::kLinear, ConeModel::kExact}) {
      g.cone.model = cone;
      for (WrenchSpace space : kSpaces) {
        const EpsilonResult r = ComputeEpsilon(g, space);
        EXPECT_EQ(r.status, EpsilonStatus::kDegenerate);
        EXPECT_EQ(r.value, 0.0);
        EXPECT_EQ(r.upper, 0.0);
        ASSERT_TRUE(r.certificate.has_value());
        EXPECT_NEAR(r.certificate->norm(), 1.0, 1e-12);
        EXPECT_LE(EvaluateSupport(BuildWrenchSpace(g, space), *r.certificate), 1e-9);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Linear vs exact cones.

Grasp ForceClosureGrasp(int nc, std::mt19937& rng) {
  RandomGraspSpec spec;
  spec.contacts = nc;
  spec.normal_noise = 0.15;
  spec.min_friction = spec.max_friction = 0.6;  // one μ for all contacts
  for (;;) {
    Grasp g = RandomGrasp(spec, rng);
    g.actuation = RandomPartition(nc, 2, rng);
    g.cone.model = ConeModel::kExact;
    if (ComputeEpsilon(g, WrenchSpace::kS).status == EpsilonStatus::kForceClosure) {
      g.cone.model = ConeModel::kLinear;
      return g;
    }
  }
}

// The m-edge polygon is inscribed in the circle of radius μ f_n and contains the circle of radius
// μ cos(π/m) f_n, so for the normal bound: Q_exact(μ cos(π/m)) ≤ Q_linear(μ, m) ≤ Q_exact(μ).
// For the magnitude bound the edges have length f_max, so the linear set is the normal-bound one
// scaled by 1/√(1+μ²): Q_linear,mag = Q_linear,normal/√(1+μ²) (same μ everywhere), which is ≤
// Q_exact,mag(μ) and ≥ Q_exact,mag(μ cos(π/m))/√(1+μ²); the normal-bound lower bound does not hold
// for it.
TEST(ComputeEpsilon, LinearConeSandwichedBetweenExactCones) {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 6; ++trial) {
    Grasp g = ForceClosureGrasp(3 + trial % 3, rng);
    const int m = 3 + 2 * (trial % 3);
    g.cone.edges = m;
    const double mu = g.contacts[0].friction;
    Grasp outer = g, inner = g;
    outer.cone.model = inner.cone.model = ConeModel::kExact;
    for (Contact& c : inner.contacts) c.friction = mu * std::cos(M_PI / m);
    for (WrenchSpace space : kSpaces) {
      for (ForceBound bound : {ForceBound::kNormal, ForceBound::kMagnitude}) {
        g.force_bound = outer.force_bound = inner.force_bound = bound;
        const double lin = Q(g, space);
        const EpsilonResult hi = ComputeEpsilon(outer, space);
        const EpsilonResult lo = ComputeEpsilon(inner, space);
        EXPECT_LE(lin, hi.upper * (1 + 1e-12)) << MeasureName(space) << " " << ToString(bound);
        const double shrink = bound == ForceBound::kNormal ? 1.0 : 1.0 / std::sqrt(1 + mu * mu);
        EXPECT_GE(lin, shrink * lo.lower * (1 - 1e-12))
            << MeasureName(space) << " " << ToString(bound);
      }
      Grasp normal = g, magnitude = g;
      normal.force_bound = ForceBound::kNormal;
      magnitude.force_bound = ForceBound::kMagnitude;
      EXPECT_NEAR(Q(magnitude, space), Q(normal, space) / std::sqrt(1 + mu * mu), 1e-12);
    }
  }
}

// Doubling m keeps the old edges (θ_j = 2πj/m), so Q_linear is non-decreasing and tends to Q_exact.
TEST(ComputeEpsilon, LinearConeConvergesToExactAsEdgesGrow) {
  std::mt19937 rng(42);
  const Grasp base = ForceClosureGrasp(4, rng);
  for (WrenchSpace space : kSpaces) {
    Grasp exact = base;
    exact.cone.model = ConeModel::kExact;
    const EpsilonResult qe = ComputeEpsilon(exact, space);
    double previous = 0.0;
    for (int m : {4, 8, 16, 32, 64, 128}) {
      Grasp g = base;
      g.cone.edges = m;
      const double q = Q(g, space);
      EXPECT_GE(q, previous * (1 - 1e-12)) << MeasureName(space) << " m " << m;
      EXPECT_LE(q, qe.upper * (1 + 1e-12));
      // Within the sandwich width: Q_exact(μ) − Q_exact(μ cos π/m) = O(1 − cos π/m).
      EXPECT_LE(qe.upper - q, 2.0 * (1 - std::cos(M_PI / m)) * qe.upper + 1e-6 * qe.upper)
          << MeasureName(space) << " m " << m;
      previous = q;
    }
    EXPECT_NEAR(previous, qe.value, 1e-3 * qe.value);
  }
}

TEST(ComputeEpsilon, ExactConesMeetTheirTolerance) {
  std::mt19937 rng(43);
  for (int trial = 0; trial < 6; ++trial) {
    Grasp g = ForceClosureGrasp(3 + trial, rng);
    g.cone.model = ConeModel::kExact;
    if (trial % 2) g.force_bound = ForceBound::kMagnitude;
    if (trial == 3) {
      g.contacts[1].model = ContactModel::kSoftFinger;
      g.contacts[1].torsional_friction = 0.01;
    }
    for (WrenchSpace space : kSpaces) {
      const EpsilonResult r = ComputeEpsilon(g, space);
      EXPECT_EQ(r.status, EpsilonStatus::kForceClosure);
      EXPECT_TRUE(r.converged);
      EXPECT_EQ(r.relative_tolerance, 1e-6);
      // Certified to the documented tolerance: relative 1e-6 plus the rounding allowance.
      EXPECT_LE(r.upper - r.lower, 1e-6 * r.upper + 4.0 * r.rounding_allowance);
      EXPECT_GT(r.lower, 0.0);
      // The weakest direction attains the upper bound (less its rounding allowance).
      EXPECT_NEAR(EvaluateSupport(BuildWrenchSpace(g, space), r.weakest_direction),
                  r.upper - r.rounding_allowance, 1e-12 * r.upper);
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Invariants every measure passes.

TEST(ComputeEpsilon, InvariantsOfEveryMeasure) {
  std::mt19937 rng(51);
  for (int trial = 0; trial < 4; ++trial) {
    const Grasp base = ForceClosureGrasp(3 + trial % 2, rng);
    for (ConeModel cone : {ConeModel::kLinear, ConeModel::kExact}) {
      for (ForceBound bound : {ForceBound::kNormal, ForceBound::kMagnitude}) {
        Grasp g = base;
        g.cone.model = cone;
        g.cone.edges = 6;
        g.force_bound = bound;
        const double tol = cone == ConeModel::kLinear ? 1e-9 : 3e-6;
        // Raising μ never decreases Q, except for the magnitude-bound linear cone, whose edges tilt
        // away from the normal as μ grows (docs/measures.md).
        const bool monotone = !(cone == ConeModel::kLinear && bound == ForceBound::kMagnitude);
        for (WrenchSpace space : kSpaces) {
          SCOPED_TRACE(std::string(MeasureName(space)) + " " + ToString(cone) + " " +
                       ToString(bound));
          ExpectMeasureInvariants([space](const Grasp& x) { return Q(x, space); }, g, rng, tol,
                                  monotone);
        }
      }
    }
  }
}

TEST(ComputeEpsilon, OrderingAndMonotonicity) {
  std::mt19937 rng(52);
  for (int trial = 0; trial < 12; ++trial) {
    RandomGraspSpec spec;
    spec.contacts = 3 + trial % 4;
    spec.normal_noise = 0.2;
    Grasp g = RandomGrasp(spec, rng);
    g.cone.model = trial % 3 == 0 ? ConeModel::kExact : ConeModel::kLinear;
    g.actuation = RandomPartition(spec.contacts, 1 + trial % spec.contacts, rng);
    const double tol = g.cone.model == ConeModel::kLinear ? 1e-12 : 2e-6;
    const EpsilonResult S = ComputeEpsilon(g, WrenchSpace::kS);
    const EpsilonResult U = ComputeEpsilon(g, WrenchSpace::kU);
    const EpsilonResult F = ComputeEpsilon(g, WrenchSpace::kF);
    // Q_S ≤ Q_U ≤ Q_F when every contact belongs to exactly one actuator.
    EXPECT_LE(S.value, U.value * (1 + tol) + 1e-15);
    EXPECT_LE(U.value, F.value * (1 + tol) + 1e-15);
    // Adding a contact never decreases Q_F (nor Q_S).
    Grasp more = g;
    more.actuation.reset();
    Contact extra;
    extra.p_WC = g.contacts[0].p_WC + Eigen::Vector3d(0.01, 0.02, -0.01);
    extra.n_WC = -g.contacts[0].n_WC;
    extra.friction = 0.4;
    more.contacts.push_back(extra);
    more.reference_point = ResolveConventions(g).reference_point;  // keep c and ρ fixed
    more.torque_radius = ResolveConventions(g).torque_radius;
    Grasp same = g;
    same.reference_point = more.reference_point;
    same.torque_radius = more.torque_radius;
    EXPECT_GE(Q(more, WrenchSpace::kF), Q(same, WrenchSpace::kF) * (1 - tol));
    EXPECT_GE(Q(more, WrenchSpace::kS), Q(same, WrenchSpace::kS) * (1 - tol));
  }
}

// Non-force-closure results carry a certificate u with h(u) ≤ 0, checked here independently of the
// library's support code: against the explicit point set (linear cones) or the cone closed form
// evaluated with the grasp matrix (exact cones, hard fingers, normal bound).
TEST(ComputeEpsilon, NotForceClosureCertificatesAreValid) {
  std::mt19937 rng(61);
  int certified = 0;
  for (int trial = 0; trial < 40; ++trial) {
    RandomGraspSpec spec;
    spec.contacts = 3 + trial % 3;
    spec.normal_noise = 1.2;  // mostly not force closure
    spec.min_friction = 0.1;
    spec.max_friction = 0.4;
    Grasp g = RandomGrasp(spec, rng);
    g.cone.edges = 4;
    g.cone.model = trial % 2 ? ConeModel::kExact : ConeModel::kLinear;
    g.actuation = RandomPartition(spec.contacts, 2, rng);
    for (WrenchSpace space : kSpaces) {
      const EpsilonResult r = ComputeEpsilon(g, space);
      if (r.status != EpsilonStatus::kNotForceClosure) continue;
      ++certified;
      EXPECT_EQ(r.value, 0.0);
      EXPECT_EQ(r.upper, 0.0);
      ASSERT_TRUE(r.certificate.has_value());
      const Vector6d u = *r.certificate;
      EXPECT_NEAR(u.norm(), 1.0, 1e-12);
      const WrenchSpaceModel model = BuildWrenchSpace(g, space);
      double h = 0.0;
      if (g.cone.model == ConeModel::kLinear) {
        h = (u.transpose() * ExplicitWrenchPoints(model, 1'000'000)).maxCoeff();
      } else {
        // Every contact's cone has u·G_j f ≤ 0 for all its forces iff v_n + μ‖v_t‖ ≤ 0, v = G_jᵀu.
        const WrenchConventions conv = ResolveConventions(g);
        const Eigen::MatrixXd G =
            ComputeGraspMatrix(g.contacts, conv.reference_point, conv.torque_radius);
        for (std::size_t j = 0; j < g.contacts.size(); ++j) {
          const Eigen::Vector3d v =
              G.middleCols<3>(3 * static_cast<Eigen::Index>(j)).transpose() * u;
          const Eigen::Vector3d n = g.contacts[j].n_WC.normalized();
          const double vn = v.dot(n);
          h = std::max(
              h, g.contacts[j].max_force * (vn + g.contacts[j].friction * (v - vn * n).norm()));
        }
      }
      EXPECT_LE(h, 1e-12 * model.scale) << MeasureName(space) << " trial " << trial;
    }
  }
  EXPECT_GT(certified, 20);
}

// ---------------------------------------------------------------------------------------------------
// The paper's Fig. 1 situation: a thumb opposing a two-phalanx finger. With the same three
// contacts, A = I (every contact its own actuator, GWS_F), A = [1 1 1] (one actuator, GWS_S) and A
// = [[1,0,0],[0,1,1]] (thumb + one tendon for both phalanges) order as Q_S ≤ Q_U ≤ Q_F. Same
// contacts as data/grasps/fig1_three_contacts.json.
Grasp Fig1Grasp() {
  Grasp g;
  auto add = [&](Eigen::Vector3d p, Eigen::Vector3d n, double fmax, const char* finger,
                 const char* link) {
    Contact c;
    c.p_WC = p;
    c.n_WC = n;
    c.friction = 0.6;
    c.max_force = fmax;
    c.finger = finger;
    c.link = link;
    g.contacts.push_back(c);
  };
  add({0.0, -0.03, 0.0}, {0.0, 1.0, 0.0}, 20.0, "thumb", "thumb_distal");
  add({0.015, 0.0259808, -0.015}, {-0.5, -0.866025, 0.0}, 10.0, "finger", "proximal");
  add({-0.015, 0.0259808, 0.015}, {0.5, -0.866025, 0.0}, 10.0, "finger", "distal");
  return g;
}

TEST(ComputeEpsilon, Fig1ActuationOrdersTheMeasures) {
  for (ConeModel cone : {ConeModel::kLinear, ConeModel::kExact}) {
    Grasp g = Fig1Grasp();
    g.cone.model = cone;
    g.actuation = Eigen::MatrixXd::Identity(3, 3);
    const double qf = Q(g, WrenchSpace::kU);
    EXPECT_NEAR(qf, Q(g, WrenchSpace::kF), 1e-12 * qf);
    g.actuation = Eigen::MatrixXd::Ones(1, 3);
    const double qs = Q(g, WrenchSpace::kU);
    EXPECT_NEAR(qs, Q(g, WrenchSpace::kS), 1e-12 * qs);
    Eigen::MatrixXd A(2, 3);
    A << 1, 0, 0, 0, 1, 1;
    g.actuation = A;
    const double qu = Q(g, WrenchSpace::kU);
    // Strict, with margin: sharing one bound between the phalanges costs the finger half its force.
    EXPECT_GT(qs, 0.0);
    EXPECT_LT(qs, 0.9 * qu);
    EXPECT_LT(qu, 0.9 * qf);
  }
}

// ---------------------------------------------------------------------------------------------------
// Independent reference data: the union-hull Q_ε computed with Octave convhulln for the SynGrasp
// paradigmatic-hand cases (/work/shared/golden/syngrasp/README.md, field
// qepsilon_independent_not_syngrasp): normal component 1, contact frames from the same tangent
// rule.
TEST(ComputeEpsilon, MatchesSynGraspReferenceUnionHull) {
  for (const char* name : {"precision3_ftip", "precision5_ftip"}) {
    std::ifstream in(std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/" + name + ".json");
    if (!in.good()) GTEST_SKIP() << "golden data not available";
    const nlohmann::json doc = nlohmann::json::parse(in);
    Grasp g;
    const auto& points = doc.at("contact_points");
    const auto& normals = doc.at("contact_normals");
    for (std::size_t i = 0; i < points.size(); ++i) {
      Contact c;
      for (int k = 0; k < 3; ++k) {
        c.p_WC[k] = points[i][k].get<double>() * 1e-3;  // mm → m
        c.n_WC[k] = normals[i][k].get<double>();
      }
      c.max_force = 1.0;
      g.contacts.push_back(c);
    }
    Eigen::Vector3d centre;
    for (int k = 0; k < 3; ++k) centre[k] = doc.at("object_center")[k].get<double>() * 1e-3;
    g.reference_point = centre;
    for (const auto& ref : doc.at("qepsilon_independent_not_syngrasp")) {
      for (Contact& c : g.contacts) c.friction = ref.at("mu").get<double>();
      g.cone.edges = ref.at("edges").get<int>();
      g.torque_radius = ref.at("rho_mm").get<double>() * 1e-3;
      const EpsilonResult r = ComputeEpsilon(g, WrenchSpace::kS);
      EXPECT_NEAR(r.value, ref.at("Q").get<double>(), 1e-10) << name << " " << ref.dump();
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Reentrancy: different grasps on several threads at once give the serial results, bit for bit.
TEST(ComputeEpsilon, ThreadSafe) {
  std::mt19937 rng(71);
  std::vector<Grasp> grasps;
  for (int i = 0; i < 24; ++i) {
    RandomGraspSpec spec;
    spec.contacts = 3 + i % 6;
    Grasp g = RandomGrasp(spec, rng);
    g.cone.model = i % 4 == 0 ? ConeModel::kExact : ConeModel::kLinear;
    g.actuation = RandomPartition(spec.contacts, 2, rng);
    grasps.push_back(g);
  }
  struct Out {
    double lower[3], upper[3], explicit_s;
  };
  auto run = [&](std::size_t i) {
    Out o;
    for (int s = 0; s < 3; ++s) {
      const EpsilonResult r = ComputeEpsilon(grasps[i], kSpaces[s]);
      o.lower[s] = r.lower;
      o.upper[s] = r.upper;
    }
    o.explicit_s = grasps[i].cone.model == ConeModel::kLinear
                       ? ComputeEpsilonExplicit(grasps[i], WrenchSpace::kS).value
                       : 0.0;
    return o;
  };
  std::vector<Out> serial(grasps.size()), parallel(grasps.size());
  for (std::size_t i = 0; i < grasps.size(); ++i) serial[i] = run(i);
  std::vector<std::thread> threads;
  const std::size_t nthreads = 4;
  for (std::size_t t = 0; t < nthreads; ++t) {
    threads.emplace_back([&, t] {
      for (std::size_t i = t; i < grasps.size(); i += nthreads) parallel[i] = run(i);
    });
  }
  for (std::thread& th : threads) th.join();
  for (std::size_t i = 0; i < grasps.size(); ++i) {
    for (int s = 0; s < 3; ++s) {
      EXPECT_EQ(parallel[i].lower[s], serial[i].lower[s]) << i;
      EXPECT_EQ(parallel[i].upper[s], serial[i].upper[s]) << i;
    }
    EXPECT_EQ(parallel[i].explicit_s, serial[i].explicit_s) << i;
  }
}

// ---------------------------------------------------------------------------------------------------
// Options, budget and recorded conventions.
TEST(ComputeEpsilon, OptionsAreValidated) {
  std::mt19937 rng(81);
  const Grasp g = RandomGrasp(RandomGraspSpec{}, rng);
  EpsilonOptions o;
  o.relative_tolerance = 1.0;
  EXPECT_THROW(ComputeEpsilon(g, WrenchSpace::kF, o), InputError);
  o.relative_tolerance = std::nan("");
  EXPECT_THROW(ComputeEpsilon(g, WrenchSpace::kF, o), InputError);
  o = EpsilonOptions{};
  o.max_support_queries = 0;
  try {
    ComputeEpsilon(g, WrenchSpace::kF, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_support_queries"), std::string::npos);
  }
}

TEST(ComputeEpsilon, QueryBudgetGivesCertifiedBoundsWithoutConvergence) {
  std::mt19937 rng(82);
  Grasp g = ForceClosureGrasp(12, rng);
  g.cone.edges = 16;
  const EpsilonResult full = ComputeEpsilon(g, WrenchSpace::kF);
  ASSERT_TRUE(full.converged);
  EpsilonOptions o;
  o.max_support_queries = full.support_queries / 2;
  const EpsilonResult part = ComputeEpsilon(g, WrenchSpace::kF, o);
  EXPECT_FALSE(part.converged);
  EXPECT_LE(part.support_queries, o.max_support_queries);
  EXPECT_LE(part.lower, full.value * (1 + 1e-12));
  EXPECT_GE(part.upper, full.value * (1 - 1e-12));
  // A looser tolerance needs fewer queries.
  o = EpsilonOptions{};
  o.relative_tolerance = 0.05;
  const EpsilonResult loose = ComputeEpsilon(g, WrenchSpace::kF, o);
  EXPECT_TRUE(loose.converged);
  EXPECT_LE(loose.upper - loose.lower, 0.05 * loose.upper);
  EXPECT_LE(loose.support_queries, full.support_queries);
}

TEST(ComputeEpsilon, ResultRecordsConventionsAndCounters) {
  std::mt19937 rng(83);
  Grasp g = ForceClosureGrasp(4, rng);
  g.force_bound = ForceBound::kMagnitude;
  g.cone.edges = 5;
  const EpsilonResult r = ComputeEpsilon(g, WrenchSpace::kF);
  EXPECT_EQ(r.space, WrenchSpace::kF);
  EXPECT_EQ(r.conventions.force_bound, ForceBound::kMagnitude);
  EXPECT_EQ(r.conventions.cone.edges, 5);
  EXPECT_EQ(r.conventions.reference_point_source, ReferencePointSource::kContactCentroid);
  EXPECT_EQ(r.rank, 6);
  EXPECT_GE(r.support_queries, 12);
  EXPECT_GE(r.hull_vertices, 7);
  EXPECT_GT(r.hull_facets, 7);
  EXPECT_GE(r.seconds, 0.0);
  EXPECT_STREQ(ToString(EpsilonStatus::kNotForceClosure), "not_force_closure");
}

}  // namespace
}  // namespace graspq::quality
