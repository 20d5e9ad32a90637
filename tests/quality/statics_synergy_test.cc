// Tests of the synergy-aware statics and of one-sided structure reactions (joint stops) under
// force_limits = statics (force_limits.h, statics_force_set.h; the planner builds these statics in
// planner/hand_statics.h): a hand driven by nz postural synergies is the transmission T = S with
// efforts |e_j| ≤ σ̄_j and no structure; a joint at a stop is a structure column e_k with s ≤ 0.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "graspq/common/error.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/statics_force_set.h"
#include "graspq/quality/support.h"
#include "graspq/quality/wrench_space.h"
#include "statics_cases.h"

namespace graspq::quality {
namespace {

using namespace statics_test;  // NOLINT: the shared cases

// σ̄_j = min_k τ̄_k / |S_kj| (the rule of planner::SynergyEffortLimits, written out again here).
Eigen::VectorXd EffortsFromJointLimits(const Eigen::MatrixXd& S, const Eigen::VectorXd& limits) {
  Eigen::VectorXd e = Eigen::VectorXd::Constant(S.cols(), kInf);
  for (Eigen::Index j = 0; j < S.cols(); ++j) {
    for (Eigen::Index k = 0; k < S.rows(); ++k) {
      if (S(k, j) != 0.0) e[j] = std::min(e[j], limits[k] / std::abs(S(k, j)));
    }
  }
  return e;
}

// The hand driven by the synergies S (nq × nz): T = S, |e| ≤ efforts, caps kCap.
HandStatics SynergyStatics(const Case& c, const Eigen::VectorXd& limits, const Eigen::MatrixXd& S,
                           const Eigen::VectorXd& efforts) {
  HandStatics s = JointStatics(c, limits);
  s.transmission = S;
  s.effort_lower = -efforts;
  s.effort_upper = efforts;
  return s;
}

// A random orthonormal nq × nq basis (its leading columns are nested synergy bases).
Eigen::MatrixXd RandomBasis(std::mt19937& rng, int nq) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd M(nq, nq);
  for (int i = 0; i < nq; ++i) {
    for (int j = 0; j < nq; ++j) M(i, j) = g(rng);
  }
  return Eigen::HouseholderQR<Eigen::MatrixXd>(M).householderQ();
}

TEST(StaticsSynergy, IdentitySynergiesEqualIndependentJoints) {
  for (std::uint32_t seed : {1u, 2u}) {
    const Case c = ForceClosureCase(seed, 3, 3, 2, 6);
    const Eigen::VectorXd limits = Eigen::VectorXd::LinSpaced(9, 0.5, 2.0);
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(9, 9);
    const Grasp joints = StaticsGrasp(c, JointStatics(c, limits), 6);
    const Grasp synergies = StaticsGrasp(c, SynergyStatics(c, limits, I, EffortsFromJointLimits(I, limits)), 6);
    for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kU}) {
      const double a = Q(joints, space);
      const double b = Q(synergies, space);
      EXPECT_GT(a, 0.0) << MeasureName(space);
      EXPECT_NEAR(b, a, 1e-9 * a) << "seed " << seed << " " << MeasureName(space);
    }
  }
}

TEST(StaticsSynergy, QIsNonDecreasingInNzForNestedBases) {
  int increases = 0;
  for (std::uint32_t seed : {3u, 4u, 5u}) {
    const Case c = ForceClosureCase(seed, 2, 3, 3, 4);
    const Eigen::VectorXd limits = Eigen::VectorXd::LinSpaced(6, 0.6, 1.4);
    std::mt19937 rng(seed + 100);
    const Eigen::MatrixXd B = RandomBasis(rng, 6);
    const Eigen::VectorXd efforts = EffortsFromJointLimits(B, limits);  // per column: nz-independent
    double previous = 0.0;
    for (int nz = 1; nz <= 6; ++nz) {
      const Grasp g = StaticsGrasp(c, SynergyStatics(c, limits, B.leftCols(nz), efforts.head(nz)), 4);
      const double q = Q(g, WrenchSpace::kU);
      EXPECT_GE(q, previous * (1.0 - 1e-9)) << "seed " << seed << " nz " << nz;
      increases += q > previous * (1.0 + 1e-6) ? 1 : 0;
      previous = q;
    }
    // nz = nq with an orthonormal basis and unlimited efforts is the joint box itself.
    const Grasp all = StaticsGrasp(c, SynergyStatics(c, limits, B, Eigen::VectorXd::Constant(6, kInf)), 4);
    const double box = Q(StaticsGrasp(c, JointStatics(c, limits), 4), WrenchSpace::kU);
    EXPECT_NEAR(Q(all, WrenchSpace::kU), box, 1e-9 * box) << "seed " << seed;
    EXPECT_LE(previous, box * (1.0 + 1e-9));
  }
  EXPECT_GE(increases, 3);  // Q does change with nz
}

TEST(StaticsSynergy, CoincidentCopiesChangeNoMeasure) {
  for (std::uint32_t seed : {6u, 7u}) {
    const Case c = ForceClosureCase(seed, 2, 3, 3, 4);
    const Eigen::VectorXd limits = Eigen::VectorXd::LinSpaced(6, 0.6, 1.4);
    std::mt19937 rng(seed);
    const Eigen::MatrixXd S = RandomBasis(rng, 6).leftCols(4);
    const Eigen::VectorXd e = EffortsFromJointLimits(S, limits);
    const Case split = Split(Split(c, 0, 3), 4, 2);
    for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU}) {
      const double a = Q(StaticsGrasp(c, SynergyStatics(c, limits, S, e), 4), space);
      const double b = Q(StaticsGrasp(split, SynergyStatics(split, limits, S, e), 4), space);
      EXPECT_NEAR(b, a, 1e-9 * std::max(a, 1e-12)) << "seed " << seed << " " << MeasureName(space);
    }
  }
}

// ---- Independent reference: one finger of 3 joints, whole-hand synergies S and optional one-sided
// stops; the force set of the contacts `mine` by vertex enumeration in (λ, σ, s), physics written out:
// τ(λ) = Σ_i J_iᵀ f_i = S σ + Σ_stops e_k s_k, |σ_j| ≤ σ̄_j, s_k ≤ 0 (upper stop), λ ≥ 0, caps,
// |τ_k| ≤ τ̄_k. ----

std::vector<Vector6d> SynergyWrenchVertices(const Case& c, const Eigen::VectorXd& limits, const Eigen::MatrixXd& S,
                                            const Eigen::VectorXd& efforts, const std::vector<int>& upper_stops,
                                            int edges, const WrenchConventions& conv, const std::vector<int>& mine) {
  const int nq = static_cast<int>(limits.size());
  const int nc = static_cast<int>(mine.size());
  const int nl = edges * nc;
  const int nz = static_cast<int>(S.cols());
  const int ns = static_cast<int>(upper_stops.size());
  const int n = nl + nz + ns;
  Eigen::MatrixXd tau = Eigen::MatrixXd::Zero(nq, nl);
  std::vector<Vector6d> w;
  for (int m = 0; m < nc; ++m) {
    const int i = mine[static_cast<std::size_t>(m)];
    const Eigen::Matrix3d R = ContactFrame(c.contacts[i]);
    for (int k = 0; k < edges; ++k) {
      const double th = 2.0 * M_PI * k / edges;
      const Eigen::Vector3d ek = R.col(2) + c.contacts[i].friction * (std::cos(th) * R.col(0) + std::sin(th) * R.col(1));
      Vector6d wk;
      wk << ek, (c.contacts[i].p_WC - conv.reference_point).cross(ek) / conv.torque_radius;
      w.push_back(wk);
      tau.col(m * edges + k) = c.jacobians[i].transpose() * ek;
    }
  }
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> rhs;
  auto add = [&](const Eigen::RowVectorXd& r, double b) {
    rows.push_back(r);
    rhs.push_back(b);
  };
  for (int j = 0; j < nl; ++j) add(-Eigen::RowVectorXd::Unit(n, j), 0.0);
  for (int i = 0; i < nc; ++i) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
    r.segment(i * edges, edges).setOnes();
    add(r, kCap);
  }
  for (int q = 0; q < nq; ++q) {
    Eigen::RowVectorXd r = Eigen::RowVectorXd::Zero(n);
    r.head(nl) = tau.row(q);
    add(r, limits[q]);
    add(-r, limits[q]);
  }
  for (int j = 0; j < nz; ++j) {
    add(Eigen::RowVectorXd::Unit(n, nl + j), efforts[j]);
    add(-Eigen::RowVectorXd::Unit(n, nl + j), efforts[j]);
  }
  for (int b = 0; b < ns; ++b) add(Eigen::RowVectorXd::Unit(n, nl + nz + b), 0.0);  // s ≤ 0
  Eigen::MatrixXd A_eq = Eigen::MatrixXd::Zero(nq, n);
  A_eq.leftCols(nl) = tau;
  A_eq.middleCols(nl, nz) = -S;
  for (int b = 0; b < ns; ++b) A_eq(upper_stops[b], nl + nz + b) = -1.0;
  return VertexWrenches(rows, rhs, A_eq, w, nl, n);
}

// GWS_S under synergies (each contact alone: its force polytope in (λ_i, σ, s), then the hull of the
// union of their wrench images) for 6 contacts on one finger, and the support function of two
// contacts together (their group's polytope) in random directions: equality rows (nz < 3 without a
// full-rank stop), effort rows and a one-sided stop row are all exercised.
TEST(StaticsSynergy, MatchesVertexEnumerationWithSynergiesAndStops) {
  const int edges = 3;
  const Eigen::VectorXd limits(Eigen::Vector3d(0.8, 1.0, 0.6));
  int positive = 0;
  for (const auto& [nz, stop] : {std::pair<int, bool>{2, false}, std::pair<int, bool>{1, true},
                                 std::pair<int, bool>{2, true}, std::pair<int, bool>{3, false}}) {
    std::mt19937 rng(22);
    const Eigen::MatrixXd S = RandomBasis(rng, 3).leftCols(nz);
    const Eigen::VectorXd e = EffortsFromJointLimits(S, limits);
    const Case c = RandomCase(rng, 1, 3, 6);  // one finger of 3 joints, 6 contacts
    HandStatics s = SynergyStatics(c, limits, S, e);
    const std::vector<int> stops = stop ? std::vector<int>{1} : std::vector<int>{};
    if (stop) {  // joint 1 at its upper stop: s ≤ 0 on e_1
      s.structure = Eigen::VectorXd::Unit(3, 1);
      s.structure_lower = Eigen::VectorXd::Constant(1, -kInf);
      s.structure_upper = Eigen::VectorXd::Zero(1);
    }
    const Grasp grasp = StaticsGrasp(c, s, edges);
    const double q = Q(grasp, WrenchSpace::kS);
    const WrenchConventions conv = ResolveConventions(grasp);
    std::vector<Vector6d> pts{Vector6d::Zero()};
    for (int i = 0; i < 6; ++i) {
      for (const Vector6d& v : SynergyWrenchVertices(c, limits, S, e, stops, edges, conv, {i})) pts.push_back(v);
    }
    const double ref = HullQ(pts);
    EXPECT_NEAR(q, ref, 1e-9 * std::max(ref, 1e-3)) << "nz " << nz << " stop " << stop;
    positive += ref > 0.0 ? 1 : 0;
    Grasp pair = grasp;
    pair.contacts.resize(2);
    pair.statics->jacobians.resize(2);
    pair.statics->contact_caps.conservativeResize(2);
    const WrenchSpaceModel ws = BuildWrenchSpace(pair, WrenchSpace::kU);
    const std::vector<Vector6d> verts = SynergyWrenchVertices(c, limits, S, e, stops, edges, conv, {0, 1});
    std::normal_distribution<double> g(0.0, 1.0);
    for (int t = 0; t < 20; ++t) {
      Vector6d u;
      for (int k = 0; k < 6; ++k) u[k] = g(rng);
      double h = 0.0;
      for (const Vector6d& v : verts) h = std::max(h, u.dot(v));
      Vector6d point;
      const double value = EvaluateSupport(ws, u, &point);
      EXPECT_GE(value, h * (1.0 - 1e-9) - 1e-12) << "certified upper bound, nz " << nz << " stop " << stop;
      EXPECT_NEAR(u.dot(point), h, 1e-9 * std::max(h, 1.0)) << "support point, nz " << nz << " stop " << stop;
      EXPECT_NEAR(value, h, 1e-7 * std::max(h, 1.0)) << "support value, nz " << nz << " stop " << stop;
    }
  }
  EXPECT_GE(positive, 1);  // not vacuous: some case in force closure
}

// An adaptive finger whose distal joints carry no contact: the tendon's torque on them has nothing to
// balance it, so the finger applies only forces its structure resists (Jᵀf = 0 on the contact
// joint). With those joints at their upper stops (s ≤ 0), the tendon can also squeeze (e ≥ 0): the
// set grows; a two-sided lock there (s free) contains the one-sided set.
TEST(StaticsSynergy, StopsLetAnAdaptiveFingerSqueeze) {
  int grew = 0;
  for (std::uint32_t seed : {31u, 32u, 33u, 34u}) {
    Case c = ForceClosureCase(seed, 3, 3, 2, 4);
    for (auto& J : c.jacobians) {  // contacts are moved by the first joint of their finger only
      for (int f = 0; f < 3; ++f) J.middleCols(3 * f + 1, 2).setZero();
    }
    const Eigen::VectorXd limits = Eigen::VectorXd::Constant(9, 1.0);
    HandStatics s = TendonStatics(c, limits, 2.0);
    const double without = Q(StaticsGrasp(c, s, 4), WrenchSpace::kU);
    s.structure = Eigen::MatrixXd::Zero(9, 6);
    for (int f = 0; f < 3; ++f) {
      s.structure(3 * f + 1, 2 * f) = 1.0;
      s.structure(3 * f + 2, 2 * f + 1) = 1.0;
    }
    s.structure_lower = Eigen::VectorXd::Constant(6, -kInf);
    s.structure_upper = Eigen::VectorXd::Zero(6);
    const double with = Q(StaticsGrasp(c, s, 4), WrenchSpace::kU);
    EXPECT_GE(with, without * (1.0 - 1e-9)) << "seed " << seed;
    grew += with > without * (1.0 + 1e-6) ? 1 : 0;
    s.structure_lower.resize(0);
    s.structure_upper.resize(0);
    EXPECT_GE(Q(StaticsGrasp(c, s, 4), WrenchSpace::kU), with * (1.0 - 1e-9)) << "seed " << seed;
  }
  EXPECT_GE(grew, 1);
}

TEST(StaticsSynergy, BadStructureBoundsNameTheField) {
  const Case c = ForceClosureCase(1u, 2, 2, 2, 4);
  HandStatics s = JointStatics(c, Eigen::VectorXd::Ones(4));
  s.structure = Eigen::VectorXd::Unit(4, 1);
  s.structure_lower = Eigen::VectorXd::Constant(2, 0.0);
  s.structure_upper = Eigen::VectorXd::Constant(2, 1.0);
  try {
    s.Validate(static_cast<int>(c.contacts.size()));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("statics.structure_lower/structure_upper"), std::string::npos) << e.what();
  }
  s.structure_lower = Eigen::VectorXd::Constant(1, 0.5);
  s.structure_upper = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_THROW(s.Validate(static_cast<int>(c.contacts.size())), InputError);
}

}  // namespace
}  // namespace graspq::quality
