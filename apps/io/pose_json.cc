#include "io/pose_json.h"

#include <cmath>
#include <optional>

#include "graspq/common/error.h"

namespace graspq::app {
namespace {

using nlohmann::json;

Eigen::VectorXd Numbers(const json& j, const std::string& where, int size) {
  GRASPQ_THROW_UNLESS(j.is_array() && static_cast<int>(j.size()) == size, where, ": expected ", size,
                      " numbers, got ", j.dump());
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) {
    const json& x = j[static_cast<std::size_t>(i)];
    GRASPQ_THROW_UNLESS(x.is_number() && std::isfinite(x.get<double>()), where, "[", i,
                        "]: expected a finite number, got ", x.dump());
    v[i] = x.get<double>();
  }
  return v;
}

Eigen::Matrix3d Rotation(const json& j, const std::string& field, bool wxyz, const std::string& where) {
  const Eigen::VectorXd q = Numbers(j[field], where + "." + field, 4);
  const Eigen::Quaterniond r = wxyz ? Eigen::Quaterniond(q[0], q[1], q[2], q[3]) : Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
  GRASPQ_THROW_UNLESS(r.norm() > 1e-9, where, ".", field, ": zero quaternion");
  return r.normalized().toRotationMatrix();
}

}  // namespace

Eigen::Isometry3d ReadPose(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_object(), where, ": expected {\"position\", \"quaternion_wxyz\"} or {\"matrix\"}");
  std::optional<Eigen::Vector3d> p;
  std::optional<Eigen::Matrix3d> R;
  if (j.contains("position")) p = Eigen::Vector3d(Numbers(j["position"], where + ".position", 3));
  // Either order (w, x, y, z: Eigen / SynGrasp; x, y, z, w: ROS); both must then be the same rotation.
  for (const auto& [field, wxyz] : {std::pair<const char*, bool>{"quaternion_wxyz", true}, {"quaternion_xyzw", false}}) {
    if (!j.contains(field)) continue;
    const Eigen::Matrix3d Rq = Rotation(j, field, wxyz, where);
    GRASPQ_THROW_UNLESS(!R || (*R - Rq).norm() < 1e-9, where, ": quaternion_wxyz and quaternion_xyzw give different "
                        "rotations");
    R = Rq;
  }
  if (j.contains("matrix")) {
    const json& m = j["matrix"];
    GRASPQ_THROW_UNLESS(m.is_array() && m.size() == 4, where, ".matrix: expected 4 rows");
    Eigen::Matrix4d M;
    for (int r = 0; r < 4; ++r) M.row(r) = Numbers(m[static_cast<std::size_t>(r)], where + ".matrix[" + std::to_string(r) + "]", 4).transpose();
    const Eigen::Matrix3d Rm = M.topLeftCorner<3, 3>();
    GRASPQ_THROW_UNLESS((Rm.transpose() * Rm - Eigen::Matrix3d::Identity()).norm() < 1e-6 && Rm.determinant() > 0,
                        where, ".matrix: the rotation block is not a rotation");
    const Eigen::Vector3d pm = M.topRightCorner<3, 1>();
    GRASPQ_THROW_UNLESS(!R || (*R - Rm).norm() < 1e-9, where, ": matrix and quaternion give different rotations");
    GRASPQ_THROW_UNLESS(!p || (*p - pm).norm() < 1e-9, where, ": matrix and position give different translations");
    R = Rm;
    p = pm;
  }
  GRASPQ_THROW_UNLESS(p || R, where, ": expected \"position\"/\"quaternion_wxyz\" or \"matrix\"");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (R) X.linear() = *R;
  if (p) X.translation() = *p;
  return X;
}

}  // namespace graspq::app
