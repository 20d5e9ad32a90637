// Worst-case Q_ε under force_limits statics (uncertainty.h, docs/measures.md "Uncertainty under statics"):
// σ·(L − Δ) is never above the Q of a perturbed grasp whose Jacobians move with its points (J − [Δp]× J_ω),
// r = θ = 0 gives σ = 1 and the nominal bound, σ matches a hand computation (joint limits; a linkage's
// effort limit), a square transmission is certified in S and U, and a non-square transmission or a one-sided
// stop is reported as not certifiable.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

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
  ASSERT_EQ(w.status, WorstCaseStatus::kCertified) << ToString(w.status) << ": the test wants a bound (L " << w.nominal.lower << ", shift "
                                                << w.support_shift << ", scale " << w.force_scale << ")";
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

constexpr double kTendonEffort = 10.0;  // N

/// FingerGrasp with finger 0's two joints a rigid linkage (Lemma 8): a tendon with moment arms (0.02, 0.01) m
/// and ±10 N, and a two-sided structure column (−0.01, 0.02) carrying the torques orthogonal to it; the
/// other fingers' four joints are driven one by one (unit columns of T, ±τ̄). [T N] is square and
/// invertible: e = 40 τ0 + 20 τ1, s = −20 τ0 + 40 τ1.
Grasp LinkageGrasp() {
  Grasp g = FingerGrasp(0.05, 0.8);
  HandStatics& s = *g.statics;
  s.transmission = Eigen::MatrixXd::Zero(6, 5);
  s.transmission(0, 0) = 0.02;
  s.transmission(1, 0) = 0.01;
  for (int k = 0; k < 4; ++k) s.transmission(2 + k, 1 + k) = 1.0;
  s.effort_upper = Eigen::VectorXd::Constant(5, kTorqueLimit);
  s.effort_upper[0] = kTendonEffort;
  s.effort_lower = -s.effort_upper;
  s.structure = Eigen::MatrixXd::Zero(6, 1);
  s.structure(0, 0) = -0.01;
  s.structure(1, 0) = 0.02;
  return g;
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

TEST(WorstCaseStatics, ANonSquareTransmissionIsNotCertifiableInSAndUButFIsCovered) {
  Grasp g = FingerGrasp(0.05, 0.8);
  // Finger 0's two joints driven by one tendon (τ = r e), the other fingers' joints held: [T N] is 6 x 5, so the
  // balance rows include the equality τ ∈ range[T N] (Lemma 8 does not apply).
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

TEST(WorstCaseStatics, NeverAbovePerturbedGraspsWithASquareLinkageInSAndU) {
  // The linkage's GWS is smaller than the independent joints' (its tendon's 10 N binds): at 2 mm / 0.05 rad
  // its bound is vacuous, so smaller sets; GWS_S (one contact at a time) smaller still.
  ExpectStaticsBoundHolds(LinkageGrasp(), WrenchSpace::kU, 0.0005, 0.01);
  ExpectStaticsBoundHolds(LinkageGrasp(), WrenchSpace::kS, 0.0001, 0.002);
}

TEST(WorstCaseStatics, ForceScaleOfALinkageIsItsEffortRatio) {
  // θ = 0, uniform r: every joint's torque shift is E = B_b √(1 + μ²) r (unit axes). For finger 0 the
  // tendon's effort moves by |40| E + |20| E = 60 E, so σ_0 = min(τ̄/(τ̄ + E), ē/(ē + 60 E)) (the effort
  // ratio binds: 10/(10 + 60 E) < 0.5/(0.5 + E)); the other fingers' efforts are their joint limits.
  const double mu = 0.8, r = 0.001;
  const Grasp g = LinkageGrasp();
  const WrenchSpaceModel model = BuildWrenchSpace(g, WrenchSpace::kU);
  ASSERT_TRUE(model.statics);
  double sigma = 1.0;
  for (const StaticsBlock& block : model.statics->blocks) {
    const double e = block.coefficient_bound * std::sqrt(1.0 + mu * mu) * r;
    sigma = std::min(sigma, kTorqueLimit / (kTorqueLimit + e));
    if (block.contacts == std::vector<int>{0}) sigma = std::min(sigma, kTendonEffort / (kTendonEffort + 60.0 * e));
  }
  const StaticsShift shift = StaticsSupportShift(model, g.contacts, *g.statics, Uniform(3, r, 0.0));
  ASSERT_TRUE(shift.certifiable);
  EXPECT_NEAR(shift.scale, sigma, 1e-8 * sigma);  // |M⁻¹| is rounded up by 1e-9 relative
  EXPECT_LE(shift.scale, sigma);
  // The joint-limit ratio alone would be larger: the effort row is what binds.
  double joints_only = 1.0;
  for (const StaticsBlock& block : model.statics->blocks)
    joints_only = std::min(joints_only, kTorqueLimit / (kTorqueLimit + block.coefficient_bound * std::sqrt(1.0 + mu * mu) * r));
  EXPECT_LT(shift.scale, joints_only);
}

TEST(WorstCaseStatics, AOneSidedStopIsNotCertifiable) {
  // The linkage's structure column as a joint stop (s ≥ 0): a moved contact can push s across 0, and no
  // scaling brings it back (Lemma 8 (ii)). The flag does not depend on the nominal Q (here the stop costs
  // finger 0 its pull in one direction and the nominal is not force closure in S or U).
  Grasp stop = LinkageGrasp();
  stop.statics->structure_lower = Eigen::VectorXd::Zero(1);
  stop.statics->structure_upper = Eigen::VectorXd::Constant(1, std::numeric_limits<double>::infinity());
  const Grasp two_sided = LinkageGrasp();
  for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kU}) {
    const WrenchSpaceModel model = BuildWrenchSpace(stop, space);
    EXPECT_FALSE(StaticsSupportShift(model, stop.contacts, *stop.statics, Uniform(3, 0.001, 0.02)).certifiable)
        << ToString(space);
    EXPECT_TRUE(StaticsSupportShift(model, stop.contacts, *stop.statics, Uniform(3, 0.0, 0.0)).certifiable)
        << ToString(space) << ": nothing moves";
    EXPECT_TRUE(StaticsSupportShift(BuildWrenchSpace(two_sided, space), two_sided.contacts, *two_sided.statics,
                                    Uniform(3, 0.001, 0.02)).certifiable)
        << ToString(space) << ": the two-sided linkage";
    EXPECT_EQ(ComputeWorstCaseEpsilon(stop, space, Uniform(3, 0.001, 0.02)).status, WorstCaseStatus::kNotForceClosure);
  }
  // F has no balance rows: covered with the stop too.
  EXPECT_TRUE(StaticsSupportShift(BuildWrenchSpace(stop, WrenchSpace::kF), stop.contacts, *stop.statics,
                                  Uniform(3, 0.001, 0.02)).certifiable);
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
