// Exact-arithmetic oracle for Q_ε: on small linear-cone grasps the wrench space is the convex hull
// of finitely many points, whose coordinates are sums of products of doubles (the model's cone
// vertices and group weights) and so exact rationals. CGAL's d-dimensional convex hull with an
// exact rational kernel (Cartesian_d<Gmpq>) gives every facet hyperplane exactly, hence Q² exactly
// as min over facets of offset² / ‖normal‖². Every case checks that ComputeEpsilon's certified
// bounds bracket it: lower ≤ Q ≤ upper, and that `degenerate` / `not_force_closure` agree with the
// exact hull (no ball when the exact hull is flat or misses the origin's neighbourhood).
//
// This is the only CGAL translation unit of the quality tests (CGAL costs ~45 s and 1.6 GB to
// compile). The cases are GWS_S of ≤ 4 contacts (≤ 25 points in 6-D), so the suite runs in seconds,
// also under the sanitizers: CGAL's exact 6-D hull of GWS_F's 64 Minkowski points of 3 contacts
// already takes ~30 s, and GWS_F / GWS_U are compared with the explicit method in epsilon_test.cc.
#include <gtest/gtest.h>

#include <CGAL/Cartesian_d.h>
// Convex_hull_d is deprecated (CGAL 5.5) in favour of the Triangulation package, which builds a full
// triangulation of the hull to get at its facets; Convex_hull_d gives the facets' exact hyperplanes
// directly and stays in CGAL 5.x, so this oracle keeps it and silences only its header's #warning.
#define CGAL_NO_DEPRECATION_WARNINGS
#include <CGAL/Convex_hull_d.h>
#undef CGAL_NO_DEPRECATION_WARNINGS
#include <CGAL/Gmpq.h>

#include <Eigen/Geometry>
#include <random>
#include <string>
#include <vector>

#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp.h"
#include "graspq/quality/wrench_space.h"
#include "quality_test_util.h"

namespace graspq::quality {
namespace {

using FT = CGAL::Gmpq;
using Kernel = CGAL::Cartesian_d<FT>;
using Hull = CGAL::Convex_hull_d<Kernel>;
using Point = Kernel::Point_d;
using ExactWrench = std::vector<FT>;  // 6 coordinates

// The points whose convex hull is the model's GWS, in exact arithmetic: per group the origin and
// the weighted cone vertices of its contacts; the GWS is the Minkowski sum of the groups' hulls,
// i.e. the hull of every sum of one point per group.
std::vector<ExactWrench> ExactGwsPoints(const WrenchSpaceModel& model) {
  std::vector<ExactWrench> sums{ExactWrench(6, FT(0))};
  for (const ActuatorGroup& g : model.groups) {
    std::vector<ExactWrench> group{ExactWrench(6, FT(0))};
    for (std::size_t a = 0; a < g.contacts.size(); ++a) {
      const Matrix6Xd& v = model.contacts[g.contacts[a]].vertices;
      for (Eigen::Index k = 0; k < v.cols(); ++k) {
        ExactWrench w(6);
        for (int i = 0; i < 6; ++i) w[i] = FT(g.weights[a]) * FT(v(i, k));
        group.push_back(w);
      }
    }
    std::vector<ExactWrench> next;
    for (const ExactWrench& s : sums) {
      for (const ExactWrench& p : group) {
        ExactWrench t(6);
        for (int i = 0; i < 6; ++i) t[i] = s[i] + p[i];
        next.push_back(t);
      }
    }
    sums = std::move(next);
  }
  return sums;
}

struct ExactQ {
  int dimension = 0;       // affine dimension of the GWS
  bool interior = false;   // origin strictly inside (force closure)
  FT q_squared = FT(0);    // Q² (0 unless interior)
};

ExactQ ExactEpsilon(const WrenchSpaceModel& model) {
  Hull hull(6);
  for (const ExactWrench& w : ExactGwsPoints(model)) hull.insert(Point(6, w.begin(), w.end()));
  ExactQ out;
  out.dimension = hull.current_dimension();
  if (out.dimension < 6) return out;
  const std::vector<FT> zero(6, FT(0));
  const Point origin(6, zero.begin(), zero.end());
  bool first = true;
  out.interior = true;
  for (auto f = hull.facets_begin(); f != hull.facets_end(); ++f) {
    const Kernel::Hyperplane_d h = hull.hyperplane_supporting(f);  // hull on the negative side
    if (!h.has_on_negative_side(origin)) {
      out.interior = false;
      out.q_squared = FT(0);
      return out;
    }
    FT norm2(0);
    for (int i = 0; i < 6; ++i) norm2 += h.coefficient(i) * h.coefficient(i);
    const FT d2 = h.coefficient(6) * h.coefficient(6) / norm2;
    if (first || d2 < out.q_squared) out.q_squared = d2;
    first = false;
  }
  return out;
}

// Checks lower ≤ Q ≤ upper exactly (squares of non-negative values compared as rationals).
void ExpectBracketed(const Grasp& grasp, WrenchSpace space, const std::string& name) {
  const WrenchSpaceModel model = BuildWrenchSpace(grasp, space);
  const EpsilonResult r = ComputeEpsilon(model);
  const ExactQ exact = ExactEpsilon(model);
  SCOPED_TRACE(name + " " + ToString(space) + ": status " + ToString(r.status) + ", lower " +
               std::to_string(r.lower) + ", upper " + std::to_string(r.upper) + ", exact Q^2 " +
               std::to_string(CGAL::to_double(exact.q_squared)) + ", dim " +
               std::to_string(exact.dimension));
  ASSERT_GE(r.lower, 0.0);
  ASSERT_GE(r.upper, r.lower);
  EXPECT_LE(FT(r.lower) * FT(r.lower), exact.q_squared) << "lower bound above the exact Q";
  // Q ≤ upper; for not_force_closure / degenerate (Q = 0 to tolerance) the certified bound is the
  // certificate's support plus the rounding allowance.
  const double bound = r.status == EpsilonStatus::kNotForceClosure ||
                               r.status == EpsilonStatus::kDegenerate
                           ? std::max(0.0, r.certificate_support + r.rounding_allowance)
                           : r.upper;
  EXPECT_LE(exact.q_squared, FT(bound) * FT(bound)) << "upper bound below the exact Q";
  if (r.status == EpsilonStatus::kForceClosure) {
    EXPECT_TRUE(exact.interior) << "force closure reported, but the exact hull has no interior "
                                   "ball about the origin";
  }
  if (exact.interior && r.status == EpsilonStatus::kForceClosure) {
    // The bounds are certified to the reported tolerance: close to the exact value.
    const double q = std::sqrt(CGAL::to_double(exact.q_squared));
    EXPECT_LE(r.upper - r.lower, r.relative_tolerance * r.upper + 4.0 * r.rounding_allowance);
    EXPECT_NEAR(r.lower, q, 1e-8 * q + 1e-12);
  }
}

Grasp WithCone(Grasp g, int edges, ForceBound bound) {
  g.cone.model = ConeModel::kLinear;
  g.cone.edges = edges;
  g.force_bound = bound;
  return g;
}

TEST(EpsilonExactOracle, RandomSmallGraspsAreBracketed) {
  std::mt19937 rng(20261217);
  for (int trial = 0; trial < 6; ++trial) {
    testing::RandomGraspSpec spec;
    spec.contacts = 3 + trial % 2;
    Grasp g = WithCone(testing::RandomGrasp(spec, rng), 3,
                       trial % 3 == 0 ? ForceBound::kMagnitude : ForceBound::kNormal);
    ExpectBracketed(g, WrenchSpace::kS, "random " + std::to_string(trial));
  }
}

TEST(EpsilonExactOracle, SoftFingersAreBracketed) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 3; ++trial) {
    testing::RandomGraspSpec spec;
    spec.contacts = 2 + trial % 2;
    Grasp g = WithCone(testing::RandomGrasp(spec, rng), 3, ForceBound::kNormal);
    for (Contact& c : g.contacts) {
      c.model = ContactModel::kSoftFinger;
      c.torsional_friction = 0.01;
    }
    ExpectBracketed(g, WrenchSpace::kS, "soft " + std::to_string(trial));
  }
}

// Near-collinear and near-coplanar contacts: the exact hull is thin (or flat); graspq must say
// degenerate / not force closure, or give bounds that bracket the exact value.
TEST(EpsilonExactOracle, NearDegenerateGraspsAreBracketed) {
  for (double offset : {1e-3, 1e-6, 1e-9, 1e-12, 0.0}) {
    Grasp g;
    const Eigen::Vector3d dirs[4] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}};
    for (int i = 0; i < 4; ++i) {
      Contact c;
      // Four contacts around a square in the x-y plane, one lifted by `offset`: coplanar at 0.
      c.p_WC = 0.05 * dirs[i] + Eigen::Vector3d(0, 0, i == 0 ? offset : 0.0);
      c.n_WC = -dirs[i];
      c.friction = 0.5;
      g.contacts.push_back(c);
    }
    g = WithCone(g, 4, ForceBound::kNormal);
    ExpectBracketed(g, WrenchSpace::kS, "coplanar offset " + std::to_string(offset));
  }
  for (double offset : {1e-4, 1e-7, 1e-10, 0.0}) {
    Grasp g;
    for (int i = 0; i < 3; ++i) {
      Contact c;
      // Three contacts almost on the x axis with normals across it.
      c.p_WC = Eigen::Vector3d(0.03 * i, i == 1 ? offset : 0.0, 0.0);
      const double angle = 2.0 * M_PI * i / 3.0;
      c.n_WC = Eigen::Vector3d(0.0, std::cos(angle), std::sin(angle));
      c.friction = 0.6;
      g.contacts.push_back(c);
    }
    g = WithCone(g, 3, ForceBound::kNormal);
    ExpectBracketed(g, WrenchSpace::kS, "collinear offset " + std::to_string(offset));
  }
}

TEST(EpsilonExactOracle, DuplicatedContactsAndExtremeScalesAreBracketed) {
  std::mt19937 rng(11);
  testing::RandomGraspSpec spec;
  spec.contacts = 3;
  spec.normal_noise = 0.1;
  const Grasp base = WithCone(testing::RandomGrasp(spec, rng), 3, ForceBound::kNormal);
  Grasp dup = base;
  dup.contacts.push_back(base.contacts[0]);
  ExpectBracketed(dup, WrenchSpace::kS, "duplicated contact");
  for (double length : {1e-6, 1e3}) {
    for (double force : {1e-3, 1e5}) {
      Grasp g = base;
      for (Contact& c : g.contacts) {
        c.p_WC *= length;
        c.max_force *= force;
      }
      ExpectBracketed(g, WrenchSpace::kS,
                      "scaled " + std::to_string(length) + " m, " + std::to_string(force) + " N");
    }
  }
}

}  // namespace
}  // namespace graspq::quality
