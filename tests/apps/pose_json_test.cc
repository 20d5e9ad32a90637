#include "io/pose_json.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::app {
namespace {

using nlohmann::json;

/// A pose as graspq writes it: position, quaternion (w, x, y, z) and the 4×4 matrix of the same transform.
json Written(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  json m = json::array();
  for (int r = 0; r < 4; ++r) m.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  return {{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"matrix", m}};
}

Eigen::Isometry3d SomePose() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  X.translation() = Eigen::Vector3d(0.012, -0.34, 0.156);
  return X;
}

// What graspq writes reads back bit for bit (the matrix is taken as written), which a quaternion alone
// cannot give: this is what lets `graspq rank` hand plan poses to `graspq simulate` unchanged.
TEST(ReadPose, GraspqsOwnOutputReadsBackExactly) {
  const Eigen::Isometry3d X = SomePose();
  EXPECT_EQ(ReadPose(Written(X), "pose").matrix(), X.matrix());
  json q_only = Written(X);
  q_only.erase("matrix");
  const Eigen::Isometry3d Xq = ReadPose(q_only, "pose");
  EXPECT_LT((Xq.matrix() - X.matrix()).norm(), 1e-14);
}

TEST(ReadPose, EachFormAloneAndTheRosQuaternionOrder) {
  const Eigen::Isometry3d X = SomePose();
  const json w = Written(X);
  EXPECT_EQ(ReadPose({{"matrix", w["matrix"]}}, "pose").matrix(), X.matrix());
  const Eigen::Quaterniond q(X.linear());
  const json ros = {{"position", w["position"]}, {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
  EXPECT_LT((ReadPose(ros, "pose").matrix() - X.matrix()).norm(), 1e-14);
  // Position alone: no rotation.
  const Eigen::Isometry3d P = ReadPose({{"position", {1, 2, 3}}}, "pose");
  EXPECT_EQ(P.linear(), Eigen::Matrix3d::Identity());
  EXPECT_EQ(P.translation(), Eigen::Vector3d(1, 2, 3));
}

TEST(ReadPose, DisagreeingOrMalformedFieldsAreNamed) {
  const json w = Written(SomePose());
  auto message = [](const json& j) {
    try {
      ReadPose(j, "c[3].wrist_pose");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  json bad = w;
  bad["matrix"][0][3] = 0.5;  // another translation
  EXPECT_NE(message(bad).find("matrix and position give different translations"), std::string::npos) << message(bad);
  bad = w;
  bad["quaternion_wxyz"] = {1, 0, 0, 0};
  EXPECT_NE(message(bad).find("matrix and quaternion give different rotations"), std::string::npos);
  bad = w;
  bad["matrix"][0][0] = 2.0;
  EXPECT_NE(message(bad).find("c[3].wrist_pose.matrix: the rotation block is not a rotation"), std::string::npos);
  EXPECT_NE(message({{"quaternion_wxyz", {0, 0, 0, 0}}}).find("zero quaternion"), std::string::npos);
  EXPECT_NE(message({{"position", {1, 2}}}).find("c[3].wrist_pose.position: expected 3 numbers"), std::string::npos);
  EXPECT_NE(message(json::object()).find("expected \"position\"/\"quaternion_wxyz\" or \"matrix\""), std::string::npos);
  EXPECT_NE(message(json::array()).find("c[3].wrist_pose: expected"), std::string::npos);
}

}  // namespace
}  // namespace graspq::app
