// Adversarial inputs for Q_ε: near-degenerate wrench sets (σ6/σ1 swept from 1e-14 to 1e-6),
// collinear, coplanar and duplicated contacts, extreme length and force scales, torsional
// friction. Every case must end in `degenerate`, `not_force_closure` or a certified result with
// 0 ≤ lower ≤ upper — never an exception. Fast (well under a second of CPU per test), so it runs
// in CI and under the sanitizers. The exact-arithmetic oracle on small cases is in
// epsilon_exact_oracle_test.cc.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>

#include "graspq/common/error.h"
#include "graspq/quality/convex_hull.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/wrench_space.h"
#include "quality_test_util.h"

namespace graspq::quality {
namespace {

constexpr WrenchSpace kSpaces[] = {WrenchSpace::kS, WrenchSpace::kF, WrenchSpace::kU};

// The contract every result must meet.
void ExpectConsistent(const EpsilonResult& r, const std::string& what) {
  SCOPED_TRACE(what + ": status " + ToString(r.status));
  EXPECT_GE(r.lower, 0.0);
  EXPECT_GE(r.upper, r.lower);
  EXPECT_EQ(r.value, r.lower);
  if (r.status != EpsilonStatus::kForceClosure) {
    EXPECT_EQ(r.value, 0.0);
  } else {
    EXPECT_GT(r.lower, 0.0);
  }
  if (r.status == EpsilonStatus::kDegenerate || r.status == EpsilonStatus::kNotForceClosure) {
    ASSERT_TRUE(r.certificate.has_value());
    EXPECT_NEAR(r.certificate->norm(), 1.0, 1e-12);
  }
}

// Three to five contacts almost on a line (offsets off it of `offset` times the spread): the
// wrench set misses (to ~offset) the moment about the line.
Grasp NearCollinearGrasp(double offset, std::mt19937& rng, bool soft) {
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  const Eigen::Vector3d axis = testing::RandomUnit(rng);
  const Eigen::Vector3d across = axis.unitOrthogonal();
  const int nc = 3 + static_cast<int>(rng() % 3);
  Grasp g;
  for (int i = 0; i < nc; ++i) {
    Contact c;
    c.p_WC = Eigen::Vector3d(0.1, 0.2, -0.1) + 0.05 * uni(rng) * axis +
             0.05 * offset * uni(rng) * across;
    c.n_WC = (testing::RandomUnit(rng) - 0.9 * axis * axis.dot(testing::RandomUnit(rng)))
                 .normalized();
    c.friction = 0.3 + 0.5 * (uni(rng) + 1.0) / 2.0;
    if (soft) {
      c.model = ContactModel::kSoftFinger;
      c.torsional_friction = 0.002;
    }
    g.contacts.push_back(c);
  }
  g.actuation = Eigen::MatrixXd::Ones(1, nc);
  return g;
}

// The issue's measurement: seeded near-collinear grasps used to exit with "invariant 'round <
// 24' failed". Now every one ends in a status.
TEST(EpsilonAdversarial, NearCollinearContactsNeverThrow) {
  std::mt19937 rng(500);
  int degenerate = 0, certified = 0;
  for (int i = 0; i < 120; ++i) {
    const double offset = std::pow(10.0, -6.0 - 8.0 * (i % 9) / 8.0);  // 1e-6 … 1e-14
    Grasp g = NearCollinearGrasp(offset, rng, i % 4 == 3);
    g.cone.model = i % 2 == 0 ? ConeModel::kLinear : ConeModel::kExact;
    g.cone.edges = 4 + i % 5;
    for (WrenchSpace space : kSpaces) {
      const std::string what = "case " + std::to_string(i) + " " + MeasureName(space);
      EpsilonResult r;
      ASSERT_NO_THROW(r = ComputeEpsilon(g, space)) << what;
      ExpectConsistent(r, what);
      degenerate += r.status == EpsilonStatus::kDegenerate;
      certified += r.status == EpsilonStatus::kForceClosure;
    }
  }
  EXPECT_GT(degenerate, 0);
}

// A force-closure grasp whose wrench set is squeezed along one wrench direction: scale one
// component of every cone vertex by t. σ6/σ1 of the spanning set is ~t; Q shrinks with t. Sweeps
// t across both former tolerances (1e-10 rank, 1e-9 initial polytope) from 1e-14 to 1e-6.
TEST(EpsilonAdversarial, SqueezedWrenchSetSweep) {
  std::mt19937 rng(3);
  testing::RandomGraspSpec spec;
  spec.contacts = 5;
  spec.normal_noise = 0.05;
  spec.min_friction = 0.6;
  WrenchSpaceModel full;
  for (int attempt = 0; attempt < 20; ++attempt) {  // the first force-closure grasp of the seed
    Grasp base = testing::RandomGrasp(spec, rng);
    base.cone.edges = 6;
    full = BuildWrenchSpace(base, WrenchSpace::kF);
    if (ComputeEpsilon(full).status == EpsilonStatus::kForceClosure) break;
  }
  ASSERT_EQ(ComputeEpsilon(full).status, EpsilonStatus::kForceClosure);
  const Vector6d squeeze = Vector6d(1, -2, 0.5, 3, 1, -1).normalized();
  const Matrix6d P = Matrix6d::Identity() - squeeze * squeeze.transpose();
  for (int e = 0; e <= 32; ++e) {
    const double t = std::pow(10.0, -14.0 + 0.25 * e);  // 1e-14 … 1e-6
    WrenchSpaceModel model = full;
    for (ContactWrenchSet& c : model.contacts) {
      c.vertices = (P * c.vertices + t * squeeze * (squeeze.transpose() * c.vertices)).eval();
    }
    const std::string what = "t = " + std::to_string(t);
    EpsilonResult r;
    ASSERT_NO_THROW(r = ComputeEpsilon(model)) << what;
    ExpectConsistent(r, what);
    // Q ≤ the width along the squeezed direction, which is ≤ 2·t·scale.
    EXPECT_LE(r.lower, 2.0 * t * model.scale) << what;
    if (t <= 1e-12) {
      EXPECT_EQ(r.status, EpsilonStatus::kDegenerate) << what;
    }
  }
}

TEST(EpsilonAdversarial, CoplanarAndDuplicatedContacts) {
  // Four hard contacts in one plane with normals in the plane (a square): coplanar contacts; the
  // result must be consistent whatever its status.
  Grasp g;
  for (int i = 0; i < 4; ++i) {
    const double a = M_PI / 2 * i;
    Contact c;
    c.p_WC = 0.04 * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    c.n_WC = -c.p_WC.normalized();
    c.friction = 0.4;
    g.contacts.push_back(c);
  }
  g.actuation = Eigen::MatrixXd::Ones(2, 4);
  // Fixed conventions: the defaults (contact centroid, farthest contact) move with duplicates.
  g.reference_point = Eigen::Vector3d::Zero();
  g.torque_radius = 0.04;
  for (WrenchSpace space : kSpaces) {
    ExpectConsistent(ComputeEpsilon(g, space), std::string("coplanar ") + MeasureName(space));
  }
  // Duplicating a contact leaves GWS_S unchanged and can only enlarge GWS_F (a Minkowski summand
  // that contains the origin).
  Grasp dup = g;
  dup.contacts.push_back(g.contacts[1]);
  dup.contacts.push_back(g.contacts[1]);
  dup.actuation = Eigen::MatrixXd::Ones(2, 6);
  const EpsilonResult s = ComputeEpsilon(g, WrenchSpace::kS);
  const EpsilonResult s_dup = ComputeEpsilon(dup, WrenchSpace::kS);
  ExpectConsistent(s_dup, "duplicated S");
  EXPECT_LE(s_dup.lower, s.upper);
  EXPECT_LE(s.lower, s_dup.upper);
  const EpsilonResult f = ComputeEpsilon(g, WrenchSpace::kF);
  const EpsilonResult f_dup = ComputeEpsilon(dup, WrenchSpace::kF);
  ExpectConsistent(f_dup, "duplicated F");
  EXPECT_GE(f_dup.upper, f.lower);
  // All contacts at one point: rank ≤ 3 → degenerate.
  Grasp same = g;
  for (Contact& c : same.contacts) c.p_WC = g.contacts[0].p_WC;
  same.torque_radius = 0.04;
  const EpsilonResult r = ComputeEpsilon(same, WrenchSpace::kF);
  EXPECT_EQ(r.status, EpsilonStatus::kDegenerate);
  ExpectConsistent(r, "coincident");
}

// Q scales linearly with the forces and is invariant to the length unit (the default torque radius
// scales with it); the certified bounds keep their order at every scale.
TEST(EpsilonAdversarial, ExtremeScales) {
  std::mt19937 rng(17);
  testing::RandomGraspSpec spec;
  spec.contacts = 4;
  spec.normal_noise = 0.1;
  const Grasp base = testing::RandomGrasp(spec, rng);
  for (ConeModel cone : {ConeModel::kLinear, ConeModel::kExact}) {
    Grasp b = base;
    b.cone.model = cone;
    const EpsilonResult ref = ComputeEpsilon(b, WrenchSpace::kF);
    ASSERT_EQ(ref.status, EpsilonStatus::kForceClosure);
    for (double length : {1e-6, 1e-3, 1.0, 1e3}) {
      for (double force : {1e-3, 1.0, 1e5}) {
        Grasp g = b;
        for (Contact& c : g.contacts) {
          c.p_WC *= length;
          c.max_force *= force;
        }
        const std::string what = ToString(cone) + std::string(" ") + std::to_string(length) +
                                 " m, " + std::to_string(force) + " N";
        const EpsilonResult r = ComputeEpsilon(g, WrenchSpace::kF);
        ExpectConsistent(r, what);
        ASSERT_EQ(r.status, EpsilonStatus::kForceClosure) << what;
        // Both are certified brackets of the same scaled value: the intervals must overlap.
        EXPECT_LE(r.lower, force * ref.upper * (1 + 1e-12)) << what;
        EXPECT_GE(r.upper, force * ref.lower * (1 - 1e-12)) << what;
      }
    }
  }
}

// Soft fingers: a linear cone is inscribed in the exact one (edges on its boundary, torsion ±γ f_n
// at each edge), so Q_linear ≤ Q_exact: the certified bounds must agree with that.
TEST(EpsilonAdversarial, TorsionalFrictionLinearBelowExact) {
  std::mt19937 rng(29);
  for (int i = 0; i < 12; ++i) {
    testing::RandomGraspSpec spec;
    spec.contacts = 2 + i % 3;
    Grasp g = testing::RandomGrasp(spec, rng);
    for (Contact& c : g.contacts) {
      c.model = ContactModel::kSoftFinger;
      c.torsional_friction = 0.001 * (1 + i % 4);
    }
    if (i % 2 == 1) g.force_bound = ForceBound::kMagnitude;
    g.cone.edges = 5;
    for (WrenchSpace space : {WrenchSpace::kS, WrenchSpace::kF}) {
      Grasp lin = g, ex = g;
      ex.cone.model = ConeModel::kExact;
      const EpsilonResult rl = ComputeEpsilon(lin, space);
      const EpsilonResult re = ComputeEpsilon(ex, space);
      const std::string what = "case " + std::to_string(i) + " " + MeasureName(space);
      ExpectConsistent(rl, what + " linear");
      ExpectConsistent(re, what + " exact");
      EXPECT_LE(rl.lower, re.upper) << what;
    }
  }
}

TEST(EpsilonAdversarial, BoundsOutOfOrderAreReportedWithTheCase) {
  std::mt19937 rng(1);
  const Grasp g = testing::RandomGrasp({}, rng);
  const WrenchSpaceModel model = BuildWrenchSpace(g, WrenchSpace::kF);
  EXPECT_NO_THROW(CheckCertifiedBounds(1.0, 1.0, model, {}));
  try {
    CheckCertifiedBounds(0.30000000000000004, 0.3, model, {});
    FAIL() << "no exception";
  } catch (const InternalError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("out of order"), std::string::npos) << m;
    EXPECT_NE(m.find("0.30000000000000004"), std::string::npos) << m;  // full precision
    EXPECT_NE(m.find("force_map"), std::string::npos) << m;            // the whole case
  }
}

// The vertex-recomputed facet offset is a lower bound on the exact distance, whatever plane qhull
// fitted: a 6-cube [−1, 1]^6 with many points pushed inward from its faces by ≤ 1e-12 (nearly
// coplanar: qhull merges facets) has inradius exactly 1 about the origin.
TEST(EpsilonAdversarial, CertifiedInradiusOfMergedHullIsBelowTheExactOne) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(0.0, 1e-12);
  std::vector<Eigen::VectorXd> pts;
  for (int corner = 0; corner < 64; ++corner) {
    Eigen::VectorXd p(6);
    for (int k = 0; k < 6; ++k) p[k] = (corner >> k) & 1 ? 1.0 : -1.0;
    pts.push_back(p);
  }
  for (int i = 0; i < 600; ++i) {
    Eigen::VectorXd p(6);
    for (int k = 0; k < 6; ++k) p[k] = uni(rng);
    const int face = static_cast<int>(rng() % 6);
    const double sign = rng() % 2 ? 1.0 : -1.0;
    p[face] = sign * (1.0 - depth(rng));
    pts.push_back(p);
  }
  Eigen::MatrixXd M(6, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) M.col(static_cast<Eigen::Index>(i)) = pts[i];
  const HullSummary s = ComputeHull(M);
  EXPECT_LE(s.certified_inradius, 1.0);
  EXPECT_GT(s.certified_inradius, 1.0 - 1e-11);
  // A facet's bound is below the smallest n·v of its vertices (a tilted normal counts).
  const double n[2] = {1.0, 1e-3};
  const double v[4] = {1.0, 0.0, 1.0, -1.0};  // two vertices: (1, 0), (1, −1)
  const double exact = (1.0 - 1e-3) / std::sqrt(1.0 + 1e-6);
  const double bound = VertexOffsetBound(n, v, 2, 2);
  EXPECT_LE(bound, exact);
  EXPECT_GT(bound, exact * (1 - 1e-14));
}


// ---- qhull QH6271 "wide merge" (issue 11's seeded fuzz) -------------------------------------------
// The family of tests/data/qhull_wide_merge_exact_cone.json: 3 contacts spread over 1e-3 … 4e2 m,
// μ = 100, exact cones, force bounds over five orders of magnitude. qhull (with Q12) can still stop
// with a QH6271 topology error while a support point is added; the inner polytope is then rebuilt (or the
// point skipped), so a result stays certified. The contract checked here: every case gives a consistent
// certified result, or (if a rebuild of points qhull hulled before failed) an InternalError naming qhull
// with every hull point at 17 digits (a reproducer) — never another exception type, a crash, or
// lower > upper.
Grasp WideMergeFamilyGrasp(std::mt19937& rng) {
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double spread[3] = {1e-3, 1e2, 4e2};
  Grasp g;
  for (int i = 0; i < 3; ++i) {
    Contact c;
    c.p_WC = spread[i] * (Eigen::Vector3d(1.0, 0.1, 1.2) + 0.3 * testing::RandomUnit(rng));
    c.n_WC = testing::RandomUnit(rng);
    c.friction = 100.0;
    c.max_force = std::pow(10.0, -0.2 + 4.6 * uni(rng));  // 0.6 … 2.5e4 N
    g.contacts.push_back(c);
  }
  g.cone.model = ConeModel::kExact;
  return g;
}

void ExpectQhullReproducer(const InternalError& e, const std::string& what) {
  const std::string m = e.what();
  EXPECT_NE(m.find("qhull failed"), std::string::npos) << what << ": " << m;
  EXPECT_NE(m.find("points in 6-D"), std::string::npos) << what << ": " << m;
}

TEST(EpsilonAdversarial, QhullWideMergeFamilyIsCertifiedOrReportedWithTheCase) {
  std::mt19937 rng(6271);
  int failures = 0, results = 0;
  for (int k = 0; k < 4; ++k) {  // GWS_F of these costs ~0.3 s CPU each: keep the count small
    const Grasp g = WideMergeFamilyGrasp(rng);
    for (WrenchSpace space : {WrenchSpace::kF}) {
      const std::string what = "case " + std::to_string(k) + " " + ToString(space);
      try {
        ExpectConsistent(ComputeEpsilon(g, space), what);
        ++results;
      } catch (const InternalError& e) {
        ExpectQhullReproducer(e, what);
        ++failures;
      }
    }
  }
  EXPECT_EQ(results, 4);  // since the hull rebuild, every seeded case is certified
  EXPECT_EQ(failures, 0);
}

// The fixture itself (found by the fuzz). qhull stops with QH6271 while growing GWS_F's inner polytope; the
// polytope is rebuilt (docs/measures.md, "When qhull fails while the polytope grows") and the result is
// certified. Independent check: linear cones with m edges inscribed in the exact cone (μ) and circumscribed
// about it (μ / cos(π/m)) give GWS_F ⊆ exact ⊆ GWS_F', so Q_inscribed ≤ Q_exact ≤ Q_circumscribed.
TEST(EpsilonAdversarial, QhullWideMergeFixtureIsCertifiedAfterAHullRebuild) {
  std::ifstream in(std::string(GRASPQ_TEST_DATA_DIR) + "/qhull_wide_merge_exact_cone.json");
  ASSERT_TRUE(in) << "tests/data/qhull_wide_merge_exact_cone.json";
  const nlohmann::json j = nlohmann::json::parse(in);
  Grasp g;
  for (const auto& jc : j.at("contacts")) {
    Contact c;
    for (int k = 0; k < 3; ++k) {
      c.p_WC[k] = jc.at("position")[k].get<double>();
      c.n_WC[k] = jc.at("normal")[k].get<double>();
    }
    c.friction = jc.at("friction").get<double>();
    c.max_force = jc.at("max_force").get<double>();
    g.contacts.push_back(c);
  }
  g.cone.model = ConeModel::kExact;
  ExpectConsistent(ComputeEpsilon(g, WrenchSpace::kS), "fixture S");
  const EpsilonResult f = ComputeEpsilon(g, WrenchSpace::kF);
  ExpectConsistent(f, "fixture F");
  ASSERT_EQ(f.status, EpsilonStatus::kForceClosure);
  EXPECT_GT(f.hull_rebuilds, 0) << "qhull no longer fails on the fixture: the rebuild path needs another case";
  EXPECT_TRUE(f.converged);
  constexpr int kEdges = 64;
  Grasp inscribed = g, circumscribed = g;
  inscribed.cone = circumscribed.cone = ConeOptions{};
  inscribed.cone.model = circumscribed.cone.model = ConeModel::kLinear;
  inscribed.cone.edges = circumscribed.cone.edges = kEdges;
  for (Contact& c : circumscribed.contacts) c.friction /= std::cos(M_PI / kEdges);
  const EpsilonResult qi = ComputeEpsilon(inscribed, WrenchSpace::kF);
  const EpsilonResult qc = ComputeEpsilon(circumscribed, WrenchSpace::kF);
  EXPECT_LE(qi.lower, f.upper);
  EXPECT_LE(f.lower, qc.upper);
  EXPECT_GT(f.lower, 0.99 * qi.lower);  // and tight: within the cones' own gap (0.1 % here)
}

}  // namespace
}  // namespace graspq::quality
