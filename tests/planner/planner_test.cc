// End-to-end planning runs on bundled hands and objects with small budgets.
#include "graspq/planner/planner.h"

#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "graspq/common/error.h"
#include "graspq/objects/primitives.h"
#include "graspq/planner/selection.h"
#include "graspq/quality/epsilon.h"
#include "planner_test_util.h"

namespace graspq::planner {
namespace {

using testing::BundledHand;
using testing::MeasurePenetration;

PlannerOptions SmallBudget(int samples, int grasps = 2) {
  PlannerOptions o;
  o.max_samples = samples;
  o.grasps = grasps;
  o.time_limit = 600;  // the sample budget decides (deterministic)
  o.threads = 2;
  o.refinement.nlopt.max_evaluations = 12;
  o.refinement.candidates = grasps;
  o.approach.max_iterations = 500;
  return o;
}

/// Checks every returned grasp: force closure, contacts on the surface, no penetration, re-evaluated
/// measures equal the reported ones.
void CheckGrasps(const kinematics::HandModel& hand, const objects::ObjectModel& object, const PlanningScene& scene,
                 const PlanResult& r, bool require_force_closure = true) {
  ASSERT_FALSE(r.grasps.empty()) << "no grasp; samples " << r.summary.samples;
  const CollisionScene collision(hand, object, scene.X_WO, scene.obstacles);
  const Eigen::Isometry3d X_OW = scene.X_WO.inverse();
  for (const PlannedGrasp& g : r.grasps) {
    SCOPED_TRACE("rank " + std::to_string(g.rank));
    if (require_force_closure) {
      EXPECT_TRUE(g.force_closure);
      EXPECT_GT(g.measures.q_u.value, 0.0);
    }
    EXPECT_GT(g.score, 0.0);
    ASSERT_FALSE(g.contacts.empty());
    ASSERT_EQ(g.contacts.size(), g.model.grasp.contacts.size());
    for (const HandContact& c : g.contacts) {
      EXPECT_LT(std::abs(object.SignedDistance(X_OW * c.p_W)), 1e-6) << "contact off the surface";
      EXPECT_NEAR(c.n_W.norm(), 1.0, 1e-9);
      // The normal is inward: stepping 1 mm against it leaves the object (also at edges and corners).
      EXPECT_GT(object.SignedDistance(X_OW * (c.p_W - 1e-3 * c.n_W)), 0.0);
    }
    const auto pen = MeasurePenetration(hand, object, collision, g.X_WH, g.q, 0.0);
    EXPECT_LT(pen.object, 5e-4);
    EXPECT_LT(pen.table, 5e-4);
    // Re-scoring the grasp values reproduces the measures exactly (same code, same inputs).
    const quality::EpsilonResult qu = quality::ComputeEpsilon(g.model.grasp, quality::WrenchSpace::kU);
    EXPECT_EQ(qu.value, g.measures.q_u.value);
    EXPECT_EQ(qu.status, g.measures.q_u.status);
    // A puts every contact in exactly one actuator group, so GWS_S ⊆ GWS_U ⊆ GWS_F and the certified
    // bounds are ordered: Q_S ≤ Q_U ≤ Q_F.
    ASSERT_TRUE(g.model.grasp.actuation.has_value());
    const Eigen::MatrixXd& A = *g.model.grasp.actuation;
    for (Eigen::Index j = 0; j < A.cols(); ++j) {
      EXPECT_EQ(A.col(j).sum(), 1.0) << "contact " << j << " is in " << A.col(j).sum() << " groups";
    }
    EXPECT_LE(g.measures.q_s.lower, g.measures.q_u.upper);
    EXPECT_LE(g.measures.q_u.lower, g.measures.q_f.upper);
  }
  // Distinct.
  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    for (std::size_t j = i + 1; j < r.grasps.size(); ++j) {
      EXPECT_GE(PoseDistance(r.grasps[i].sample.X_WH, r.grasps[j].sample.X_WH, 0.05), 0.02 - 1e-12);
    }
    if (i > 0) {
      EXPECT_GE(r.grasps[i - 1].score, r.grasps[i].score);
    }
  }
}

void ExpectSameGrasps(const PlanResult& a, const PlanResult& b) {
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  EXPECT_EQ(a.summary.samples, b.summary.samples);
  EXPECT_EQ(a.summary.rejections, b.summary.rejections);
  for (std::size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_EQ(a.grasps[i].candidate, b.grasps[i].candidate);
    EXPECT_EQ(a.grasps[i].score, b.grasps[i].score);
    EXPECT_EQ(a.grasps[i].X_WH.matrix(), b.grasps[i].X_WH.matrix());
    EXPECT_EQ(a.grasps[i].q, b.grasps[i].q);
    EXPECT_EQ(a.grasps[i].measures.q_u.value, b.grasps[i].measures.q_u.value);
    EXPECT_EQ(a.grasps[i].approach.status, b.grasps[i].approach.status);
  }
}

TEST(PlannerRun, ParallelJawOnBoxFindsForceClosureAndIsDeterministicAcrossThreadCounts) {
  const auto hand = BundledHand("parallel_jaw");
  const auto box = objects::MakeBox({0.06, 0.04, 0.08});
  const PlanningScene scene = ObjectOnTable(box, 0.0);
  PlannerOptions o = SmallBudget(400);
  const PlanResult r2 = PlanGrasps(hand, box, scene, o);
  CheckGrasps(hand, box, scene, r2);
  EXPECT_EQ(r2.summary.stop_reason, "sample_budget");
  EXPECT_EQ(r2.summary.samples, 400u);
  // Rejections and acceptances add up to the samples.
  std::uint64_t total = r2.summary.accepted;
  for (const auto& [k, v] : r2.summary.rejections) total += v;
  EXPECT_EQ(total, r2.summary.samples);
  // Parallel jaw contacts come in patches: several per jaw (two point contacts are never force closure).
  for (const auto& g : r2.grasps) EXPECT_GE(g.contacts.size(), 4u);
  // Objective qu accepts exactly the certified force-closure samples; the distinct ones are counted with the
  // returned grasps' criterion, in candidate order.
  EXPECT_EQ(r2.summary.force_closure, r2.summary.accepted);
  EXPECT_GE(r2.summary.distinct_force_closure, 2u);
  EXPECT_LE(r2.summary.distinct_force_closure, r2.summary.force_closure);
  EXPECT_GT(r2.summary.distinct_force_closure_per_second, 0.0);
  o.threads = 1;
  const PlanResult r1 = PlanGrasps(hand, box, scene, o);
  ExpectSameGrasps(r1, r2);
  EXPECT_EQ(r1.summary.force_closure, r2.summary.force_closure);
  EXPECT_EQ(r1.summary.distinct_force_closure, r2.summary.distinct_force_closure);
  // The two limits of the distinctness criterion: every sample distinct, or all one grasp. (Without the local
  // search, whose centres are the distinct best and so depend on the criterion.)
  o.local_search.ratio = 0.0;
  const std::uint64_t force_closure = PlanGrasps(hand, box, scene, o).summary.force_closure;
  o.distinct_distance = 1e-12;
  EXPECT_EQ(PlanGrasps(hand, box, scene, o).summary.distinct_force_closure, force_closure);
  o.distinct_distance = 10.0;
  EXPECT_EQ(PlanGrasps(hand, box, scene, o).summary.distinct_force_closure, 1u);
}

TEST(PlannerRun, ClearancePlacementYieldsAtLeastTheRetreatsDistinctForceClosureGrasps) {
  // Issue 17's yield, as counts on a fixed small case (not wall clock): the clearance placement (default)
  // against the retreat sampler, same seed and budget. The clearance sampler never hands the closing a
  // pre-shape in the object or the table, and is the same on 1 and 2 threads.
  const auto hand = BundledHand("anthropomorphic20");
  const auto mug = objects::MakeMug();
  const PlanningScene scene = ObjectOnTable(mug, 0.0);
  PlannerOptions o = SmallBudget(96, 1);
  o.refinement.enabled = false;
  o.approach.enabled = false;
  const PlanResult clear = PlanGrasps(hand, mug, scene, o);
  o.placement = PlacementMode::kRetreat;
  const PlanResult retreat = PlanGrasps(hand, mug, scene, o);
  EXPECT_GE(clear.summary.distinct_force_closure, retreat.summary.distinct_force_closure);
  EXPECT_GE(clear.summary.distinct_force_closure, 4u);
  EXPECT_EQ(clear.summary.rejections.count("preshape_hits_object"), 0u);
  EXPECT_EQ(clear.summary.rejections.count("preshape_hits_obstacle"), 0u);
  EXPECT_GT(retreat.summary.rejections.count("preshape_hits_obstacle"), 0u);  // what the placement avoids
  o.placement = PlacementMode::kClearance;
  o.threads = 1;
  const PlanResult one = PlanGrasps(hand, mug, scene, o);
  ExpectSameGrasps(one, clear);
  EXPECT_EQ(one.summary.distinct_force_closure, clear.summary.distinct_force_closure);
}

TEST(PlannerRun, AFailingCandidateEvaluationStaysLocalAndIsKeptForAReproducer) {
  // Fault injection: every candidate with an odd number of contacts throws before its objective, as a
  // qhull or solver failure would. The run goes on; the failures are data, deterministic across threads.
  const auto hand = BundledHand("parallel_jaw");
  const auto box = objects::MakeBox({0.06, 0.04, 0.08});
  const PlanningScene scene = ObjectOnTable(box, 0.0);
  PlannerOptions o = SmallBudget(200);
  o.approach.enabled = false;
  o.before_objective = [](const GraspModel& m) {
    if (m.grasp.contacts.size() % 2 == 1) GRASPQ_DEMAND(false, "injected failure, ", m.grasp.contacts.size(), " contacts");
  };
  const PlanResult r2 = PlanGrasps(hand, box, scene, o);
  ASSERT_GT(r2.summary.rejections.count(kRejectNumericalFailure), 0u);
  std::uint64_t total = r2.summary.accepted, sampling_failures = 0;
  for (const auto& [k, v] : r2.summary.rejections) total += v;
  EXPECT_EQ(total, r2.summary.samples);
  EXPECT_EQ(r2.summary.numerical_failures, r2.failures.size());
  for (const auto& f : r2.failures) {
    sampling_failures += f.phase == "sampling";
    EXPECT_NE(f.message.find("injected failure"), std::string::npos) << f.message;
    ASSERT_TRUE(f.model.has_value());
    EXPECT_EQ(f.model->grasp.contacts.size() % 2, 1u);
  }
  EXPECT_EQ(sampling_failures, r2.summary.rejections.at(kRejectNumericalFailure));
  ASSERT_FALSE(r2.grasps.empty());
  for (const auto& g : r2.grasps) EXPECT_EQ(g.contacts.size() % 2, 0u);
  o.threads = 1;
  const PlanResult r1 = PlanGrasps(hand, box, scene, o);
  ExpectSameGrasps(r1, r2);
  ASSERT_EQ(r1.failures.size(), r2.failures.size());
  for (std::size_t i = 0; i < r1.failures.size(); ++i) {
    EXPECT_EQ(r1.failures[i].candidate, r2.failures[i].candidate);
    EXPECT_EQ(r1.failures[i].phase, r2.failures[i].phase);
  }
}

TEST(PlannerRun, ThreeFingerAdaptiveGripperOnCylinder) {
  const auto hand = BundledHand("adaptive_gripper_3f");
  const auto cylinder = objects::MakeCylinder(0.03, 0.1);
  const PlanningScene scene = ObjectOnTable(cylinder, 0.0);
  const PlanResult r = PlanGrasps(hand, cylinder, scene, SmallBudget(500));
  CheckGrasps(hand, cylinder, scene, r);
}

TEST(PlannerRun, OppositionSamplesRaiseTheGrippersYieldAndKeepEveryGraspValid) {
  // Issue 17: the opposition proposal (antipodal pairs the open fingers span) against the approach proposal
  // alone, same seed and sample budget, the 3-finger gripper on a cylinder on the table: counts, not clocks.
  const auto hand = BundledHand("adaptive_gripper_3f");
  const auto cylinder = objects::MakeCylinder(0.03, 0.1);
  const PlanningScene scene = ObjectOnTable(cylinder, 0.0);
  PlannerOptions o = SmallBudget(400, 3);
  o.approach.enabled = false;
  o.refinement.enabled = false;
  o.local_search.ratio = 0.0;  // the proposals alone
  o.sampler.opposition_ratio = 0.0;
  const PlanResult plain = PlanGrasps(hand, cylinder, scene, o);
  o.sampler.opposition_ratio = 1.0;
  const PlanResult opposed = PlanGrasps(hand, cylinder, scene, o);
  EXPECT_GE(opposed.summary.distinct_force_closure, 2 * plain.summary.distinct_force_closure)
      << plain.summary.distinct_force_closure;
  EXPECT_GE(opposed.summary.distinct_force_closure, 10u);
  CheckGrasps(hand, cylinder, scene, opposed);
  // The draws are a function of (seed, index): the same on one thread.
  o.threads = 1;
  ExpectSameGrasps(PlanGrasps(hand, cylinder, scene, o), opposed);
}

TEST(PlannerRun, LocalSearchDrawsNearTheBestGraspsAndStaysAFunctionOfTheSeed) {
  // Issue 17's local search (the default): half of the candidates, once an accepted one exists, are drawn near the best
  // distinct ones. Near an accepted grasp most draws are accepted again (the global proposals: a few per
  // cent), every returned grasp is valid, and the run is the same on one and two threads.
  const auto hand = BundledHand("adaptive_gripper_3f");
  const auto cylinder = objects::MakeCylinder(0.03, 0.1);
  const PlanningScene scene = ObjectOnTable(cylinder, 0.0);
  PlannerOptions o = SmallBudget(320, 3);
  o.approach.enabled = false;
  o.refinement.enabled = false;
  o.local_search.ratio = 0.0;
  o.sampler.opposition_ratio = 0.0;  // the local search alone
  const PlanResult plain = PlanGrasps(hand, cylinder, scene, o);
  EXPECT_EQ(plain.summary.local_samples, 0u);
  o.local_search.ratio = 0.5;
  const PlanResult local = PlanGrasps(hand, cylinder, scene, o);
  EXPECT_GT(local.summary.local_samples, 100u);
  EXPECT_LT(local.summary.local_samples, 180u);
  EXPECT_GE(local.summary.accepted, 3 * plain.summary.accepted) << plain.summary.accepted;
  EXPECT_GE(local.grasps.front().score, plain.grasps.front().score);
  CheckGrasps(hand, cylinder, scene, local);
  o.threads = 1;
  const PlanResult one = PlanGrasps(hand, cylinder, scene, o);
  ExpectSameGrasps(one, local);
  EXPECT_EQ(one.summary.local_samples, local.summary.local_samples);
}

TEST(PlannerRun, AnthropomorphicHandOnSphereWithSynergyPreShapes) {
  const auto hand = BundledHand("anthropomorphic20");
  const auto sphere = objects::MakeSphere(0.04);
  const PlanningScene scene = ObjectOnTable(sphere, 0.0);
  PlannerOptions o = SmallBudget(200);
  const PlanResult r = PlanGrasps(hand, sphere, scene, o);
  EXPECT_EQ(r.preshape_kind, "synergy");
  EXPECT_EQ(r.preshape_basis, "pca");
  CheckGrasps(hand, sphere, scene, r);
  // Same seed, same output.
  ExpectSameGrasps(r, PlanGrasps(hand, sphere, scene, o));
}

TEST(PlannerRun, AnthropomorphicHandOnMug) {
  const auto hand = BundledHand("anthropomorphic20");
  const auto mug = objects::MakeMug();
  const PlanningScene scene = ObjectOnTable(mug, 0.0);
  const PlanResult r = PlanGrasps(hand, mug, scene, SmallBudget(200, 1));
  CheckGrasps(hand, mug, scene, r);
}

TEST(PlannerRun, ScannedBunnyMeshFindsForceClosure) {
  // CGAL's bunny00.off (75k triangles, a real scan) spans ~1 unit: scale it to ~8 cm.
  objects::LoadOptions lo;
  lo.scale = 0.08;
  lo.repair.check_self_intersections = false;  // CGAL finds none (objects tests); keeps the run short
  const objects::ObjectModel bunny = objects::LoadObject(GRASPQ_BUNNY_MESH, lo);
  ASSERT_GT(bunny.triangle_count(), 70000u);
  const auto hand = BundledHand("parallel_jaw");
  const PlanningScene scene = ObjectOnTable(bunny, 0.0);
  const PlanResult r = PlanGrasps(hand, bunny, scene, SmallBudget(400, 1));
  CheckGrasps(hand, bunny, scene, r);
}

TEST(PlannerRun, NoForceClosureIsAnOutcomeNotAnError) {
  // A parallel jaw cannot hold a 20 cm sphere (opening 9 cm): no grasp, statistics, no exception.
  const auto hand = BundledHand("parallel_jaw");
  const auto big = objects::MakeSphere(0.1);
  const PlanResult r = PlanGrasps(hand, big, ObjectOnTable(big, 0.0), SmallBudget(64));
  EXPECT_EQ(r.status, PlanStatus::kNoGraspFound);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_EQ(r.summary.samples, 64u);
  EXPECT_EQ(r.summary.accepted, 0u);
  EXPECT_FALSE(r.summary.rejections.empty());
}

TEST(PlannerRun, RobustnessObjectiveScoresWithPgr) {
  const auto hand = BundledHand("parallel_jaw");
  const auto box = objects::MakeBox({0.06, 0.04, 0.08});
  const PlanningScene scene = ObjectOnTable(box, 0.0);
  PlannerOptions o = SmallBudget(300, 1);
  o.objective = Objective::kForceClosureThenPGR;
  o.scoring.pgr_max_evaluations = 100;
  const PlanResult r = PlanGrasps(hand, box, scene, o);
  CheckGrasps(hand, box, scene, r);
  ASSERT_TRUE(r.grasps[0].measures.pgr.has_value());
  EXPECT_EQ(r.grasps[0].measures.pgr->value, r.grasps[0].score);
  EXPECT_TRUE(r.grasps[0].measures.pcr.has_value());
}

TEST(Planner, RejectsInvalidOptionsWithTheFieldNamed) {
  const auto hand = BundledHand("parallel_jaw");
  const auto box = objects::MakeBox({0.06, 0.04, 0.08});
  PlannerOptions o;
  o.grasps = 0;
  try {
    PlanGrasps(hand, box, ObjectOnTable(box), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grasps"), std::string::npos);
  }
  o = PlannerOptions{};
  o.closing.contact_tolerance = -1;
  EXPECT_THROW(PlanGrasps(hand, box, ObjectOnTable(box), o), InputError);
  // Local search and opposition options, each named.
  const std::vector<std::pair<std::function<void(PlannerOptions*)>, std::string>> bad = {
      {[](PlannerOptions* p) { p->local_search.ratio = 1.0; }, "local_search.ratio"},
      {[](PlannerOptions* p) { p->local_search.elites = 0; }, "local_search.elites"},
      {[](PlannerOptions* p) { p->local_search.position_radius = 0; }, "local_search.position_radius"},
      {[](PlannerOptions* p) { p->local_search.angle_radius = -1; }, "local_search.angle_radius"},
      {[](PlannerOptions* p) { p->local_search.activation_fraction = 2; }, "local_search.activation_fraction"},
      {[](PlannerOptions* p) { p->sampler.opposition_ratio = 2; }, "sampler.opposition_ratio"},
      {[](PlannerOptions* p) { p->sampler.opposition_margin = -1; }, "sampler.opposition_margin"},
  };
  for (const auto& [mutate, field] : bad) {
    o = PlannerOptions{};
    mutate(&o);
    try {
      o.Validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(ParseObjective("qx"), InputError);
  EXPECT_EQ(ParseObjective("fc_pgr"), Objective::kForceClosureThenPGR);
}

TEST(Planner, HandApproachFramesOfTheBundledHands) {
  double reach = 0;
  const ApproachFrame jaw = HandApproachFrame(BundledHand("parallel_jaw"), &reach);
  EXPECT_TRUE(jaw.a_H.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(jaw.p_HP.z(), 0.0, 1e-12);  // palm box top face at z = 0
  EXPECT_NEAR(reach, 0.051, 1e-9);        // jaws (z up to 0.051)
  const ApproachFrame hand = HandApproachFrame(BundledHand("anthropomorphic20"), &reach);
  EXPECT_TRUE(hand.a_H.isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_GT(reach, 0.0);
}

}  // namespace
}  // namespace graspq::planner
