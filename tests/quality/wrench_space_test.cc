#include "graspq/quality/wrench_space.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "graspq/common/error.h"
#include "quality_test_util.h"

namespace graspq::quality {
namespace {

using testing::RandomGrasp;
using testing::RandomGraspSpec;

TEST(ContactWrenchSets, EdgesFollowTheDocumentedFormula) {
  std::mt19937 rng(21);
  RandomGraspSpec spec;
  spec.contacts = 3;
  Grasp g = RandomGrasp(spec, rng);
  g.cone.edges = 5;
  for (ForceBound bound : {ForceBound::kNormal, ForceBound::kMagnitude}) {
    g.force_bound = bound;
    const WrenchSpaceModel model = BuildWrenchSpace(g, WrenchSpace::kF);
    const WrenchConventions& conv = model.conventions;
    for (const ContactWrenchSet& set : model.contacts) {
      const Contact& c = g.contacts[set.contact_index];
      ASSERT_EQ(set.vertices.cols(), 5);
      const Eigen::Matrix3d R = ContactFrame(c);
      for (int j = 0; j < 5; ++j) {
        const double th = 2 * M_PI * j / 5;
        Eigen::Vector3d f =
            c.max_force *
            (R.col(2) + c.friction * (std::cos(th) * R.col(0) + std::sin(th) * R.col(1)));
        if (bound == ForceBound::kMagnitude) f /= std::sqrt(1 + c.friction * c.friction);
        Vector6d w;
        w << f, (c.p_WC - conv.reference_point).cross(f) / conv.torque_radius;
        EXPECT_LT((set.vertices.col(j) - w).norm(), 1e-13);
        const Eigen::Vector3d fv = set.vertices.col(j).head<3>();
        if (bound == ForceBound::kNormal) {
          EXPECT_NEAR(fv.dot(R.col(2)), c.max_force, 1e-13);
        } else {
          EXPECT_NEAR(fv.norm(), c.max_force, 1e-13);
        }
      }
    }
  }
}

TEST(ContactWrenchSets, SoftFingerAndFrictionless) {
  Grasp g;
  g.contacts.resize(2);
  g.contacts[0].p_WC = Eigen::Vector3d(0.1, 0, 0);
  g.contacts[0].n_WC = -Eigen::Vector3d::UnitX();
  g.contacts[0].model = ContactModel::kSoftFinger;
  g.contacts[0].torsional_friction = 0.02;
  g.contacts[1].p_WC = Eigen::Vector3d(-0.1, 0, 0);
  g.contacts[1].n_WC = Eigen::Vector3d::UnitX();
  g.contacts[1].friction = 0.0;
  g.cone.edges = 4;
  const WrenchSpaceModel model = BuildWrenchSpace(g, WrenchSpace::kF);
  ASSERT_EQ(model.contacts[0].vertices.cols(), 8);  // 4 edges × torsion ±γ f_n
  ASSERT_EQ(model.contacts[1].vertices.cols(), 1);  // μ = 0: the edges coincide
  // Torsion ±γ f_n about n, divided by ρ = 0.1.
  const Vector6d d = model.contacts[0].vertices.col(0) - model.contacts[0].vertices.col(1);
  Vector6d expected;
  expected << 0, 0, 0, -2 * 0.02 * 1.0 / 0.1, 0, 0;
  EXPECT_LT((d - expected).norm(), 1e-13);
  EXPECT_LT(
      (model.contacts[1].vertices.col(0) - (Vector6d() << 1, 0, 0, 0, 0, 0).finished()).norm(),
      1e-15);
}

TEST(ExplicitPoints, CountsAndGuard) {
  std::mt19937 rng(22);
  RandomGraspSpec spec;
  spec.contacts = 4;
  Grasp g = RandomGrasp(spec, rng);
  g.cone.edges = 3;
  Eigen::MatrixXd A(2, 4);
  A << 1, 1, 0, 0, 0, 0, 1, 1;
  g.actuation = A;
  EXPECT_EQ(ExplicitPointCount(BuildWrenchSpace(g, WrenchSpace::kS)), 1 + 4 * 3);
  EXPECT_EQ(ExplicitPointCount(BuildWrenchSpace(g, WrenchSpace::kF)), 4 * 4 * 4 * 4);
  EXPECT_EQ(ExplicitPointCount(BuildWrenchSpace(g, WrenchSpace::kU)), 7 * 7);
  const WrenchSpaceModel F = BuildWrenchSpace(g, WrenchSpace::kF);
  EXPECT_EQ(ExplicitWrenchPoints(F, 256).cols(), 256);
  try {
    ExplicitWrenchPoints(F, 255);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("256 Minkowski points"), std::string::npos) << what;
    EXPECT_NE(what.find("limit of 255"), std::string::npos) << what;
  }
  // Saturation instead of overflow.
  spec.contacts = 40;
  Grasp big = RandomGrasp(spec, rng);
  big.cone.edges = 64;
  EXPECT_EQ(ExplicitPointCount(BuildWrenchSpace(big, WrenchSpace::kF)),
            std::numeric_limits<std::int64_t>::max());
  Grasp exact = g;
  exact.cone.model = ConeModel::kExact;
  EXPECT_THROW(ExplicitPointCount(BuildWrenchSpace(exact, WrenchSpace::kF)), InputError);
}

TEST(WrenchSpaceRank, TwoContactsSpanFiveDimensions) {
  std::mt19937 rng(23);
  RandomGraspSpec spec;
  spec.contacts = 2;
  for (ConeModel cone : {ConeModel::kLinear, ConeModel::kExact}) {
    Grasp g = RandomGrasp(spec, rng);
    g.cone.model = cone;
    const WrenchSpaceModel model = BuildWrenchSpace(g, WrenchSpace::kF);
    const WrenchSpaceRank r = ComputeWrenchSpaceRank(model);
    EXPECT_EQ(r.rank, 5);
    // The null direction is the moment about the line through the two contacts.
    const Eigen::Vector3d axis = (g.contacts[1].p_WC - g.contacts[0].p_WC).normalized();
    EXPECT_NEAR(std::abs(r.null_direction.tail<3>().normalized().dot(axis)), 1.0, 1e-9);
  }
}

TEST(WrenchSpaceRank, FrictionlessSphereGraspHasNoMoments) {
  std::mt19937 rng(24);
  RandomGraspSpec spec;
  spec.contacts = 8;
  spec.normal_noise = 0.0;
  spec.min_friction = spec.max_friction = 0.0;
  Grasp g = RandomGrasp(spec, rng);
  g.reference_point =
      Eigen::Vector3d(0.1, -0.2, 0.3);  // the sphere's centre: no contact has a moment
  EXPECT_EQ(ComputeWrenchSpaceRank(BuildWrenchSpace(g, WrenchSpace::kS)).rank, 3);
  Grasp none = g;
  for (Contact& c : none.contacts) c.max_force = 0.0;
  EXPECT_EQ(ComputeWrenchSpaceRank(BuildWrenchSpace(none, WrenchSpace::kF)).rank, 0);
}

TEST(BuildWrenchSpace, GwsUNeedsAnActuationMatrix) {
  std::mt19937 rng(25);
  const Grasp g = RandomGrasp(RandomGraspSpec{}, rng);
  try {
    BuildWrenchSpace(g, WrenchSpace::kU);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("actuation"), std::string::npos);
  }
  EXPECT_STREQ(MeasureName(WrenchSpace::kU), "Q_U");
  EXPECT_STREQ(ToString(WrenchSpace::kS), "S");
}

}  // namespace
}  // namespace graspq::quality
