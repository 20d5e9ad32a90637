#include "commands/hand_options.h"

#include <filesystem>
#include <system_error>

#include "graspq/common/error.h"
#include "graspq/objects/mesh_io.h"
#include "io/number_text.h"

namespace graspq::app {

void AddPackagePathOption(CLI::App& cmd, std::vector<std::string>* dirs) {
  cmd.add_option("--package-path", *dirs,
                 "Directory holding ROS packages for package:// URIs (repeatable; searched before ROS_PACKAGE_PATH "
                 "and AMENT_PREFIX_PATH)")
      ->take_all();
}

kinematics::LoadOptions HandLoadOptions(const std::string& sidecar, const std::vector<std::string>& package_path) {
  kinematics::LoadOptions options;
  options.sidecar_path = sidecar;
  for (const std::string& d : package_path) {
    std::error_code ec;
    GRASPQ_THROW_UNLESS(std::filesystem::is_directory(d, ec), "--package-path: '", d, "' is not a directory");
  }
  options.package_path = package_path;
  return options;
}

std::vector<Eigen::Vector3d> ReadShapeVertices(const kinematics::CollisionShape& shape) {
  objects::PolygonSoup soup;
  try {
    soup = objects::ReadPolygonSoup(shape.mesh_file, 1.0);
  } catch (const InputError& e) {
    throw InputError(internal::Concat(shape.source, ": <mesh filename='", shape.mesh_uri, "'>: ", e.what()));
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(soup.points.size());
  for (const auto& p : soup.points) out.push_back(p.cwiseProduct(shape.mesh_scale));
  return out;
}

void CheckHandMeshes(const kinematics::HandModel& hand) {
  for (const kinematics::Link& l : hand.links) {
    for (const kinematics::CollisionShape& s : l.collisions) {
      if (s.type == kinematics::ShapeType::kMesh) ReadShapeVertices(s);
    }
  }
}

std::vector<double> ParseList(const std::string& text, const std::string& option) {
  std::vector<double> out;
  int index = 0;
  for (const std::string& item : SplitList(text, ',')) {
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    const std::string t = b == std::string::npos ? "" : item.substr(b, e - b + 1);
    const std::optional<double> v = ParseFiniteNumber(t);
    GRASPQ_THROW_UNLESS(v.has_value(), option, ": entry ", index, " '", t,
                        "' is not a finite number");
    out.push_back(*v);
    ++index;
  }
  GRASPQ_THROW_UNLESS(!out.empty(), option, ": empty list");
  return out;
}

Eigen::Isometry3d ParseWristPose(const std::string& text, const std::string& option) {
  const std::vector<double> p = ParseList(text, option);
  GRASPQ_THROW_UNLESS(p.size() == 6 || p.size() == 7, option,
                      ": expected x,y,z,roll,pitch,yaw (6 values) or ",
                      "x,y,z,qw,qx,qy,qz (7 values), got ", p.size());
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  X_WH.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  if (p.size() == 6) {
    X_WH.linear() = (Eigen::AngleAxisd(p[5], Eigen::Vector3d::UnitZ()) *
                     Eigen::AngleAxisd(p[4], Eigen::Vector3d::UnitY()) *
                     Eigen::AngleAxisd(p[3], Eigen::Vector3d::UnitX()))
                        .toRotationMatrix();
  } else {
    const Eigen::Quaterniond r(p[3], p[4], p[5], p[6]);
    GRASPQ_THROW_UNLESS(r.norm() > 1e-12, option, ": zero quaternion");
    X_WH.linear() = r.normalized().toRotationMatrix();
  }
  return X_WH;
}

}  // namespace graspq::app
