#include "graspq/quality/grasp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "graspq/common/error.h"
#include "graspq/quality/grasp_matrix.h"

namespace graspq::quality {
namespace {

Grasp ThreeContacts() {
  Grasp g;
  for (int i = 0; i < 3; ++i) {
    Contact c;
    const double a = 2.0 * M_PI * i / 3.0;
    c.p_WC = Eigen::Vector3d(0.04 * std::cos(a), 0.04 * std::sin(a), 0.01);
    c.n_WC = -Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    g.contacts.push_back(c);
  }
  return g;
}

// Expects an InputError whose message contains every fragment.
template <typename F>
void ExpectInputError(F&& f, std::initializer_list<const char*> fragments) {
  try {
    f();
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    for (const char* frag : fragments) {
      EXPECT_NE(std::string(e.what()).find(frag), std::string::npos)
          << "'" << frag << "' not in: " << e.what();
    }
  }
}

TEST(ResolveConventions, DefaultsToContactCentroidAndMaxContactDistance) {
  const Grasp g = ThreeContacts();
  const WrenchConventions c = ResolveConventions(g);
  EXPECT_EQ(c.reference_point_source, ReferencePointSource::kContactCentroid);
  EXPECT_LT((c.reference_point - Eigen::Vector3d(0, 0, 0.01)).norm(), 1e-15);
  EXPECT_EQ(c.torque_radius_source, TorqueRadiusSource::kMaxContactDistance);
  EXPECT_NEAR(c.torque_radius, 0.04, 1e-15);
  EXPECT_EQ(c.force_bound, ForceBound::kNormal);
  EXPECT_EQ(c.cone.model, ConeModel::kLinear);
  EXPECT_EQ(c.cone.edges, 8);
}

TEST(ResolveConventions, ObjectCentreOfMassAndSurfaceRadius) {
  Grasp g = ThreeContacts();
  g.object = ObjectSummary{Eigen::Vector3d(0, 0, 0.02), 0.07};
  WrenchConventions c = ResolveConventions(g);
  EXPECT_EQ(c.reference_point_source, ReferencePointSource::kObjectCenterOfMass);
  EXPECT_EQ(c.reference_point, Eigen::Vector3d(0, 0, 0.02));
  EXPECT_EQ(c.torque_radius_source, TorqueRadiusSource::kObjectSurface);
  EXPECT_EQ(c.torque_radius, 0.07);
  // An explicit reference point wins, and the torque radius then comes from the contacts.
  g.reference_point = Eigen::Vector3d(0.01, 0, 0.01);
  c = ResolveConventions(g);
  EXPECT_EQ(c.reference_point_source, ReferencePointSource::kGiven);
  EXPECT_EQ(c.torque_radius_source, TorqueRadiusSource::kMaxContactDistance);
  EXPECT_NEAR(c.torque_radius, MaxContactDistance(g.contacts, *g.reference_point), 1e-15);
  g.torque_radius = 0.5;
  c = ResolveConventions(g);
  EXPECT_EQ(c.torque_radius_source, TorqueRadiusSource::kGiven);
  EXPECT_EQ(c.torque_radius, 0.5);
}

TEST(GraspValidate, ActuationMatrixErrorsNameTheProblem) {
  Grasp g = ThreeContacts();
  g.actuation = Eigen::MatrixXd::Ones(2, 2);
  ExpectInputError([&] { g.Validate(); }, {"actuation", "3 columns", "2 x 2"});
  g.actuation = Eigen::MatrixXd::Ones(2, 3);
  (*g.actuation)(1, 2) = -0.5;
  ExpectInputError([&] { g.Validate(); }, {"actuation[1][2]", "-0.5"});
  (*g.actuation)(1, 2) = std::numeric_limits<double>::quiet_NaN();
  ExpectInputError([&] { g.Validate(); }, {"actuation[1][2]", "finite"});
  g.actuation = Eigen::MatrixXd::Zero(2, 3);
  (*g.actuation)(0, 0) = 1;
  (*g.actuation)(1, 2) = 1;
  ExpectInputError([&] { g.Validate(); }, {"contact 1", "no actuator"});
  g.actuation = Eigen::MatrixXd(0, 3);
  ExpectInputError([&] { g.Validate(); }, {"actuation", "no rows"});
}

TEST(GraspValidate, OtherFieldErrors) {
  Grasp g = ThreeContacts();
  g.torque_radius = 0.0;
  ExpectInputError([&] { g.Validate(); }, {"torque_radius", "> 0"});
  g.torque_radius.reset();
  g.reference_point = Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0);
  ExpectInputError([&] { g.Validate(); }, {"reference_point", "not finite"});
  g.reference_point.reset();
  g.cone.edges = 2;
  ExpectInputError([&] { g.Validate(); }, {"cone.edges", "2"});
  g.cone.model = ConeModel::kExact;  // edges are ignored for an exact cone
  EXPECT_NO_THROW(g.Validate());
  g.contacts[2].max_force = -1;
  ExpectInputError([&] { g.Validate(); }, {"contact 2", "max_force"});
  g.contacts.clear();
  ExpectInputError([&] { g.Validate(); }, {"no contacts"});
  // A single contact at the reference point has no default torque radius.
  Grasp one;
  one.contacts.resize(1);
  ExpectInputError([&] { ResolveConventions(one); }, {"torque_radius"});
}

TEST(Grasp, EnumNames) {
  EXPECT_STREQ(ToString(ForceBound::kNormal), "normal");
  EXPECT_STREQ(ToString(ForceBound::kMagnitude), "magnitude");
  EXPECT_STREQ(ToString(ConeModel::kLinear), "linear");
  EXPECT_STREQ(ToString(ConeModel::kExact), "exact");
  EXPECT_STREQ(ToString(ReferencePointSource::kContactCentroid), "contact_centroid");
  EXPECT_STREQ(ToString(TorqueRadiusSource::kObjectSurface), "object_surface");
  EXPECT_STREQ(ToString(ContactModel::kSoftFinger), "soft_finger");
}

}  // namespace
}  // namespace graspq::quality
