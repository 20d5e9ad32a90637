// Tests of force_limits = statics (statics_force_set.h, force_limits.h): invariants on seeded random
// grasps and an independent reference (vertex enumeration of each group's force polytope, explicit
// hull of the Minkowski sum).
#include "graspq/quality/statics_force_set.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "graspq/common/error.h"
#include "graspq/quality/convex_hull.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/realizable_forces.h"
#include "graspq/quality/support.h"
#include "statics_cases.h"

namespace graspq::quality {
namespace {

using namespace statics_test;  // NOLINT: the shared cases

TEST(StaticsForceSet, CoincidentCopiesChangeNoMeasure) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const Case c = ForceClosureCase(seed, 3, 3, 2, 6);
    const Eigen::VectorXd limits = Eigen::VectorXd::LinSpaced(9, 0.5, 2.0);
    for (int k : {2, 4}) {
      const Case split = Split(Split(c, 0, k), 3, k);
      for (bool tendon : {false, true}) {
        auto statics = [&](const Case& cc) {
          return tendon ? TendonStatics(cc, limits, 0.8) : JointStatics(cc, limits);
        };
        for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU}) {
          const double q1 = Q(StaticsGrasp(c, statics(c), 6), space);
          const double qk = Q(StaticsGrasp(split, statics(split), 6), space);
          // An adaptive finger balances only some directions of force (Jᵀf ∈ span r): Q_S and Q_U
          // may be 0 there; with independent joints every space is force closure.
          if (!tendon || space == WrenchSpace::kF) {
            ASSERT_GT(q1, 0.0) << "seed " << seed << " " << MeasureName(space);
          }
          EXPECT_NEAR(qk, q1, 1e-9 * q1)
              << "seed " << seed << " k " << k << " tendon " << tendon << " " << MeasureName(space);
        }
      }
    }
  }
}

TEST(StaticsForceSet, PaperScalarIsDividedByCopiesButStaticsIsNot) {
  // Reproduces the issue: the paper's per-finger scalar under the union of GWS_S falls with copies.
  const Case c = ForceClosureCase(4, 3, 3, 1, 8);
  const Eigen::VectorXd limits = Eigen::VectorXd::Ones(9);
  auto paper_qs = [&](const Case& cc) {
    Grasp g;
    g.contacts = cc.contacts;
    g.reference_point = Eigen::Vector3d::Zero();
    g.torque_radius = 1.0;
    g.force_limits = ForceLimitModel::kPaper;
    ApplyRealizableForces(ComputeRealizableForces(cc.contacts, cc.jacobians, limits), &g.contacts);
    return ComputeEpsilon(g, WrenchSpace::kS).value;
  };
  const Case split = Split(Split(Split(c, 0, 2), 1, 2), 2, 2);
  EXPECT_LT(paper_qs(split), 0.75 * paper_qs(c));
  const double s1 = Q(StaticsGrasp(c, JointStatics(c, limits), 8), WrenchSpace::kS);
  const double s2 = Q(StaticsGrasp(split, JointStatics(split, limits), 8), WrenchSpace::kS);
  EXPECT_NEAR(s2, s1, 1e-9 * s1);
}

TEST(StaticsForceSet, AddingAContactNeverLowersQAndSpacesNest) {
  for (std::uint32_t seed : {5u, 6u, 7u, 8u}) {
    const Case c = ForceClosureCase(seed, 3, 2, 2, 5);
    std::mt19937 rng(seed + 100);
    Case more = RandomCase(rng, 3, 2, 1);  // one more contact per finger, same joint layout
    Case bigger = c;
    for (std::size_t i = 0; i < more.contacts.size(); ++i) {
      bigger.contacts.push_back(more.contacts[i]);
      bigger.finger.push_back(more.finger[i]);
      bigger.jacobians.push_back(more.jacobians[i]);
    }
    const Eigen::VectorXd limits = Eigen::VectorXd::LinSpaced(6, 0.7, 1.5);
    std::vector<double> before;
    for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kU, WrenchSpace::kF}) {
      const double q0 = Q(StaticsGrasp(c, TendonStatics(c, limits, 0.5), 5), space);
      const double q1 = Q(StaticsGrasp(bigger, TendonStatics(bigger, limits, 0.5), 5), space);
      EXPECT_GE(q1, q0 * (1.0 - 1e-9)) << "seed " << seed << " " << MeasureName(space);
      before.push_back(q0);
    }
    EXPECT_LE(before[0], before[1] * (1.0 + 1e-9)) << "Q_S <= Q_U, seed " << seed;
    EXPECT_LE(before[1], before[2] * (1.0 + 1e-9)) << "Q_U <= Q_F, seed " << seed;
  }
}

// Wrench vertices of one finger's force set (contacts `mine`): variables (λ, t) with f_i = Σ λ e,
// λ ≥ 0, |Jᵀf| ≤ τ̄ and, with a tendon, Jᵀf = r t, |t| ≤ effort.
std::vector<Vector6d> FingerWrenchVertices(const Case& c, const std::vector<int>& mine,
                                           const Eigen::VectorXd& limits, bool tendon,
                                           double effort, int edges,
                                           const WrenchConventions& conv) {
  const int f = c.finger[mine[0]];
  const int nl = edges * static_cast<int>(mine.size());
  const int n = nl + (tendon ? 1 : 0);
  std::vector<Eigen::Vector3d> e;
  std::vector<Vector6d> w;
  Eigen::MatrixXd tau(c.joints, n);
  tau.setZero();
  for (int i : mine) {
    const Eigen::Matrix3d R = ContactFrame(c.contacts[i]);
    for (int k = 0; k < edges; ++k) {
      const double th = 2.0 * M_PI * k / edges;
      const Eigen::Vector3d ek =
          R.col(2) + c.contacts[i].friction * (std::cos(th) * R.col(0) + std::sin(th) * R.col(1));
      Vector6d wk;
      wk << ek, (c.contacts[i].p_WC - conv.reference_point).cross(ek) / conv.torque_radius;
      w.push_back(wk);
      for (int q = 0; q < c.joints; ++q)
        tau(q, static_cast<int>(e.size())) = c.jacobians[i].col(f * c.joints + q).dot(ek);
      e.push_back(ek);
    }
  }
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  for (int j = 0; j < nl; ++j) {
    rows.push_back(-Eigen::RowVectorXd::Unit(n, j));
    rhs.push_back(0.0);
  }
  for (std::size_t c_i = 0; c_i < mine.size(); ++c_i) {  // the cap of each contact's link
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
    r.segment(static_cast<Eigen::Index>(c_i) * edges, edges).setOnes();
    rows.push_back(r);
    rhs.push_back(kCap);
  }
  for (int q = 0; q < c.joints; ++q) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
    r.head(nl) = tau.row(q).head(nl);
    rows.push_back(r);
    rhs.push_back(limits[f * c.joints + q]);
    rows.push_back(-r);
    rhs.push_back(limits[f * c.joints + q]);
  }
  Eigen::MatrixXd A_eq(0, n);
  if (tendon) {
    rows.push_back(Eigen::RowVectorXd::Unit(n, nl));
    rhs.push_back(effort);
    rows.push_back(-Eigen::RowVectorXd::Unit(n, nl));
    rhs.push_back(effort);
    A_eq.resize(c.joints, n);
    for (int q = 0; q < c.joints; ++q) {
      A_eq.row(q).head(nl) = tau.row(q).head(nl);
      A_eq(q, nl) = -1.0 / (1.0 + 0.4 * q);
    }
  }
  return VertexWrenches(rows, rhs, A_eq, w, nl, n);
}

double ReferenceQ(const Case& c, const Eigen::VectorXd& limits, bool tendon, double effort,
                  int edges, WrenchSpace space, const WrenchConventions& conv) {
  std::vector<std::vector<Vector6d>> groups;
  if (space == WrenchSpace::kS) {
    std::vector<Vector6d> all{Vector6d::Zero()};
    for (int i = 0; i < static_cast<int>(c.contacts.size()); ++i) {
      for (const Vector6d& v : FingerWrenchVertices(c, {i}, limits, tendon, effort, edges, conv))
        all.push_back(v);
    }
    return HullQ(all);
  }
  for (int f = 0; f < c.fingers; ++f) {
    std::vector<int> mine;
    for (int i = 0; i < static_cast<int>(c.contacts.size()); ++i) {
      if (c.finger[i] == f) mine.push_back(i);
    }
    groups.push_back(FingerWrenchVertices(c, mine, limits, tendon && space == WrenchSpace::kU,
                                          effort, edges, conv));
  }
  std::vector<Vector6d> sum{Vector6d::Zero()};
  for (const auto& g : groups) {
    std::vector<Vector6d> next;
    for (const Vector6d& a : sum) {
      for (const Vector6d& b : g) next.push_back(a + b);
    }
    sum = std::move(next);
  }
  return HullQ(sum);
}

TEST(StaticsForceSet, MatchesVertexEnumerationOfTheForcePolytopes) {
  const int edges = 3;
  int compared = 0;
  for (std::uint32_t seed : {11u, 12u}) {
    const Case c = ForceClosureCase(seed, 2, 2, 2, edges);  // nc = 4
    const Eigen::VectorXd limits(Eigen::Vector4d(1.0, 0.6, 0.8, 1.2));
    for (bool tendon : {false, true}) {
      const HandStatics s = tendon ? TendonStatics(c, limits, 0.4) : JointStatics(c, limits);
      const Grasp grasp = StaticsGrasp(c, s, edges);
      const WrenchConventions conv = ResolveConventions(grasp);
      for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU}) {
        const double q = Q(grasp, space);
        const double ref = ReferenceQ(c, limits, tendon, 0.4, edges, space, conv);
        EXPECT_NEAR(q, ref, 1e-9 * std::max(ref, 1e-3))
            << "seed " << seed << " tendon " << tendon << " " << MeasureName(space);
        compared += ref > 0.0 ? 1 : 0;
      }
    }
  }
  EXPECT_GE(compared, 4);  // the comparison is not vacuous
}

TEST(StaticsForceSet, SupportIsCertified) {
  const Case c = ForceClosureCase(21, 3, 3, 2, 6);
  const Eigen::VectorXd limits = Eigen::VectorXd::LinSpaced(9, 0.5, 2.0);
  const Grasp grasp = StaticsGrasp(c, TendonStatics(c, limits, 0.6), 6);
  const WrenchSpaceModel model = BuildWrenchSpace(grasp, WrenchSpace::kU);
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int t = 0; t < 200; ++t) {
    Vector6d u;
    for (int k = 0; k < 6; ++k) u[k] = g(rng);
    u.normalize();
    Vector6d p;
    const double h = EvaluateSupport(model, u, &p);
    EXPECT_GE(h, u.dot(p) - 1e-15 * model.scale);
    EXPECT_LE(h - u.dot(p), 1e-9 * model.scale);  // the bound is tight at an LP optimum
  }
}

// Issue 22's hang (notes/22.md): three contacts on one group of three joints (every contact moves
// every joint, the third joint unlimited), 30 N caps; `graspq score` never finished. The cause was
// one glp_simplex call that never returned: a cone edge's rounding residue (cos(π/2)·μ = 3e-18 in a joint-torque row) made GLPK's scaling ratio 3e17 and its primal
// simplex loop on "numerical instability". Now such residues stay out of GLPK's copy, solves have an
// iteration limit, and the basis is polished in double: ~20 queries, milliseconds.
Grasp ThreeContactsOneGroupCaps30N() {
  Grasp grasp;
  const std::vector<Eigen::Vector3d> p = {{0.03, 0, 0}, {-0.03, 0.01, 0}, {0, -0.03, 0.01}};
  const std::vector<Eigen::Vector3d> n = {{-1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  HandStatics s;
  Eigen::MatrixXd J(9, 3);
  J << 0, -0.03, 0.01, 0.05, 0, 0.02, 0, 0.01, 0.04,  //
      0.02, 0, 0, 0, 0.04, 0.01, 0.01, 0.02, 0.03,    //
      0.03, 0.01, 0, 0, 0.02, 0.05, 0.04, 0, 0.01;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    Contact c;
    c.p_WC = p[i];
    c.n_WC = n[i];
    c.friction = 0.5;
    c.finger = std::string(1, static_cast<char>('a' + i));
    c.link = c.finger + "1";
    grasp.contacts.push_back(c);
    s.jacobians.push_back(J.middleRows(3 * i, 3));
    centroid += p[i] / 3.0;
  }
  double radius = 0.0;
  for (const Eigen::Vector3d& q : p) radius = std::max(radius, (q - centroid).norm());
  grasp.reference_point = centroid;  // the grasp file's defaults (no object)
  grasp.torque_radius = radius;
  s.joint_torque_limits = Eigen::Vector3d(1.0, 0.8, kInf);
  s.contact_caps = Eigen::Vector3d::Constant(30.0);
  grasp.force_limits = ForceLimitModel::kStatics;
  grasp.statics = s;
  return grasp;
}

TEST(StaticsForceSet, ThreeContactsOneGroupCaps30NConverges) {
  const Grasp grasp = ThreeContactsOneGroupCaps30N();
  for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU}) {
    const WrenchSpaceModel model = BuildWrenchSpace(grasp, space);
    // Every support point is within rounding of its certified value (the cause of the hang).
    std::mt19937 rng(5);
    std::normal_distribution<double> g(0.0, 1.0);
    for (int t = 0; t < 100; ++t) {
      Vector6d u;
      for (int k = 0; k < 6; ++k) u[k] = g(rng);
      u.normalize();
      Vector6d point;
      const double h = EvaluateSupport(model, u, &point);
      EXPECT_GE(h, u.dot(point) - 1e-15 * model.scale);
      EXPECT_LE(h - u.dot(point), 1e-12 * model.scale) << ToString(space) << " query " << t;
    }
    const EpsilonResult r = ComputeEpsilon(model);
    EXPECT_TRUE(r.converged) << ToString(space) << ": " << ToString(r.status) << " after "
                             << r.support_queries << " queries";
    EXPECT_LT(r.support_queries, 2000) << ToString(space);
    EXPECT_LE(r.lower, r.upper);
    // A query budget ends the loop with an honest status and bounds that still hold.
    for (int budget : {13, 16}) {
      EpsilonOptions options;
      options.max_support_queries = budget;
      const EpsilonResult cut = ComputeEpsilon(model, options);
      EXPECT_FALSE(cut.converged) << budget;
      EXPECT_TRUE(cut.status == EpsilonStatus::kForceClosure ||
                  cut.status == EpsilonStatus::kUndecided)
          << ToString(cut.status);
      EXPECT_LE(cut.lower, r.upper) << budget;
      EXPECT_GE(cut.upper, r.lower) << budget;
    }
  }
}

TEST(StaticsForceSet, UnboundedContactIsANamedStatus) {
  Case c = ForceClosureCase(31, 3, 2, 1, 6);
  c.jacobians[1].setZero();  // moved by no joint (a palm contact)
  Grasp grasp = StaticsGrasp(c, JointStatics(c, Eigen::VectorXd::Ones(6)), 6);
  grasp.statics->contact_caps[1] = kInf;
  const EpsilonResult r = ComputeEpsilon(grasp, WrenchSpace::kU);
  EXPECT_EQ(r.status, EpsilonStatus::kUnboundedForce);
  EXPECT_EQ(r.unbounded_contacts, std::vector<int>{1});
  EXPECT_EQ(r.value, 0.0);
  EXPECT_STREQ(ToString(r.status), "unbounded_force");
  grasp.statics->contact_caps = Eigen::Vector3d(kInf, 2.0, kInf);  // a cap bounds it
  EXPECT_EQ(ComputeEpsilon(grasp, WrenchSpace::kU).status, EpsilonStatus::kForceClosure);
}

// `plan --force-limits statics` on parallel_jaw crashed: a palm contact (moved by no joint) in a
// hand with a transmission made a group with no joints and no actuator columns, whose 0 x 0 [T N]
// was decomposed and its first singular value read.
TEST(StaticsForceSet, PalmContactWithATransmissionIsAGroupWithoutRows) {
  Case c = ForceClosureCase(31, 3, 2, 1, 6);
  c.jacobians[1].setZero();  // a palm contact
  HandStatics s = TendonStatics(c, Eigen::VectorXd::Ones(6), 0.6);
  s.contact_caps = Eigen::Vector3d(kCap, 2.0, kCap);
  const Grasp grasp = StaticsGrasp(c, s, 6);
  const double qu = Q(grasp, WrenchSpace::kU);
  EXPECT_LE(qu, Q(grasp, WrenchSpace::kF) * (1.0 + 1e-9));
}

TEST(StaticsForceSet, BadInputNamesTheField) {
  const Case c = ForceClosureCase(41, 2, 2, 2, 6);
  ASSERT_EQ(c.contacts.size(), 4u);
  Grasp grasp = StaticsGrasp(c, JointStatics(c, Eigen::VectorXd::Ones(4)), 6);
  grasp.statics->jacobians[1].resize(3, 3);
  try {
    ComputeEpsilon(grasp, WrenchSpace::kF);
    ADD_FAILURE() << "no throw";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("statics.jacobians[1]: expected 3 x 4, got 3 x 3"),
              std::string::npos)
        << e.what();
  }
  Grasp missing = StaticsGrasp(c, JointStatics(c, Eigen::VectorXd::Ones(4)), 6);
  missing.statics.reset();
  EXPECT_THROW(ComputeEpsilon(missing, WrenchSpace::kF), InputError);
  Grasp exact = StaticsGrasp(c, JointStatics(c, Eigen::VectorXd::Ones(4)), 6);
  exact.cone.model = ConeModel::kExact;
  EXPECT_THROW(ComputeEpsilon(exact, WrenchSpace::kF), InputError);
  EXPECT_EQ(ParseForceLimitModel("statics"), ForceLimitModel::kStatics);
  EXPECT_EQ(ParseForceLimitModel("Statics"), std::nullopt);
}

}  // namespace
}  // namespace graspq::quality
