#include "graspq/kinematics/jacobian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::LoadBundled;

// Central finite differences of the FK position of a link point, 3 × nq.
Eigen::MatrixXd NumericPointJacobian(const HandModel& model, const Eigen::Isometry3d& X_WH,
                                     const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_L,
                                     double h) {
  Eigen::MatrixXd J(3, model.nq());
  for (int k = 0; k < model.nq(); ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h;
    qm[k] -= h;
    const Eigen::Vector3d pp = ForwardKinematics(model, X_WH, qp)[static_cast<size_t>(link)] * p_L;
    const Eigen::Vector3d pm = ForwardKinematics(model, X_WH, qm)[static_cast<size_t>(link)] * p_L;
    J.col(k) = (pp - pm) / (2 * h);
  }
  return J;
}

class JacobianFd : public ::testing::TestWithParam<std::string> {};

// Jacobians equal central differences of FK to 1e-7 at random postures, wrist poses and points on
// random links (mimic joints included), and the stacked hand Jacobian is contact-major.
TEST_P(JacobianFd, MatchesCentralDifferences) {
  const HandModel model = LoadBundled(GetParam());
  std::mt19937 rng(20240611);
  std::uniform_real_distribution<double> coord(-0.03, 0.03);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd q = testing::RandomPosture(model, &rng);
    const Eigen::Isometry3d X_WH = testing::RandomPose(&rng);
    const LinkPoses X = ForwardKinematics(model, X_WH, q);
    // A random point on every link (so mimic chains are always covered), in random order.
    std::vector<LinkPoint> contacts;
    for (int l = 0; l < static_cast<int>(model.links.size()); ++l) {
      contacts.push_back({l, Eigen::Vector3d(coord(rng), coord(rng), coord(rng))});
    }
    std::shuffle(contacts.begin(), contacts.end(), rng);
    const Eigen::MatrixXd J = HandJacobian(model, X, contacts);
    ASSERT_EQ(J.rows(), 3 * static_cast<Eigen::Index>(model.links.size()));
    ASSERT_EQ(J.cols(), model.nq());
    for (size_t c = 0; c < contacts.size(); ++c) {
      const Eigen::MatrixXd Jn = NumericPointJacobian(model, X_WH, q, contacts[c].link, contacts[c].p_L, 1e-6);
      const Eigen::MatrixXd Jc = J.middleRows(3 * static_cast<Eigen::Index>(c), 3);
      EXPECT_LT((Jc - Jn).cwiseAbs().maxCoeff(), 1e-7)
          << GetParam() << " link " << model.links[static_cast<size_t>(contacts[c].link)].name << "\n"
          << Jc << "\nvs\n" << Jn;
      const Eigen::Matrix3Xd Jp = PointJacobian(model, X, contacts[c].link, X[static_cast<size_t>(contacts[c].link)] * contacts[c].p_L);
      EXPECT_LT((Jp - Jc).cwiseAbs().maxCoeff(), 1e-15);
    }
    // World-point and convenience overloads agree.
    std::vector<WorldLinkPoint> world;
    for (const LinkPoint& c : contacts) world.push_back({c.link, X[static_cast<size_t>(c.link)] * c.p_L});
    EXPECT_LT((HandJacobian(model, X, world) - J).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_LT((HandJacobian(model, X_WH, q, contacts) - J).cwiseAbs().maxCoeff(), 1e-15);
    Eigen::MatrixXd buffer;
    HandJacobianInto(model, X, world, &buffer);
    EXPECT_LT((buffer - J).cwiseAbs().maxCoeff(), 1e-15);
  }
}

// Angular Jacobian: rotation-matrix finite differences, ω from (R(q+h) - R(q-h))/(2h) · Rᵀ.
TEST_P(JacobianFd, AngularJacobianMatchesCentralDifferences) {
  const HandModel model = LoadBundled(GetParam());
  std::mt19937 rng(99);
  const Eigen::VectorXd q = testing::RandomPosture(model, &rng);
  const Eigen::Isometry3d X_WH = testing::RandomPose(&rng);
  const LinkPoses X = ForwardKinematics(model, X_WH, q);
  const double h = 1e-6;
  for (size_t l = 0; l < model.links.size(); ++l) {
    const Eigen::Matrix3Xd Jw = LinkAngularJacobian(model, X, static_cast<int>(l));
    for (int k = 0; k < model.nq(); ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      const Eigen::Matrix3d dR = (ForwardKinematics(model, X_WH, qp)[l].linear() -
                                  ForwardKinematics(model, X_WH, qm)[l].linear()) / (2 * h);
      const Eigen::Matrix3d W = dR * X[l].linear().transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      EXPECT_LT((Jw.col(k) - w).norm(), 1e-7) << GetParam() << " " << model.links[l].name << " q" << k;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(BundledHands, JacobianFd,
                         ::testing::ValuesIn(testing::BundledHandNames()));

nlohmann::json Golden(const std::string& name) {
  std::ifstream in(std::string(GRASPQ_GOLDEN_DIR) + "/syngrasp/" + name + ".json");
  return nlohmann::json::parse(in);
}

class GoldenJacobian : public ::testing::TestWithParam<std::string> {};

// SynGrasp's J of the reference contacts (finger, link, alpha) in mm/rad → m/rad, to 1e-9.
TEST_P(GoldenJacobian, MatchesSynGrasp) {
  const HandModel model = LoadBundled("anthropomorphic20");
  const nlohmann::json g = Golden(GetParam());
  Eigen::VectorXd q(20);
  for (int k = 0; k < 20; ++k) q[k] = g["q"][static_cast<size_t>(k)].get<double>();
  const LinkPoses X = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  const char* fingers[5] = {"thumb", "index", "middle", "ring", "little"};
  std::vector<LinkPoint> contacts;
  for (const auto& c : g["contacts"]) {
    const int f = c["finger"].get<int>() - 1, link = c["link"].get<int>();
    const double alpha = c["alpha"].get<double>();
    const int l = model.LinkIndex(std::string(fingers[f]) + "_link" + std::to_string(link));
    // "Along link k": from joint origin k-1 (this link's origin) to joint origin k (the origin of
    // the next frame, at (a_k, 0, 0) in this link's frame).
    const Joint& next = model.joints[static_cast<size_t>(model.links[static_cast<size_t>(l)].child_joints.at(0))];
    contacts.push_back({l, alpha * next.X_PJ.translation()});
  }
  const size_t nc = contacts.size();
  for (size_t i = 0; i < nc; ++i) {
    const auto& row = g["contact_points"][i];
    const Eigen::Vector3d expected(row[0].get<double>(), row[1].get<double>(), row[2].get<double>());
    EXPECT_LT((X[static_cast<size_t>(contacts[i].link)] * contacts[i].p_L - expected * 1e-3).norm(), 1e-9);
  }
  const Eigen::MatrixXd J = HandJacobian(model, X, contacts);
  ASSERT_EQ(static_cast<size_t>(J.rows()), 3 * nc);
  ASSERT_EQ(g["J"].size(), 3 * nc);
  double worst = 0;
  for (size_t r = 0; r < 3 * nc; ++r) {
    for (size_t k = 0; k < 20; ++k) {
      const double expected = g["J"][r][k].get<double>() * 1e-3;
      worst = std::max(worst, std::abs(J(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) - expected));
    }
  }
  EXPECT_LT(worst, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(SynGrasp, GoldenJacobian, ::testing::Values("precision3_ftip", "precision5_ftip"));

TEST(Jacobian, PrismaticMimicColumnIsTheJawAxis) {
  const HandModel model = LoadBundled("parallel_jaw");
  Eigen::VectorXd q(1);
  q << 0.01;
  const LinkPoses X = ForwardKinematics(model, Eigen::Isometry3d::Identity(), q);
  const Eigen::Matrix3Xd Jl = PointJacobian(model, X, model.LinkIndex("left_jaw"), Eigen::Vector3d(0, 0.04, 0.03));
  const Eigen::Matrix3Xd Jr = PointJacobian(model, X, model.LinkIndex("right_jaw"), Eigen::Vector3d(0, -0.04, 0.03));
  EXPECT_LT((Jl.col(0) - Eigen::Vector3d(0, -1, 0)).norm(), 1e-15);
  EXPECT_LT((Jr.col(0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-15);
  EXPECT_LT(PointJacobian(model, X, 0, Eigen::Vector3d::Zero()).norm(), 1e-300);  // the palm does not move
}

TEST(Jacobian, BadLinkIndexThrows) {
  const HandModel model = LoadBundled("parallel_jaw");
  const LinkPoses X = ForwardKinematics(model, Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(1));
  EXPECT_THROW(PointJacobian(model, X, 17, Eigen::Vector3d::Zero()), InputError);
  EXPECT_THROW(HandJacobian(model, X, std::vector<LinkPoint>{{-1, Eigen::Vector3d::Zero()}}), InputError);
  EXPECT_THROW(PointJacobian(model, LinkPoses(1), 1, Eigen::Vector3d::Zero()), InputError);
}

}  // namespace
}  // namespace graspq::kinematics
