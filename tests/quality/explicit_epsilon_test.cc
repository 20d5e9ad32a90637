#include "graspq/quality/explicit_epsilon.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

#include "graspq/common/error.h"
#include "quality_test_util.h"

namespace graspq::quality {
namespace {

using testing::RandomGrasp;
using testing::RandomGraspSpec;

TEST(ComputeEpsilonExplicit, SizeGuardFailsClearly) {
  std::mt19937 rng(91);
  RandomGraspSpec spec;
  spec.contacts = 9;
  Grasp g = RandomGrasp(spec, rng);
  g.cone.edges = 8;  // 9^9 = 387,420,489 points for F
  try {
    ComputeEpsilonExplicit(g, WrenchSpace::kF);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("387420489 Minkowski points"), std::string::npos) << what;
    EXPECT_NE(what.find("limit of 2000000"), std::string::npos) << what;
    EXPECT_NE(what.find("Q_F"), std::string::npos) << what;
  }
  // S of the same contacts is small: 1 + 9·8 points.
  const ExplicitEpsilonResult s = ComputeEpsilonExplicit(g, WrenchSpace::kS);
  EXPECT_EQ(s.num_points, 73);
  ExplicitEpsilonOptions o;
  o.max_points = 0;
  EXPECT_THROW(ComputeEpsilonExplicit(g, WrenchSpace::kS, o), InputError);
}

TEST(ComputeEpsilonExplicit, ExactConesAreRejected) {
  std::mt19937 rng(92);
  Grasp g = RandomGrasp(RandomGraspSpec{}, rng);
  g.cone.model = ConeModel::kExact;
  try {
    ComputeEpsilonExplicit(g, WrenchSpace::kS);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("linear friction cone"), std::string::npos) << e.what();
  }
}

TEST(ComputeEpsilonExplicit, DegenerateAndNotForceClosure) {
  std::mt19937 rng(93);
  RandomGraspSpec spec;
  spec.contacts = 2;
  const Grasp two = RandomGrasp(spec, rng);
  const ExplicitEpsilonResult d = ComputeEpsilonExplicit(two, WrenchSpace::kF);
  EXPECT_EQ(d.status, EpsilonStatus::kDegenerate);
  EXPECT_EQ(d.value, 0.0);
  EXPECT_EQ(d.rank, 5);
  // All normals pointing the same way: not force closure, nearest facet separates the origin.
  spec.contacts = 4;
  Grasp same = RandomGrasp(spec, rng);
  for (Contact& c : same.contacts) c.n_WC = Eigen::Vector3d(0.1, 0.2, 1.0);
  const ExplicitEpsilonResult n = ComputeEpsilonExplicit(same, WrenchSpace::kS);
  EXPECT_EQ(n.status, EpsilonStatus::kNotForceClosure);
  EXPECT_EQ(n.value, 0.0);
  EXPECT_EQ(n.num_points, 1 + 4 * 8);
  EXPECT_GT(n.hull_facets, 0);
}

}  // namespace
}  // namespace graspq::quality
