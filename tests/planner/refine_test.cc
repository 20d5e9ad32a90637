#include "graspq/planner/refine.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::planner {
namespace {

TEST(MaximizeInBox, FindsTheMaximumOfAConcaveQuadraticWithEveryAlgorithm) {
  const Eigen::Vector3d peak(0.3, -0.2, 0.1);
  auto f = [&](const Eigen::VectorXd& x) { return 2.0 - (x - peak).squaredNorm(); };
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, -1), hi = Eigen::VectorXd::Constant(3, 1);
  for (RefineAlgorithm a : {RefineAlgorithm::kSbplx, RefineAlgorithm::kBobyqa, RefineAlgorithm::kCobyla,
                            RefineAlgorithm::kNelderMead}) {
    SCOPED_TRACE(RefineAlgorithmName(a));
    RefineOptions o;
    o.algorithm = a;
    o.max_evaluations = 400;
    o.xtol_rel = 1e-8;
    const RefineResult r = MaximizeInBox(f, Eigen::VectorXd::Zero(3), lo, hi, Eigen::VectorXd::Constant(3, 0.25), o);
    EXPECT_NEAR(r.value, 2.0, 1e-5);
    EXPECT_LT((r.x - peak).norm(), 5e-3);
    EXPECT_NEAR(r.initial_value, 2.0 - peak.squaredNorm(), 1e-15);
    EXPECT_LE(r.evaluations, 400);
  }
}

TEST(MaximizeInBox, StaysInTheBoxAndRespectsTheEvaluationBudget) {
  int calls = 0;
  auto f = [&](const Eigen::VectorXd& x) {
    ++calls;
    EXPECT_GE(x.minCoeff(), -0.5 - 1e-12);
    EXPECT_LE(x.maxCoeff(), 0.5 + 1e-12);
    return x.sum();  // maximum at the upper corner
  };
  RefineOptions o;
  o.max_evaluations = 25;
  const RefineResult r = MaximizeInBox(f, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Constant(2, -0.5),
                                       Eigen::VectorXd::Constant(2, 0.5), Eigen::VectorXd::Constant(2, 0.2), o);
  EXPECT_LE(calls, 25);
  EXPECT_EQ(r.evaluations, calls);
  EXPECT_GT(r.value, 0.5);  // improved on x0 = 0
}

TEST(MaximizeInBox, IsDeterministicAndTreatsNonFiniteValuesAsMinusInfinity) {
  auto f = [](const Eigen::VectorXd& x) {
    return x[0] > 0.2 ? std::numeric_limits<double>::quiet_NaN() : -(x[0] - 0.1) * (x[0] - 0.1);
  };
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(1, -1), hi = Eigen::VectorXd::Constant(1, 1);
  const RefineResult a = MaximizeInBox(f, Eigen::VectorXd::Zero(1), lo, hi, Eigen::VectorXd::Constant(1, 0.3));
  const RefineResult b = MaximizeInBox(f, Eigen::VectorXd::Zero(1), lo, hi, Eigen::VectorXd::Constant(1, 0.3));
  EXPECT_EQ(a.x[0], b.x[0]);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_TRUE(std::isfinite(a.value));
  EXPECT_LE(a.x[0], 0.2);
}

TEST(MaximizeInBox, RethrowsObjectiveExceptionsAndRejectsBadInput) {
  auto boom = [](const Eigen::VectorXd& x) -> double {
    if (x[0] != 0) throw std::runtime_error("boom");
    return 0;
  };
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(1), one = Eigen::VectorXd::Ones(1);
  EXPECT_THROW(MaximizeInBox(boom, z, -one, one, one), std::runtime_error);
  auto f = [](const Eigen::VectorXd&) { return 0.0; };
  EXPECT_THROW(MaximizeInBox(f, z, one, -one, one), InputError);                      // empty box
  EXPECT_THROW(MaximizeInBox(f, z, -one, one, Eigen::VectorXd::Zero(1)), InputError);  // zero step
  EXPECT_THROW(MaximizeInBox(f, z, -Eigen::VectorXd::Ones(2), one, one), InputError);  // sizes
  RefineOptions bad;
  bad.max_evaluations = 0;
  EXPECT_THROW(bad.Validate(), InputError);
  EXPECT_EQ(ParseRefineAlgorithm("bobyqa"), RefineAlgorithm::kBobyqa);
  EXPECT_THROW(ParseRefineAlgorithm("lbfgs"), InputError);
}

}  // namespace
}  // namespace graspq::planner
