// Worst-case Q_ε under contact uncertainty (uncertainty.h): the certified bound is never above the Q of an
// explicitly perturbed grasp (random and extreme perturbations), r = θ = 0 gives the nominal Q, the bound is
// monotone in the uncertainty, the ICR radius matches its closed form, and bad input is named.
#include "graspq/quality/uncertainty.h"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "uncertainty_test_util.h"

namespace graspq::quality {
namespace {

#if defined(GRASPQ_TEST_SANITIZED)
constexpr int kPerturbations = 1000;  // the sanitizer build runs ~10x slower
#else
constexpr int kPerturbations = 10000;
#endif

/// Three contacts 120 degrees apart on a circle of radius a about the origin, inward normals, three-edge
/// cones: a force-closure grasp (with μ large enough) that is cheap to evaluate 10^4 times in every space.
Grasp TriangleGrasp(double a, double mu, double f_max, int edges = 3) {
  Grasp g;
  for (int k = 0; k < 3; ++k) {
    const double t = 2.0 * M_PI * k / 3.0;
    Contact c;
    c.p_WC = a * Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
    c.n_WC = -c.p_WC.normalized();
    c.friction = mu;
    c.max_force = f_max;
    g.contacts.push_back(c);
  }
  g.reference_point = Eigen::Vector3d::Zero();
  g.torque_radius = a;
  g.cone.edges = edges;
  return g;
}

void ExpectBoundHoldsForPerturbations(const Grasp& g, WrenchSpace space, double r, double theta) {
  const auto unc = Uniform(g.contacts.size(), r, theta);
  WorstCaseOptions o;
  o.samples = 8;
  const WorstCaseResult w = ComputeWorstCaseEpsilon(g, space, unc, o);
  ASSERT_EQ(w.status, WorstCaseStatus::kCertified) << "the test wants a bound that certifies something";
  ASSERT_GT(w.lower, 0.0);
  EXPECT_LT(w.lower, w.nominal.lower);
  std::mt19937_64 rng(7);
  double smallest = w.nominal.upper;
  for (int k = 0; k < kPerturbations; ++k) {
    const Grasp p = RandomPerturbation(g, w.conventions, r, theta, rng, k % 2 == 0);
    const EpsilonResult q = ComputeEpsilon(p, space);
    ASSERT_EQ(q.status, EpsilonStatus::kForceClosure) << "perturbation " << k;
    // Q(perturbed) ≤ q.upper; the certified worst case must not exceed any perturbed grasp's Q.
    ASSERT_LE(w.lower, q.upper) << "perturbation " << k;
    smallest = std::min(smallest, q.upper);
  }
  EXPECT_LE(w.lower, smallest);
  EXPECT_LE(w.upper, w.nominal.upper);
}

TEST(WorstCaseEpsilon, NeverAbovePerturbedGraspsS) {
  ExpectBoundHoldsForPerturbations(TriangleGrasp(0.05, 0.8, 10.0), WrenchSpace::kS, 0.002, 0.05);
}

TEST(WorstCaseEpsilon, NeverAbovePerturbedGraspsF) {
  ExpectBoundHoldsForPerturbations(TriangleGrasp(0.05, 0.8, 10.0), WrenchSpace::kF, 0.002, 0.05);
}

TEST(WorstCaseEpsilon, NeverAbovePerturbedGraspsUWithActuation) {
  Grasp g = TriangleGrasp(0.05, 0.8, 10.0);
  Eigen::MatrixXd A(2, 3);
  A << 1, 1, 0,  //
      0, 0, 1;
  g.actuation = A;
  ExpectBoundHoldsForPerturbations(g, WrenchSpace::kU, 0.002, 0.05);
}

TEST(WorstCaseEpsilon, ZeroUncertaintyIsTheNominalQ) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 3.0);
  for (WrenchSpace s : {WrenchSpace::kS, WrenchSpace::kF}) {
    const WorstCaseResult w = ComputeWorstCaseEpsilon(g, s, Uniform(3, 0.0, 0.0));
    const EpsilonResult q = ComputeEpsilon(g, s);
    EXPECT_EQ(w.support_shift, 0.0);
    EXPECT_EQ(w.status, WorstCaseStatus::kCertified);
    EXPECT_NEAR(w.lower, q.lower, 1e-14 * q.lower);
    EXPECT_NEAR(w.upper, q.upper, 1e-12 * q.upper);
  }
}

TEST(WorstCaseEpsilon, MonotoneInTheUncertainty) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 3.0);
  WorstCaseOptions o;
  o.samples = 0;
  double last_r = std::numeric_limits<double>::infinity();
  for (double r : {0.0, 0.0005, 0.001, 0.002, 0.004}) {
    const double lower = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, r, 0.02), o).lower;
    EXPECT_LE(lower, last_r);
    last_r = lower;
  }
  double last_t = std::numeric_limits<double>::infinity();
  for (double t : {0.0, 0.01, 0.02, 0.05, 0.1}) {
    const double lower = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, t), o).lower;
    EXPECT_LE(lower, last_t);
    last_t = lower;
  }
}

TEST(WorstCaseEpsilon, ShiftBoundMatchesTheHandDerivation) {
  // One contact at distance a from c, normal bound: F̄ = f_max √(1+μ²); with θ = 0 the wrench moves by at
  // most F̄ r / ρ; with r = 0 by F̄ √(s² + (a s / ρ)²), s = 2 sin(θ/2).
  const Grasp g = TriangleGrasp(0.05, 0.8, 3.0);
  const WrenchSpaceModel m = BuildWrenchSpace(g, WrenchSpace::kF);
  const double fbar = 3.0 * std::sqrt(1.64);
  const auto d0 = ContactWrenchShifts(m, g.contacts, Uniform(3, 0.001, 0.0));
  const double s = 2.0 * std::sin(0.05);
  const auto d1 = ContactWrenchShifts(m, g.contacts, Uniform(3, 0.0, 0.1));
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(d0[j], fbar * 0.001 / 0.05, 1e-15);
    EXPECT_NEAR(d1[j], fbar * std::hypot(s, 0.05 * s / 0.05), 1e-15);
  }
  // GWS_F sums the contacts' shifts, GWS_S takes the largest.
  EXPECT_NEAR(SupportShiftBound(m, g.contacts, Uniform(3, 0.001, 0.0)), 3 * d0[0], 1e-14);
  const WrenchSpaceModel ms = BuildWrenchSpace(g, WrenchSpace::kS);
  EXPECT_NEAR(SupportShiftBound(ms, g.contacts, Uniform(3, 0.001, 0.0)), d0[0], 1e-15);
}

TEST(WorstCaseEpsilon, IcrRadiusHasTheClosedForm) {
  // θ = 0: Δ(r) = r Σ F̄_j / ρ for GWS_F, so the certified force-closure radius is L ρ / Σ F̄_j.
  const Grasp g = TriangleGrasp(0.05, 0.8, 3.0);
  WorstCaseOptions o;
  o.samples = 0;
  o.icr = true;
  const WorstCaseResult w = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.0, 0.0), o);
  ASSERT_TRUE(w.icr_radius.has_value());
  const double expected = w.nominal.lower * 0.05 / (3 * 3.0 * std::sqrt(1.64));
  EXPECT_NEAR(*w.icr_radius, expected, 1e-9 * expected);
  // At the ICR radius the bound is (just) positive, slightly beyond it vacuous.
  EXPECT_EQ(ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.999 * expected, 0.0), o).status,
            WorstCaseStatus::kCertified);
  EXPECT_EQ(ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 1.001 * expected, 0.0), o).status,
            WorstCaseStatus::kVacuous);
  // A threshold shrinks it.
  o.icr_threshold = 0.5 * w.nominal.lower;
  const WorstCaseResult half = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.0, 0.0), o);
  EXPECT_NEAR(*half.icr_radius, 0.5 * expected, 1e-9 * expected);
}

TEST(WorstCaseEpsilon, LargeUncertaintyIsVacuousOrNotRobustNeverASilentZero) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 1.0);
  WorstCaseOptions o;
  o.samples = 64;
  const WorstCaseResult w = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.0, 1.2), o);
  EXPECT_TRUE(w.status == WorstCaseStatus::kVacuous || w.status == WorstCaseStatus::kNotRobust) << ToString(w.status);
  EXPECT_EQ(w.lower, 0.0);
  EXPECT_GT(w.support_shift, w.nominal.lower);
  if (w.status == WorstCaseStatus::kNotRobust) {
    EXPECT_EQ(w.upper, 0.0);
    ASSERT_EQ(w.witness.size(), 3u);
    EXPECT_NE(ComputeEpsilon(PerturbGrasp(g, w.conventions, std::vector<Eigen::Vector3d>(3, Eigen::Vector3d::Zero()),
                                          std::vector<Eigen::Matrix3d>(3, Eigen::Matrix3d::Identity())),
                             WrenchSpace::kF)
                  .status,
              EpsilonStatus::kNotForceClosure);
  }
}

TEST(WorstCaseEpsilon, TiltingFrictionlessNormalsBreaksForceClosureAndIsCaught) {
  // Frictionless contacts on a cube's faces: force closure only because the normals are exact; tilting them
  // lets a twist escape. The sampled upper bound must find a grasp without force closure or stay vacuous.
  Grasp g;
  const double a = 0.05;
  for (int axis = 0; axis < 3; ++axis) {
    for (double sgn : {1.0, -1.0}) {
      for (double off : {0.3, -0.3}) {
        Contact c;
        c.p_WC = Eigen::Vector3d::Zero();
        c.p_WC[axis] = sgn * a;
        c.p_WC[(axis + 1) % 3] = off * a;
        c.n_WC = Eigen::Vector3d::Zero();
        c.n_WC[axis] = -sgn;
        c.friction = 0.0;
        g.contacts.push_back(c);
      }
    }
  }
  g.reference_point = Eigen::Vector3d::Zero();
  g.torque_radius = a;
  const WorstCaseResult w = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(12, 0.0, 0.3));
  EXPECT_NE(w.status, WorstCaseStatus::kCertified);
  EXPECT_EQ(w.lower, 0.0);
}

TEST(WorstCaseEpsilon, NotForceClosureNominalIsZero) {
  Grasp g = TriangleGrasp(0.05, 0.8, 1.0);
  g.contacts.resize(2);  // two contacts are never force closure in 6-D (no moment about their line)
  const WorstCaseResult w = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(2, 0.001, 0.01));
  EXPECT_EQ(w.status, WorstCaseStatus::kNotForceClosure);
  EXPECT_EQ(w.lower, 0.0);
  EXPECT_EQ(w.upper, 0.0);
}

TEST(WorstCaseEpsilon, DeterministicGivenTheSeed) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 3.0);
  WorstCaseOptions o;
  o.samples = 16;
  o.seed = 42;
  const auto a = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, 0.02), o);
  const auto b = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, 0.02), o);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_EQ(a.worst_sample, b.worst_sample);
}

TEST(WorstCaseEpsilon, BadInputNamesTheField) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 3.0);
  const auto message = [&](std::vector<ContactUncertainty> u, WorstCaseOptions o = {}) {
    try {
      ComputeWorstCaseEpsilon(g, WrenchSpace::kF, u, o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(Uniform(3, -0.001, 0.0)).find("contact 0: uncertainty.position"), std::string::npos);
  EXPECT_NE(message(Uniform(3, 0.0, 1.6)).find("uncertainty.normal_angle must be in [0, pi/2)"), std::string::npos);
  EXPECT_NE(message(Uniform(3, 0.0, std::nan(""))).find("normal_angle"), std::string::npos);
  EXPECT_NE(message(Uniform(2, 0.0, 0.0)).find("one entry per contact expected (3), got 2"), std::string::npos);
  WorstCaseOptions o;
  o.samples = -1;
  EXPECT_NE(message(Uniform(3, 0.0, 0.0), o).find("uncertainty.samples"), std::string::npos);
}

/// The object moved rigidly relative to the hand (seen from the object: the hand moved by the inverse
/// motion, p ↦ Rᵀ(p − c − t) + c, frames turned by Rᵀ), then every contact by its own perturbation.
Grasp RigidlyPerturbed(const Grasp& g, const WrenchConventions& conv, const ObjectPoseUncertainty& pose, double r,
                       double theta, std::mt19937_64& rng, bool extreme) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const auto unit = [&] { return Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized(); };
  const Eigen::Matrix3d Rp =
      Eigen::AngleAxisd(extreme ? pose.rotation : pose.rotation * u01(rng), unit()).toRotationMatrix();
  const Eigen::Vector3d t = (extreme ? pose.translation : pose.translation * std::cbrt(u01(rng))) * unit();
  const Eigen::Vector3d& c = conv.reference_point;
  std::vector<Eigen::Vector3d> dp;
  std::vector<Eigen::Matrix3d> R;
  for (const Contact& k : g.contacts) {
    const double rr = extreme ? r : r * std::cbrt(u01(rng));
    const double aa = extreme ? theta : theta * u01(rng);
    dp.push_back(Rp.transpose() * (k.p_WC - c - t) + c - k.p_WC + rr * unit());
    R.push_back(Eigen::AngleAxisd(aa, unit()).toRotationMatrix() * Rp.transpose());
  }
  return PerturbGrasp(g, conv, dp, R);
}

TEST(WorstCaseEpsilon, ObjectPoseCombinedSetCoversEveryRigidMotion) {
  Grasp g = TriangleGrasp(0.05, 0.8, 10.0);
  g.contacts[0].p_WC.z() = 0.03;  // contacts at different distances from c
  const Eigen::Vector3d c(0.01, -0.02, 0.0);
  const ObjectPoseUncertainty pose{0.002, 0.1};
  const auto combined = CombineObjectPoseUncertainty(g.contacts, c, Uniform(3, 0.001, 0.02), pose);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(pose.rotation, axis).toRotationMatrix();
    const Eigen::Vector3d t = pose.translation * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
    for (std::size_t j = 0; j < 3; ++j) {
      const Eigen::Vector3d& p = g.contacts[j].p_WC;
      const double moved = (R.transpose() * (p - c - t) + c - p).norm();
      ASSERT_LE(moved, combined[j].position - 0.001 + 1e-15) << "motion " << k << ", contact " << j;
      ASSERT_LE(Eigen::AngleAxisd(R.transpose()).angle(), combined[j].normal_angle - 0.02 + 1e-15);
    }
  }
  // Tight: a rotation about an axis ⟂ (p − c), the translation along the displacement, reach the bound.
  const Eigen::Vector3d arm = g.contacts[1].p_WC - c;
  const Eigen::Vector3d axis = arm.unitOrthogonal();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(pose.rotation, axis).toRotationMatrix();
  const Eigen::Vector3d d = (R.transpose() - Eigen::Matrix3d::Identity()) * arm;
  const Eigen::Vector3d t = -pose.translation * (R * d.normalized());
  const double moved = (R.transpose() * (arm - t) - arm).norm();
  EXPECT_NEAR(moved, combined[1].position - 0.001, 1e-15);
  EXPECT_NEAR(combined[1].position, 0.001 + 0.002 + 2 * std::sin(0.05) * arm.norm(), 1e-16);
  EXPECT_DOUBLE_EQ(combined[1].normal_angle, 0.12);
}

TEST(WorstCaseEpsilon, ObjectPoseBoundNeverAboveRigidlyPerturbedGrasps) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 10.0);
  WorstCaseOptions o;
  o.samples = 8;
  o.object_pose = {0.001, 0.03};
  const double r = 0.001;
  const double theta = 0.02;
  const WorstCaseResult w = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, r, theta), o);
  ASSERT_EQ(w.status, WorstCaseStatus::kCertified);
  const WorstCaseResult own = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, r, theta));
  EXPECT_LT(w.lower, own.lower) << "the pose error must cost something";
  EXPECT_DOUBLE_EQ(w.combined[0].normal_angle, theta + 0.03);
  std::mt19937_64 rng(11);
  for (int k = 0; k < kPerturbations / 10; ++k) {
    const Grasp p = RigidlyPerturbed(g, w.conventions, o.object_pose, r, theta, rng, k % 2 == 0);
    const EpsilonResult q = ComputeEpsilon(p, WrenchSpace::kF);
    ASSERT_EQ(q.status, EpsilonStatus::kForceClosure) << "perturbation " << k;
    ASSERT_LE(w.lower, q.upper) << "perturbation " << k;
  }
  // The sampled upper bound comes from grasps of the set (rigid motions, then own perturbations).
  EXPECT_LE(w.upper, w.nominal.upper);
  EXPECT_GE(w.upper, w.lower);
}

TEST(WorstCaseEpsilon, ObjectPoseZeroIsTheContactSetAndIcrKeepsThePoseOnTop) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 10.0);
  WorstCaseOptions o;
  o.icr = true;
  const WorstCaseResult plain = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, 0.0), o);
  o.object_pose = {0.0, 0.0};
  const WorstCaseResult zero = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, 0.0), o);
  EXPECT_EQ(zero.lower, plain.lower);
  EXPECT_EQ(*zero.icr_radius, *plain.icr_radius);
  o.object_pose = {0.002, 0.0};  // a pure translation τ adds τ to every radius: the ICR shrinks by exactly τ
  const WorstCaseResult moved = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, 0.0), o);
  EXPECT_NEAR(*moved.icr_radius, *plain.icr_radius - 0.002, 1e-12);
}

TEST(WorstCaseEpsilon, ObjectPoseBadInputNamesTheField) {
  const Grasp g = TriangleGrasp(0.05, 0.8, 3.0);
  const auto message = [&](ObjectPoseUncertainty pose, double theta) {
    WorstCaseOptions o;
    o.object_pose = pose;
    try {
      ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.0, theta), o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({-1e-3, 0.0}, 0.0).find("uncertainty.object_pose.translation"), std::string::npos);
  EXPECT_NE(message({0.0, 1.6}, 0.0).find("uncertainty.object_pose.rotation must be in [0, pi/2)"), std::string::npos);
  EXPECT_NE(message({0.0, 0.8}, 0.8).find("contact 0: uncertainty.normal_angle + object_pose.rotation"),
            std::string::npos);
}

}  // namespace
}  // namespace graspq::quality
