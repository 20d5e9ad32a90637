// Worst-case Q_ε under force_limits statics (uncertainty.h, docs/measures.md "Uncertainty under statics"):
// σ·(L − Δ) is never above the Q of a perturbed grasp whose Jacobians move with its points (J − [Δp]× J_ω),
// r = θ = 0 gives σ = 1 and the nominal bound, σ matches a hand computation, and a transmission is reported
// as not certifiable.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/statics_force_set.h"
#include "graspq/quality/uncertainty.h"
#include "uncertainty_test_util.h"

namespace graspq::quality {
namespace {

#if defined(GRASPQ_TEST_SANITIZED)
constexpr int kStaticsPerturbations = 100;  // every perturbed grasp solves its own LPs
#else
constexpr int kStaticsPerturbations = 1000;
#endif

constexpr double kTorqueLimit = 0.5;  // N·m
constexpr double kCap = 10.0;         // N

/// Three two-joint fingers 120° apart, each touching a circle of radius a with its distal link: contact k
/// at a(cos t, sin t, 0), inward normal; joint axes tangential (−sin t, cos t, 0) through o1 = p + 0.02 r̂ +
/// 0.06 ẑ and o2 = p + 0.03 ẑ, so J's columns are axis × (p − o) and J_ω's the axes (a rigid kinematic
/// chain: the pair is consistent for every point of the link). Six independent joints limited to 0.5 N·m,
/// caps of 10 N.
Grasp FingerGrasp(double a, double mu) {
  Grasp g;
  HandStatics s;
  const int nq = 6;
  s.joint_torque_limits = Eigen::VectorXd::Constant(nq, kTorqueLimit);
  s.contact_caps = Eigen::VectorXd::Constant(3, kCap);
  for (int k = 0; k < 3; ++k) {
    const double t = 2.0 * M_PI * k / 3.0;
    const Eigen::Vector3d radial(std::cos(t), std::sin(t), 0.0);
    Contact c;
    c.p_WC = a * radial;
    c.n_WC = -radial;
    c.friction = mu;
    g.contacts.push_back(c);
    const Eigen::Vector3d axis(-std::sin(t), std::cos(t), 0.0);
    const Eigen::Vector3d o1 = c.p_WC + 0.02 * radial + 0.06 * Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d o2 = c.p_WC + 0.03 * Eigen::Vector3d::UnitZ();
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, nq), W = Eigen::MatrixXd::Zero(3, nq);
    J.col(2 * k) = axis.cross(c.p_WC - o1);
    J.col(2 * k + 1) = axis.cross(c.p_WC - o2);
    W.col(2 * k) = axis;
    W.col(2 * k + 1) = axis;
    s.jacobians.push_back(J);
    s.angular_jacobians.push_back(W);
  }
  g.reference_point = Eigen::Vector3d::Zero();
  g.torque_radius = a;
  g.cone.edges = 4;
  g.force_limits = ForceLimitModel::kStatics;
  g.statics = s;
  return g;
}

void ExpectStaticsBoundHolds(const Grasp& g, WrenchSpace space, double r, double theta) {
  WorstCaseOptions o;
  o.samples = 8;
  const WorstCaseResult w = ComputeWorstCaseEpsilon(g, space, Uniform(g.contacts.size(), r, theta), o);
  ASSERT_EQ(w.status, WorstCaseStatus::kCertified) << ToString(w.status) << ": the test wants a bound";
  EXPECT_GT(w.lower, 0.0);
  EXPECT_LT(w.force_scale, 1.0);
  EXPECT_LT(w.lower, w.nominal.lower);
  std::mt19937_64 rng(11);
  for (int k = 0; k < kStaticsPerturbations; ++k) {
    const Grasp p = RandomPerturbation(g, w.conventions, r, theta, rng, k % 2 == 0);
    const EpsilonResult q = ComputeEpsilon(p, space);
    ASSERT_EQ(q.status, EpsilonStatus::kForceClosure) << "perturbation " << k;
    ASSERT_LE(w.lower, q.upper) << "perturbation " << k;
  }
  EXPECT_LE(w.upper, w.nominal.upper);
}

TEST(WorstCaseStatics, NeverAbovePerturbedGraspsF) {
  ExpectStaticsBoundHolds(FingerGrasp(0.05, 0.8), WrenchSpace::kF, 0.002, 0.05);
}

TEST(WorstCaseStatics, NeverAbovePerturbedGraspsSWithIndependentJoints) {
  ExpectStaticsBoundHolds(FingerGrasp(0.05, 0.8), WrenchSpace::kS, 0.002, 0.05);
}

TEST(WorstCaseStatics, ZeroUncertaintyIsTheNominalBound) {
  const Grasp g = FingerGrasp(0.05, 0.8);
  for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU}) {
    const WorstCaseResult w = ComputeWorstCaseEpsilon(g, space, Uniform(3, 0.0, 0.0));
    EXPECT_EQ(w.status, WorstCaseStatus::kCertified) << ToString(space);
    EXPECT_EQ(w.support_shift, 0.0);
    EXPECT_NEAR(w.force_scale, 1.0, 1e-11);
    EXPECT_NEAR(w.lower, w.nominal.lower, 1e-10 * w.nominal.lower);
  }
}

TEST(WorstCaseStatics, ForceScaleMatchesTheHandComputation) {
  // θ = 0, uniform r: E_k = B·√(1 + μ²)·‖J_ω,k‖·r with ‖J_ω,k‖ = 1 (a unit joint axis), so
  // σ = τ̄ / (τ̄ + B √(1 + μ²) r) with B the largest block's certified Σ f_n (each finger is one block).
  const double mu = 0.8, r = 0.001;
  const Grasp g = FingerGrasp(0.05, mu);
  const WrenchSpaceModel model = BuildWrenchSpace(g, WrenchSpace::kF);
  ASSERT_TRUE(model.statics);
  double b = 0.0;
  for (const StaticsBlock& block : model.statics->blocks) b = std::max(b, block.coefficient_bound);
  EXPECT_GT(b, 0.0);
  EXPECT_LE(b, 3 * kCap + 1e-9);
  const double sigma = kTorqueLimit / (kTorqueLimit + b * std::sqrt(1.0 + mu * mu) * r);
  const StaticsShift shift = StaticsSupportShift(model, g.contacts, *g.statics, Uniform(3, r, 0.0));
  EXPECT_TRUE(shift.certifiable);
  EXPECT_NEAR(shift.scale, sigma, 1e-11);
  EXPECT_LE(shift.scale, sigma);
  // Monotone: a larger radius scales down more.
  EXPECT_LT(StaticsSupportShift(model, g.contacts, *g.statics, Uniform(3, 2 * r, 0.0)).scale, shift.scale);
}

TEST(WorstCaseStatics, ATransmissionIsNotCertifiableInSAndUButFIsCovered) {
  Grasp g = FingerGrasp(0.05, 0.8);
  // Finger 0's two joints driven by one tendon (τ = r e): balance rows τ ∈ range(T).
  g.statics->transmission = Eigen::MatrixXd::Zero(6, 1);
  g.statics->transmission(0, 0) = 0.02;
  g.statics->transmission(1, 0) = 0.01;
  g.statics->effort_lower = Eigen::VectorXd::Constant(1, -40.0);
  g.statics->effort_upper = Eigen::VectorXd::Constant(1, 40.0);
  g.statics->structure = Eigen::MatrixXd::Zero(6, 4);
  for (int k = 0; k < 4; ++k) g.statics->structure(2 + k, k) = 1.0;  // the other fingers' joints: held
  WorstCaseOptions o;
  o.icr = true;
  o.samples = 4;
  for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kU}) {
    const WorstCaseResult w = ComputeWorstCaseEpsilon(g, space, Uniform(3, 0.001, 0.02), o);
    if (w.nominal.status != EpsilonStatus::kForceClosure) continue;  // a degenerate finger: nothing to certify
    EXPECT_TRUE(w.status == WorstCaseStatus::kNotCertifiable || w.status == WorstCaseStatus::kNotRobust)
        << ToString(w.status);
    EXPECT_EQ(w.lower, 0.0);
    EXPECT_EQ(*w.icr_radius, 0.0);
  }
  const WorstCaseResult f = ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, 0.02), o);
  EXPECT_EQ(f.status, WorstCaseStatus::kCertified) << ToString(f.status);
  EXPECT_GT(*f.icr_radius, 0.001);
  EXPECT_STREQ(ToString(WorstCaseStatus::kNotCertifiable), "not_certifiable");
}

TEST(WorstCaseStatics, MissingAngularJacobiansNameTheField) {
  Grasp g = FingerGrasp(0.05, 0.8);
  g.statics->angular_jacobians.clear();
  try {
    ComputeWorstCaseEpsilon(g, WrenchSpace::kF, Uniform(3, 0.001, 0.0));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hand_angular_jacobian"), std::string::npos) << e.what();
  }
  g.statics->angular_jacobians.assign(3, Eigen::MatrixXd::Zero(3, 5));
  try {
    g.statics->Validate(3);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("statics.angular_jacobians[0]: expected 3 x 6"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace graspq::quality
