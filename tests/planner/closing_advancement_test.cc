// Conservative advancement (ClosingMethod::kConservativeAdvancement) against independent references:
// its displacement bounds against brute-force forward kinematics, the lazy distance bounds against FCL's
// exact distances and the object's own signed distance, and its closings against the fixed-step closing
// on seeded pre-grasps of every bundled hand on every bundled object (same contacts within the stated
// tolerances), plus the thin-plate case where fixed steps tunnel and conservative advancement does not.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/closing.h"
#include "graspq/planner/planner.h"
#include "link_motion_bound.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

using testing::BundledHand;

const std::vector<std::string> kHands = {"adaptive_gripper_3f", "anthropomorphic20", "barrett_like",
                                         "parallel_jaw",        "softhand_like",     "gripper_2f"};
const std::vector<std::string> kObjects = {"mug.obj",     "banana.obj",   "bottle.obj",
                                           "box_60x40x80mm.obj", "capsule_r20mm_l80mm.obj",
                                           "cylinder_r30mm_h100mm.obj", "sphere_r40mm.obj",
                                           "torus_R40mm_r12mm.obj"};

kinematics::HandModel Hand(const std::string& name) {
  if (name == "gripper_2f") {
    return kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) +
                                "/hands/graspq_gripper_2f_description/urdf/gripper_2f.urdf");
  }
  return BundledHand(name);
}

objects::ObjectModel Object(const std::string& file) {
  return objects::LoadObject(std::string(GRASPQ_DATA_DIR) + "/objects/" + file);
}

TEST(MotionBound, SafeStepSolvesTheQuadratic) {
  const internal::MotionBound b{0.003, 0.0004};
  const double s = b.SafeStep(0.01);
  EXPECT_NEAR(b(s), 0.01, 1e-15);
  EXPECT_NEAR(internal::MotionBound({0.002, 0}).SafeStep(0.01), 5.0, 1e-12);
  EXPECT_TRUE(std::isinf(internal::MotionBound{}.SafeStep(0.01)));
  EXPECT_EQ(b.SafeStep(-1.0), 0.0);
}

// Brute force: every probe point of every link, along the straight joint path sampled finely,
// never moves farther from its start than D(s) (relative to the palm, and relative to another link as the
// wrist-compliance anchor: the hand then moves so that the anchor stays in place).
TEST(LinkMotionBounds, BoundEveryProbeDisplacementAlongThePath) {
  std::mt19937_64 rng(17);
  for (const std::string& name : kHands) {
    const kinematics::HandModel hand = Hand(name);
    const objects::ObjectModel box = objects::MakeBox({0.05, 0.05, 0.05});
    const CollisionScene scene(hand, box, Eigen::Isometry3d::Identity(), {});
    const internal::LinkMotionBounds motion(hand, scene);
    const Eigen::VectorXd lo = kinematics::LowerLimits(hand), hi = kinematics::UpperLimits(hand);
    std::uniform_real_distribution<double> u(0, 1), v(-1, 1);
    double worst_ratio = 0;
    for (int trial = 0; trial < 6; ++trial) {
      Eigen::VectorXd q(hand.nq()), dq(hand.nq());
      for (int k = 0; k < hand.nq(); ++k) {
        const double a = std::isfinite(lo[k]) ? lo[k] : -M_PI, b = std::isfinite(hi[k]) ? hi[k] : M_PI;
        q[k] = a + (b - a) * u(rng);
        dq[k] = 0.05 * (b - a) * v(rng);
      }
      double s = 3.0;  // no joint limit crossed (the closing plans its steps to the first limit)
      for (int k = 0; k < hand.nq(); ++k) {
        if (dq[k] > 0 && std::isfinite(hi[k])) s = std::min(s, 0.999 * (hi[k] - q[k]) / dq[k]);
        if (dq[k] < 0 && std::isfinite(lo[k])) s = std::min(s, 0.999 * (lo[k] - q[k]) / dq[k]);
      }
      const int ref = trial % 2 == 0 ? 0 : static_cast<int>(hand.links.size()) - 1;
      const kinematics::LinkPoses X0 = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), q);
      for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
        if (!scene.HasGeometry(l) || l == ref) continue;
        const internal::MotionBound b = motion.Bound(ref, l, X0, dq);
        for (int i = 1; i <= 60; ++i) {
          const double sigma = s * i / 60;
          const Eigen::VectorXd qs = q + sigma * dq;
          kinematics::LinkPoses X = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), qs);
          // Relative to ref: the hand moved so that ref is where it was.
          const Eigen::Isometry3d fix = X0[static_cast<std::size_t>(ref)] * X[static_cast<std::size_t>(ref)].inverse();
          double moved = 0;
          for (const Eigen::Vector3d& p : scene.Probes(l)) {
            moved = std::max(moved, (fix * X[static_cast<std::size_t>(l)] * p - X0[static_cast<std::size_t>(l)] * p).norm());
          }
          ASSERT_LE(moved, b(sigma) + 1e-12) << name << " link " << hand.links[l].name << " ref " << ref << " σ " << sigma;
          if (b(sigma) > 0) worst_ratio = std::max(worst_ratio, moved / b(sigma));
        }
      }
    }
    RecordProperty(name + "_tightness", std::to_string(worst_ratio));
    EXPECT_GT(worst_ratio, 0.2) << name << ": the bound is valid but far from tight";
  }
}

// The lazy bounds are below the distance of the link's probe points (the object's own signed distance),
// close to FCL's distance when below `enough`; the half-space bound is exact (lowest probe point as a
// reference); link pairs are below their probe distance.
TEST(CollisionScene, LazyDistanceBoundsAreLowerBoundsAndExactBelowEnough) {
  const kinematics::HandModel hand = BundledHand("barrett_like");
  const objects::ObjectModel mug = Object("mug.obj");
  const PlanningScene ps = ObjectOnTable(mug, 0.0);
  const CollisionScene scene(hand, mug, ps.X_WO, ps.obstacles);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  int exact = 0, cheap = 0;
  for (int trial = 0; trial < 12; ++trial) {
    Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
    X_WH.linear() = Eigen::AngleAxisd(M_PI * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()).toRotationMatrix();
    X_WH.translation() = ps.X_WO.translation() + Eigen::Vector3d(0.12 * u(rng), 0.12 * u(rng), 0.08 + 0.06 * u(rng));
    const auto X = kinematics::ForwardKinematics(hand, X_WH, hand.open_posture);
    const Eigen::Isometry3d X_OW = ps.X_WO.inverse();
    for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
      if (!scene.HasGeometry(l)) continue;
      const double d = scene.ObjectProximity(l, X[l]).distance;
      for (double enough : {0.0, 0.005, 0.05, static_cast<double>(INFINITY)}) {
        const double b = scene.ObjectDistanceBound(l, X[l], enough);
        if (b < enough) {
          // FCL's two GJK solvers (ObjectProximity: libccd; the bounds: FCL's own, see collision.cc)
          // disagree by up to ~0.3 mm on the mug's mesh: the independent check is the one below.
          EXPECT_NEAR(b, d, 5e-4);
          ++exact;
        } else {
          ++cheap;
        }
      }
      // The object's own signed distance at the probe points bounds the distance from above.
      double probe = INFINITY;
      for (const auto& p : scene.Probes(l)) probe = std::min(probe, std::max(0.0, mug.SignedDistance(X_OW * (X[l] * p))));
      EXPECT_LE(scene.ObjectDistanceBound(l, X[l], INFINITY), probe + 1e-9);
      double lowest = INFINITY;
      for (const auto& p : scene.Probes(l)) lowest = std::min(lowest, (X[l] * p).z());
      const double table = scene.ObstacleDistanceBound(l, X[l], INFINITY);
      EXPECT_LE(table, std::max(0.0, lowest) + 1e-12);
      EXPECT_GE(table, std::max(0.0, lowest) - 2e-3);  // probes are ≤ 3 mm apart on the surfaces
      for (int m = l + 1; m < static_cast<int>(hand.links.size()); ++m) {
        if (!scene.HasGeometry(m)) continue;
        const double lb = scene.LinksDistanceBound(l, X[l], m, X[m], INFINITY);
        double pd = INFINITY;
        for (const auto& p : scene.Probes(l)) {
          for (const auto& r : scene.Probes(m)) pd = std::min(pd, (X[l] * p - X[m] * r).norm());
        }
        if (!scene.LinksCollide(l, X[l], m, X[m])) {
          EXPECT_LE(lb, pd + 1e-9) << hand.links[l].name << " " << hand.links[m].name;
        }
      }
    }
  }
  EXPECT_GT(exact, 0);
  EXPECT_GT(cheap, 0);
}

/// A seeded pre-grasp of the planner's sampler, moved back along the approach axis until the open hand is
/// free of the object (as the planner's retreat does).
struct PreGrasp {
  Eigen::Isometry3d X_WH;
  Eigen::VectorXd q;
};
PreGrasp Draw(const PlanningContext& ctx, const kinematics::HandModel& hand, std::uint64_t i) {
  const GraspSample s = ctx.Sample(i);
  PreGrasp g{s.X_WH, ctx.preshape().JointValues(s.activation)};
  const auto Xh = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), g.q);
  const Eigen::Vector3d a_W = s.X_WH.linear() * ctx.approach_frame().a_H;
  for (double t = 0; t <= ctx.reach() + 1e-12; t += 0.005) {
    Eigen::Isometry3d X = s.X_WH;
    X.translation() -= t * a_W;
    bool hit = false;
    for (int l = 0; l < static_cast<int>(Xh.size()) && !hit; ++l) {
      hit = ctx.collision().HasGeometry(l) && ctx.collision().CollidesWithObject(l, X * Xh[l]);
    }
    if (!hit) {
      g.X_WH = X;
      break;
    }
  }
  return g;
}

/// How two closings of the same pre-grasp compare.
struct Agreement {
  bool same_status = true, same_links = true, same_points = true, q_within = true;
  double dq = 0;  // largest joint difference, in units of the resolution of that coordinate
};
Agreement Compare(const kinematics::HandModel& hand, const ClosingResult& a, const ClosingResult& b,
                  const ClosingOptions& o) {
  Agreement g;
  g.same_status = a.status == b.status;
  for (int k = 0; k < hand.nq(); ++k) {
    const bool prismatic = hand.joints[hand.q_joints[k]].type == kinematics::JointType::kPrismatic;
    const double resolution = (prismatic ? o.linear_step : o.step) / std::pow(2.0, o.bisection_iterations);
    g.dq = std::max(g.dq, std::abs(a.q[k] - b.q[k]) / resolution);
  }
  g.q_within = g.dq <= 1.0 + 1e-9;
  std::set<int> la, lb;
  for (const auto& c : a.contacts) la.insert(c.link);
  for (const auto& c : b.contacts) lb.insert(c.link);
  g.same_links = la == lb;
  auto covered = [&](const ClosingResult& x, const ClosingResult& y) {
    for (const auto& c : x.contacts) {
      bool found = false;
      for (const auto& d : y.contacts) found = found || (d.link == c.link && (d.p_W - c.p_W).norm() <= o.contact_tolerance);
      if (!found) return false;
    }
    return true;
  };
  g.same_points = covered(a, b) && covered(b, a);
  return g;
}

#ifdef GRASPQ_TEST_SANITIZED
constexpr int kSamplesPerCase = 2;
#else
constexpr int kSamplesPerCase = 6;
#endif

// Every bundled hand on every bundled object, seeded pre-grasps of the planner's sampler: the two methods
// give the same contact links, contact points within contact_tolerance and joint values within one
// resolution step (step/2^bisection_iterations: 1.6e-4 rad, 7.8e-6 m) in nearly every case; the cases that
// differ are counted by reason and bounded here (docs/planner.md, "Closing speed").
TEST(ConservativeAdvancement, AgreesWithTheFixedStepClosingOnEveryBundledHandAndObject) {
  int cases = 0, closed = 0, status = 0, links = 0, points = 0, joints = 0;
  double worst_dq = 0;
  long long calls_fixed = 0, calls_ca = 0;
  FclQueryCounts fcl_fixed, fcl_ca;
  long long steps_fixed = 0, steps_ca = 0;
  for (const std::string& h : kHands) {
    const kinematics::HandModel hand = Hand(h);
    for (const std::string& file : kObjects) {
      const objects::ObjectModel object = Object(file);
      const PlanningScene scene = ObjectOnTable(object, 0.0);
      PlannerOptions po;
      po.seed = 3;
      const PlanningContext ctx(hand, object, scene, po);
      for (int i = 0; i < kSamplesPerCase; ++i) {
        const PreGrasp g = Draw(ctx, hand, static_cast<std::uint64_t>(i));
        ClosingOptions fixed, ca;
        fixed.method = ClosingMethod::kFixedStep;
        ca.method = ClosingMethod::kConservativeAdvancement;
        const ClosingResult a = CloseHand(hand, object, ctx.collision(), g.X_WH, g.q, fixed);
        const ClosingResult b = CloseHand(hand, object, ctx.collision(), g.X_WH, g.q, ca);
        calls_fixed += a.stats.fcl.collide + a.stats.fcl.distance;
        calls_ca += b.stats.fcl.collide + b.stats.fcl.distance;
        fcl_fixed += a.stats.fcl;
        fcl_ca += b.stats.fcl;
        steps_fixed += a.stats.steps;
        steps_ca += b.stats.steps;
        ++cases;
        if (a.status != ClosingStatus::kClosed && a.status != ClosingStatus::kStepLimit) {
          EXPECT_EQ(a.status, b.status) << h << " " << file << " " << i;
          continue;
        }
        ++closed;
        const Agreement r = Compare(hand, a, b, fixed);
        status += !r.same_status;
        links += !r.same_links;
        points += r.same_links && !r.same_points;
        joints += !r.q_within;
        worst_dq = std::max(worst_dq, r.dq);
        if (!r.same_links || !r.q_within) {
          std::printf("differs: %s %s sample %d: links %s, dq %.1f resolutions\n", h.c_str(), file.c_str(), i,
                      r.same_links ? "same" : "differ", r.dq);
        }
        // Both never penetrate (independent check with the object's signed distance).
        const auto pen = testing::MeasurePenetration(hand, object, ctx.collision(), b.X_WH, b.q, 0.0);
        EXPECT_LT(pen.object, 5e-4) << h << " " << file << " " << i;
        EXPECT_LT(pen.table, 1e-6) << h << " " << file << " " << i;
      }
    }
  }
  std::printf("closings %d (closed %d): status differs %d, links %d, points %d, joints beyond 1 resolution %d; "
              "worst joint difference %.1f resolutions; FCL calls fixed %lld, conservative %lld\n",
              cases, closed, status, links, points, joints, worst_dq, calls_fixed, calls_ca);
  std::printf("fixed: collide %lld distance %lld steps %lld; conservative: collide %lld distance %lld steps %lld\n",
              fcl_fixed.collide, fcl_fixed.distance, steps_fixed, fcl_ca.collide, fcl_ca.distance, steps_ca);
  RecordProperty("closed", closed);
  RecordProperty("links_differ", links);
  RecordProperty("joints_differ", joints);
  EXPECT_GT(closed, cases / 5);
  EXPECT_EQ(status, 0);
  EXPECT_LE(links, closed / 10);
  EXPECT_LE(points, closed / 10);
  EXPECT_LE(joints, closed / 5);
  EXPECT_LT(calls_ca, calls_fixed);
}

// A 2 × 2 mm rod, 20 cm long, lies across the sweep of the 3-finger gripper's fingers. With 0.6 rad steps
// the fingers move several cm per step and the fixed-step closing jumps over the rod for some placements
// (free at every step end); with the same step, conservative advancement with certify_near_contact never
// does. Reference: the fixed-step closing with 0.002 rad steps (≤ 0.3 mm per step at the fingertips).
TEST(ConservativeAdvancement, DoesNotTunnelThroughAThinRodWhereFixedStepsDo) {
  const kinematics::HandModel hand = BundledHand("adaptive_gripper_3f");
  ClosingOptions coarse, ca, fine;
  coarse.method = fine.method = ClosingMethod::kFixedStep;
  ca.method = ClosingMethod::kConservativeAdvancement;
  ca.certify_near_contact = true;
  coarse.step = ca.step = 0.6;
  fine.step = 0.002;
  fine.max_steps = 5000;
  for (ClosingOptions* o : {&coarse, &ca, &fine}) {
    o->wrist_compliance = false;
    o->self_collision = false;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // approach −z
  X.translation() = Eigen::Vector3d(0, 0, 0.16);
  int touched = 0, coarse_missed = 0, ca_missed = 0;
  for (int axis = 0; axis < 2; ++axis) {
    Eigen::Vector3d size(0.002, 0.002, 0.002);
    size[1 - axis] = 0.2;  // a rod along y (axis 0: placed along x) or along x (axis 1: placed along y)
    const objects::ObjectModel rod = objects::MakeBox(size);
    for (int i = -6; i <= 6; ++i) {
      for (int k = 0; k < 5; ++k) {
        Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
        X_WO.translation() = Eigen::Vector3d(0, 0, 0.06 + 0.02 * k);
        X_WO.translation()[axis] = 0.01 * i;
        const CollisionScene scene(hand, rod, X_WO, {});
        const ClosingResult ref = CloseHand(hand, rod, scene, X, hand.open_posture, fine);
        if (ref.status != ClosingStatus::kClosed || ref.object_links.empty()) continue;
        ++touched;
        const ClosingResult a = CloseHand(hand, rod, scene, X, hand.open_posture, coarse);
        const ClosingResult b = CloseHand(hand, rod, scene, X, hand.open_posture, ca);
        coarse_missed += a.object_links.empty();
        ca_missed += b.object_links.empty();
        EXPECT_FALSE(b.object_links.empty()) << "conservative advancement missed the rod at " << X_WO.translation().transpose();
      }
    }
  }
  std::printf("thin rod: the fine closing touches it in %d placements; 0.6 rad fixed steps miss %d, conservative "
              "advancement %d\n", touched, coarse_missed, ca_missed);
  EXPECT_GT(touched, 0);
  EXPECT_EQ(ca_missed, 0);
  EXPECT_GT(coarse_missed, 0) << "the fixed-step closing never tunnelled: the test does not test anything";
}

}  // namespace
}  // namespace graspq::planner
