#include "graspq/objects/object_model.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "graspq/common/error.h"
#include "graspq/objects/mesh_io.h"

namespace graspq::objects {

void LoadOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(scale) && scale > 0, "load options: scale ", scale,
                      " must be finite and > 0");
  GRASPQ_THROW_UNLESS(std::isfinite(size) && size >= 0, "load options: size ", size,
                      " m must be finite and >= 0 (0: use the scale)");
  mass.Validate();
  repair.Validate();
}

std::shared_ptr<const CollisionMesh> BuildCollisionMesh(const TriangleMesh& mesh) {
  GRASPQ_THROW_UNLESS(!mesh.triangles.empty(), "BuildCollisionMesh: mesh has no triangles");
  auto model = std::make_shared<CollisionMesh>();
  std::vector<fcl::Vector3d> points(mesh.vertices.begin(), mesh.vertices.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
  GRASPQ_DEMAND(model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size())) ==
                fcl::BVH_OK);
  GRASPQ_DEMAND(model->addSubModel(points, triangles) == fcl::BVH_OK);
  GRASPQ_DEMAND(model->endModel() == fcl::BVH_OK);
  model->computeLocalAABB();
  return model;
}

ObjectModel ObjectModel::Build(CheckedMesh checked, const std::string& name, const MassSpec& mass) {
  mass.Validate();
  if (!checked.report.usable()) {
    std::string why;
    for (const auto& p : checked.report.problems) why += (why.empty() ? "" : "; ") + p;
    throw InputError(::graspq::internal::Concat("mesh '", name, "' cannot be used as a solid object: ", why));
  }
  ObjectModel m;
  m.name_ = name;
  m.mesh_ = std::move(checked.mesh);
  m.report_ = std::move(checked.report);
  m.mass_ = ComputeMassProperties(m.mesh_, mass);
  m.torque_radius_ = TorqueRadius(m.mesh_, m.mass_.p_OCm);
  m.box_.setEmpty();
  for (const auto& v : m.mesh_.vertices) m.box_.extend(v);
  m.cumulative_area_.reserve(m.mesh_.triangles.size());
  double area = 0;
  for (const auto& t : m.mesh_.triangles) {
    area += 0.5 * (m.mesh_.vertices[t[1]] - m.mesh_.vertices[t[0]])
                      .cross(m.mesh_.vertices[t[2]] - m.mesh_.vertices[t[0]])
                      .norm();
    m.cumulative_area_.push_back(area);
  }
  m.area_ = area;
  m.bvh_ = SurfaceBvh(m.mesh_);
  m.fcl_ = BuildCollisionMesh(m.mesh_);
  return m;
}

ObjectModel ObjectModel::FromMesh(const TriangleMesh& mesh, const std::string& name, const MassSpec& mass,
                                  const RepairOptions& repair) {
  mass.Validate();
  return Build(CheckAndRepairMesh(mesh, repair, name), name, mass);
}

ObjectModel ObjectModel::FromSoup(const PolygonSoup& soup, const std::string& name, const MassSpec& mass,
                                  const RepairOptions& repair) {
  mass.Validate();
  return Build(CheckAndRepairMesh(soup, repair, name), name, mass);
}

SurfaceSamples ObjectModel::SampleSurface(int n, std::uint64_t seed) const {
  GRASPQ_THROW_UNLESS(n >= 0, "SampleSurface: n = ", n, " must be >= 0");
  SurfaceSamples out;
  out.p_OS.reserve(n);
  out.n_O.reserve(n);
  out.faces.reserve(n);
  std::mt19937_64 rng(seed);
  // 53 random bits -> [0, 1), identical on every platform (std distributions are not).
  auto uniform = [&rng]() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const double total = cumulative_area_.back();
  for (int i = 0; i < n; ++i) {
    const double u = uniform() * total;
    int f = static_cast<int>(std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), u) -
                             cumulative_area_.begin());
    f = std::min(f, static_cast<int>(cumulative_area_.size()) - 1);
    const auto& t = mesh_.triangles[f];
    const double s = std::sqrt(uniform()), r2 = uniform();
    out.p_OS.push_back((1 - s) * mesh_.vertices[t[0]] + s * (1 - r2) * mesh_.vertices[t[1]] +
                       s * r2 * mesh_.vertices[t[2]]);
    out.n_O.push_back(bvh_.FaceNormal(f));
    out.faces.push_back(f);
  }
  return out;
}

ObjectModel LoadObject(const std::string& path, const LoadOptions& options) {
  options.Validate();
  PolygonSoup soup = ReadPolygonSoup(path, options.scale);
  double scale = options.scale;
  if (options.size > 0) {
    Eigen::AlignedBox3d box;
    for (const auto& poly : soup.polygons) {
      for (int id : poly) {
        if (id >= 0 && id < static_cast<int>(soup.points.size())) box.extend(soup.points[id]);
      }
    }
    const double longest = box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
    GRASPQ_THROW_UNLESS(longest > 0 && std::isfinite(longest), "mesh '", path,
                        "': cannot scale to a size of ", options.size, " m: the bounding box is ",
                        box.isEmpty() ? std::string("empty") : ::graspq::internal::Concat(longest, " units"));
    const double factor = options.size / longest;
    for (auto& p : soup.points) p *= factor;
    scale *= factor;
  }
  options.mass.Validate();
  CheckedMesh checked = CheckAndRepairMesh(soup, options.repair, path);
  checked.report.scale = scale;
  return ObjectModel::FromChecked(std::move(checked), path, options.mass);
}

}  // namespace graspq::objects
