// The quasi-static adaptive closing (AdaptiveClosing::kQuasiStatic) against an independent statics
// check: a finger is in static equilibrium when some contact forces inside the Coulomb cones (16-edge
// inscribed linear cones of μ, at the contacts ExtractContacts reports) and one-sided reactions of the
// joints at a stop balance its tendon, Σ J_iᵀ f_i + τ_stop = r t with t = 1 (a non-negative least-squares
// fit, planner/src/least_distance.h, itself tested against brute force).
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/kinematics/actuation.h"
#include "graspq/kinematics/jacobian.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/planner.h"
#include "graspq/planner/scoring.h"
#include "graspq/quality/epsilon.h"
#include "least_distance.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

using testing::BundledHand;
using testing::MeasurePenetration;

/// Relative residual ‖Eλ − r‖/‖r‖ of the best balance of actuator `a`'s pull, or −1 if no contact is
/// on a link its joints move.
double EquilibriumResidual(const kinematics::HandModel& hand, const ClosingResult& r, int a, double mu) {
  const kinematics::Actuator& act = hand.actuators[static_cast<std::size_t>(a)];
  std::vector<int> joints;
  for (int k = 0; k < hand.nq(); ++k) {
    if (act.ratios[k] != 0) joints.push_back(k);
  }
  kinematics::LinkPoses X;
  kinematics::ForwardKinematics(hand, r.X_WH, r.q, &X);
  std::vector<Eigen::VectorXd> cols;
  for (const HandContact& c : r.contacts) {
    const std::vector<bool> moves = kinematics::CoordinatesMovingLink(hand, c.link);
    bool mine = false;
    for (int k : joints) mine = mine || moves[static_cast<std::size_t>(k)];
    if (!mine) continue;
    const Eigen::Matrix3Xd J = kinematics::PointJacobian(hand, X, c.link, c.p_W);
    const Eigen::Vector3d u = c.n_W.unitOrthogonal(), v = c.n_W.cross(u);
    for (int e = 0; e < 16; ++e) {
      const double th = 2 * M_PI * e / 16;
      const Eigen::VectorXd tau = J.transpose() * (c.n_W + mu * (std::cos(th) * u + std::sin(th) * v));
      Eigen::VectorXd col(static_cast<Eigen::Index>(joints.size()));
      for (std::size_t j = 0; j < joints.size(); ++j) col[static_cast<Eigen::Index>(j)] = tau[joints[j]];
      cols.push_back(col);
    }
  }
  if (cols.empty()) return -1;
  for (std::size_t j = 0; j < joints.size(); ++j) {  // stops take torque pushing the joint beyond its limit
    const kinematics::Joint& jt = hand.joints[static_cast<std::size_t>(hand.q_joints[static_cast<std::size_t>(joints[j])])];
    Eigen::VectorXd col = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(joints.size()));
    const double q = r.q[joints[j]];
    if (q >= jt.upper - 1e-6) col[static_cast<Eigen::Index>(j)] = 1, cols.push_back(col);
    if (q <= jt.lower + 1e-6) col[static_cast<Eigen::Index>(j)] = -1, cols.push_back(col);
  }
  Eigen::MatrixXd E(static_cast<Eigen::Index>(joints.size()), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t c = 0; c < cols.size(); ++c) E.col(static_cast<Eigen::Index>(c)) = cols[c];
  Eigen::VectorXd pull(static_cast<Eigen::Index>(joints.size()));
  for (std::size_t j = 0; j < joints.size(); ++j) pull[static_cast<Eigen::Index>(j)] = act.ratios[joints[j]];
  const Eigen::VectorXd lambda = internal::NonNegativeLeastSquares(E, pull);
  return (E * lambda - pull).norm() / pull.norm();
}

TEST(QuasiStaticClosing, OptionsNamesAndBadValues) {
  EXPECT_EQ(ParseAdaptiveClosing("quasi_static"), AdaptiveClosing::kQuasiStatic);
  EXPECT_STREQ(AdaptiveClosingName(ParseAdaptiveClosing("block_link")), "block_link");
  try {
    ParseAdaptiveClosing("sliding");
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"sliding\""), std::string::npos) << e.what();
  }
  ClosingOptions o;
  o.friction = -0.1;
  EXPECT_THROW(o.Validate(), InputError);
  o = {};
  o.settle_fraction = 1.5;
  EXPECT_THROW(o.Validate(), InputError);
  PlannerOptions p;
  p.scoring.friction = 0.8;
  EXPECT_NEAR(ClosingOptionsFor(p).friction, 0.8 * std::cos(M_PI / 8), 1e-15);  // the inscribed 8-edge cone
}

TEST(QuasiStaticClosing, WrapsTheCentredSphereWithEveryFingerInEquilibrium) {
  const testing::GripperOverSphere f;
  const auto& [hand, sphere, scene, collision] = f;
  ClosingOptions o;
  o.adaptive = AdaptiveClosing::kQuasiStatic;
  const ClosingResult r = CloseHand(hand, sphere, collision, f.TopDown(), hand.open_posture, o);
  testing::ExpectThreeFingerWrapWithoutPenetration(f, r);
  EXPECT_GT(r.stats.sliding_steps, 0);
  for (int a = 0; a < hand.na(); ++a) {
    const auto& act = hand.actuators[static_cast<std::size_t>(a)];
    if (!act.adaptive || act.closing_sign == 0) continue;
    const double res = EquilibriumResidual(hand, r, a, o.friction);
    EXPECT_GE(res, 0.0) << act.name << " does not touch";
    EXPECT_LT(res, 1e-3) << act.name;
  }
}

// The same grasp scored under force_limits statics: with the first-touch closing the fingers are not in
// equilibrium and the tendon-driven wrench space is degenerate (Q_U = 0); after the quasi-static closing
// Q_U is positive and close to Q_F (measured: 12.52 N vs 12.52 N; block_link: Q_U 0, Q_F 14.08 N).
TEST(QuasiStaticClosing, MakesTheStaticsWrenchSpaceOfTheSphereGraspForceClosure) {
  const testing::GripperOverSphere f;
  const auto& [hand, sphere, scene, collision] = f;
  PlannerOptions po;
  po.scoring.force_limits = quality::ForceLimitModel::kStatics;
  const PlanningContext ctx(hand, sphere, scene, po);
  for (double dy : {0.0, 0.005}) {
    const Eigen::Isometry3d X = f.TopDown(dy);
    std::map<AdaptiveClosing, quality::EpsilonResult> qu;
    for (AdaptiveClosing mode : {AdaptiveClosing::kBlockLink, AdaptiveClosing::kQuasiStatic}) {
      ClosingOptions o = ClosingOptionsFor(po);
      o.adaptive = mode;
      const ClosingResult r = CloseHand(hand, sphere, collision, X, hand.open_posture, o);
      ASSERT_FALSE(r.contacts.empty());
      std::vector<int> blocked = r.obstacle_links;
      blocked.insert(blocked.end(), r.self_blocked_links.begin(), r.self_blocked_links.end());
      const GraspModel m = BuildGraspModel(hand, sphere, scene.X_WO, r.X_WH, r.q, r.contacts, ctx.preshape(),
                                           po.scoring, blocked);
      qu[mode] = quality::ComputeEpsilon(m.grasp, quality::WrenchSpace::kU);
      if (mode == AdaptiveClosing::kQuasiStatic) {
        const quality::EpsilonResult qf = quality::ComputeEpsilon(m.grasp, quality::WrenchSpace::kF);
        ASSERT_EQ(qf.status, quality::EpsilonStatus::kForceClosure);
        EXPECT_LE(qu[mode].value, qf.value * (1 + 1e-6));  // U ⊆ F
        EXPECT_GT(qu[mode].value, 0.5 * qf.value) << "dy " << dy;
      }
    }
    EXPECT_NE(qu[AdaptiveClosing::kBlockLink].status, quality::EpsilonStatus::kForceClosure) << "dy " << dy;
    EXPECT_EQ(qu[AdaptiveClosing::kQuasiStatic].status, quality::EpsilonStatus::kForceClosure) << "dy " << dy;
  }
}

// Over the planner's own seeded candidates on the bundled cylinder, the quasi-static closing leaves
// far more touching fingers in equilibrium than stopping each link at its first touch (measured on
// 1000 samples: 31 of 534 touching fingers with block_link, 100 of 314 with quasi_static).
TEST(QuasiStaticClosing, LeavesMoreTouchingFingersInEquilibriumThanBlockLink) {
  const kinematics::HandModel hand = BundledHand("adaptive_gripper_3f");
  objects::LoadOptions lo;
  lo.repair.check_self_intersections = false;
  const objects::ObjectModel cylinder =
      objects::LoadObject(std::string(GRASPQ_DATA_DIR) + "/objects/cylinder_r30mm_h100mm.obj", lo);
  const PlanningScene scene = ObjectOnTable(cylinder, 0.0);
  std::map<AdaptiveClosing, int> in_equilibrium, penetrating;
  const int samples = 300;
  for (AdaptiveClosing mode : {AdaptiveClosing::kBlockLink, AdaptiveClosing::kQuasiStatic}) {
    PlannerOptions options;
    options.max_samples = samples;
    options.seed = 1;
    options.threads = 1;
    options.closing.adaptive = mode;
    const PlanningContext ctx(hand, cylinder, scene, options);
    const CollisionScene collision(hand, cylinder, scene.X_WO, scene.obstacles);
    for (int i = 0; i < samples; ++i) {
      const CandidateEvaluation e = ctx.Evaluate(ctx.Sample(static_cast<std::uint64_t>(i)));
      if (e.closing.contacts.empty()) continue;
      for (int a = 0; a < hand.na(); ++a) {
        const auto& act = hand.actuators[static_cast<std::size_t>(a)];
        if (!act.adaptive || act.closing_sign == 0) continue;
        const double res = EquilibriumResidual(hand, e.closing, a, ClosingOptionsFor(options).friction);
        if (res >= 0 && res < 1e-3) ++in_equilibrium[mode];
      }
      if (MeasurePenetration(hand, cylinder, collision, e.closing.X_WH, e.closing.q, 0.0).object > 1e-4) {
        ++penetrating[mode];
      }
    }
  }
  EXPECT_GE(in_equilibrium[AdaptiveClosing::kQuasiStatic], 2 * in_equilibrium[AdaptiveClosing::kBlockLink])
      << "block_link " << in_equilibrium[AdaptiveClosing::kBlockLink] << ", quasi_static "
      << in_equilibrium[AdaptiveClosing::kQuasiStatic];
  EXPECT_GE(in_equilibrium[AdaptiveClosing::kQuasiStatic], 15);
  EXPECT_EQ(penetrating[AdaptiveClosing::kQuasiStatic], 0);
  EXPECT_EQ(penetrating[AdaptiveClosing::kBlockLink], 0);
}

}  // namespace
}  // namespace graspq::planner
