#include "graspq/kinematics/validation.h"

#include <gtest/gtest.h>

#include "test_util.h"

namespace graspq::kinematics {
namespace {

int CountWarnings(const std::vector<ValidationIssue>& issues, const std::string& where = "") {
  int n = 0;
  for (const auto& i : issues) {
    if (i.severity == Severity::kWarning && (where.empty() || i.where == where)) ++n;
  }
  return n;
}

TEST(ValidateHand, BundledHandsAreClean) {
  for (const char* name : {"anthropomorphic20", "adaptive_gripper_3f", "barrett_like", "parallel_jaw"}) {
    const auto issues = ValidateHand(testing::LoadBundled(name));
    EXPECT_EQ(CountWarnings(issues), 0) << name;
    ASSERT_FALSE(issues.empty());
    EXPECT_EQ(issues[0].where, "hand");
  }
}

TEST(ValidateHand, ReportsUndrivenJointsAndMissingSidecar) {
  // The SoftHand-like hand's middle ab/adduction is passive (ratio 0).
  const auto soft = ValidateHand(testing::LoadBundled("softhand_like"));
  EXPECT_EQ(CountWarnings(soft), 1);
  EXPECT_EQ(CountWarnings(soft, "joint middle_j1"), 1);
  // Without the sidecar: a warning about the defaults.
  const auto dir = testing::FreshDir("validate");
  const std::string urdf = testing::WriteFile(dir / "h.urdf", testing::ReadFile(testing::HandPath("barrett_like")));
  const auto issues = ValidateHand(LoadHand(urdf));
  EXPECT_EQ(CountWarnings(issues, "sidecar"), 1);
}

}  // namespace
}  // namespace graspq::kinematics
