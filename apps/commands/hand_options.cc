#include "commands/hand_options.h"

#include <filesystem>
#include <system_error>

#include "graspq/common/error.h"
#include "graspq/objects/mesh_io.h"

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

}  // namespace graspq::app
