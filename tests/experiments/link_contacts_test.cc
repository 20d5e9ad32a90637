// Contacts along the links of the anthropomorphic hand at q_m, checked against the SynGrasp reference data.
#include "graspq/experiments/link_contacts.h"

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "graspq/common/error.h"
#include "graspq/experiments/paper_study.h"
#include "graspq/kinematics/urdf_loader.h"

namespace graspq::experiments {
namespace {

nlohmann::json Golden(const std::string& name) {
  std::ifstream in(std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/" + name + ".json");
  EXPECT_TRUE(in.good()) << name;
  return nlohmann::json::parse(in);
}

kinematics::HandModel Hand() {
  return kinematics::LoadHand(std::string(GRASPQ_DATA_DIR) + "/hands/anthropomorphic20/anthropomorphic20.urdf");
}

Eigen::VectorXd GoldenQ(const nlohmann::json& g) {
  const std::vector<double> q = g.at("q").get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
}

TEST(LinkContactsTest, FingertipGraspMatchesSynGraspReference) {
  const kinematics::HandModel hand = Hand();
  for (const std::string name : {"precision3_ftip", "precision5_ftip"}) {
    const nlohmann::json g = Golden(name);
    const std::vector<std::string> fingers = {"thumb", "index", "middle", "ring", "little"};
    std::vector<LinkFractionContact> spec;
    for (const auto& c : g.at("contacts")) {
      spec.push_back({fingers.at(c.at("finger").get<size_t>() - 1), c.at("link").get<int>(), c.at("alpha").get<double>()});
    }
    const VirtualObjectGrasp grasp = BuildVirtualObjectGrasp(hand, GoldenQ(g), spec);
    ASSERT_EQ(grasp.contacts.size(), spec.size());
    for (size_t i = 0; i < spec.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(grasp.contacts[i].p_WC[k], g["contact_points"][i][k].get<double>() * 1e-3, 1e-12) << name << i;
        EXPECT_NEAR(grasp.contacts[i].n_WC[k], g["contact_normals"][i][k].get<double>(), 1e-9) << name << i;
      }
      EXPECT_EQ(grasp.contacts[i].finger, spec[i].finger);
    }
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(grasp.center[k], g["object_center"][k].get<double>() * 1e-3, 1e-12);
    // J in m/rad vs the reference's mm/rad.
    const auto& J = g.at("J");
    ASSERT_EQ(grasp.hand_jacobian.rows(), static_cast<Eigen::Index>(J.size()));
    ASSERT_EQ(grasp.hand_jacobian.cols(), 20);
    for (Eigen::Index r = 0; r < grasp.hand_jacobian.rows(); ++r) {
      for (Eigen::Index c = 0; c < 20; ++c) {
        EXPECT_NEAR(grasp.hand_jacobian(r, c), J[static_cast<size_t>(r)][static_cast<size_t>(c)].get<double>() * 1e-3,
                    1e-12)
            << name << " J(" << r << "," << c << ")";
      }
    }
  }
}

TEST(LinkContactsTest, PaperReferencePostureIsTheReferenceDataPosture) {
  const Eigen::VectorXd qm = PaperReferencePosture();
  const Eigen::VectorXd q = GoldenQ(Golden("precision5_ftip"));
  ASSERT_EQ(qm.size(), 20);
  EXPECT_LE((qm - q).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(LinkContactsTest, FractionAlongLinkInterpolatesJointOrigins) {
  const kinematics::HandModel hand = Hand();
  const Eigen::VectorXd q = PaperReferencePosture();
  const auto a = BuildVirtualObjectGrasp(hand, q, {{"index", 3, 0.0}, {"index", 3, 1.0}, {"index", 3, 0.25}, {"thumb", 4, 1.0}});
  const Eigen::Vector3d expected = a.contacts[0].p_WC + 0.25 * (a.contacts[1].p_WC - a.contacts[0].p_WC);
  EXPECT_LE((a.contacts[2].p_WC - expected).norm(), 1e-15);
  // The end of link 3 is the start of link 4.
  const auto b = BuildVirtualObjectGrasp(hand, q, {{"index", 4, 0.0}, {"thumb", 4, 1.0}});
  EXPECT_LE((b.contacts[0].p_WC - a.contacts[1].p_WC).norm(), 1e-15);
  // Index link 3 has length a3 = 30 mm.
  EXPECT_NEAR((a.contacts[1].p_WC - a.contacts[0].p_WC).norm(), 0.030, 1e-12);
  // A contact on link 3 does not move with joint 4 of its finger.
  EXPECT_EQ(a.hand_jacobian.block(6, hand.QIndex("index_j4"), 3, 1).norm(), 0.0);
  // At α = 0 of link 4 the point is on joint 4's axis; at α = 0.5 joint 4 moves it.
  EXPECT_LE(b.hand_jacobian.block(0, hand.QIndex("index_j4"), 3, 1).norm(), 1e-15);
  const auto c = BuildVirtualObjectGrasp(hand, q, {{"index", 4, 0.5}, {"thumb", 4, 1.0}});
  EXPECT_GT(c.hand_jacobian.block(0, hand.QIndex("index_j4"), 3, 1).norm(), 1e-3);
  EXPECT_EQ(FingerMovableLinks(hand, "little").size(), 4u);
}

TEST(LinkContactsTest, BadInputThrowsNamingTheContact) {
  const kinematics::HandModel hand = Hand();
  const Eigen::VectorXd q = PaperReferencePosture();
  try {
    BuildVirtualObjectGrasp(hand, q, {{"index", 5, 1.0}, {"thumb", 4, 1.0}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact 0: link 5 of finger 'index' is out of range 1..4"), std::string::npos)
        << e.what();
  }
  try {
    BuildVirtualObjectGrasp(hand, q, {{"index", 4, 1.0}, {"thumb", 4, 1.5}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("contact 1: alpha 1.5 is outside [0, 1]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BuildVirtualObjectGrasp(hand, q, {{"pinky", 4, 1.0}}), InputError);
  EXPECT_THROW(BuildVirtualObjectGrasp(hand, q, {{"index", 4, 1.0}}), InputError);  // on its own centroid
  EXPECT_THROW(BuildVirtualObjectGrasp(hand, q, {}), InputError);
  EXPECT_THROW(BuildVirtualObjectGrasp(hand, Eigen::VectorXd::Zero(3), {{"index", 4, 1.0}}), InputError);
}

}  // namespace
}  // namespace graspq::experiments
