#include "graspq/planner/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "graspq/common/error.h"
#include "graspq/objects/mesh_io.h"

namespace graspq::planner {

Obstacle Obstacle::Table(double height, const std::string& name) {
  Obstacle o;
  o.type = Type::kHalfspace;
  o.name = name;
  o.normal_W = Eigen::Vector3d::UnitZ();
  o.offset = height;
  return o;
}

void Obstacle::Validate(int index) const {
  if (type == Type::kHalfspace) {
    GRASPQ_THROW_UNLESS(normal_W.allFinite() && std::abs(normal_W.norm() - 1) < 1e-6, "obstacle ", index, " (",
                        name, "): normal must be a unit vector, got ", normal_W.transpose());
    GRASPQ_THROW_UNLESS(std::isfinite(offset), "obstacle ", index, " (", name, "): offset must be finite, got ",
                        offset);
  } else {
    GRASPQ_THROW_UNLESS(size.allFinite() && (size.array() > 0).all(), "obstacle ", index, " (", name,
                        "): box size must be finite and > 0, got ", size.transpose());
    GRASPQ_THROW_UNLESS(X_WB.matrix().allFinite() &&
                            (X_WB.linear().transpose() * X_WB.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-6,
                        "obstacle ", index, " (", name, "): pose must be a finite rigid transform");
  }
}

namespace {

using Geometry = fcl::CollisionGeometryd;

struct Shape {
  kinematics::ShapeType type = kinematics::ShapeType::kBox;
  Eigen::Vector3d box_half = Eigen::Vector3d::Zero();  // kBox: half edge lengths in G
  double cyl_radius = 0, cyl_half_length = 0;          // kCylinder (axis z of G); kSphere: cyl_radius
  std::shared_ptr<Geometry> geometry;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();  // bounding-sphere centre in L
  double radius = 0;                              // bounding-sphere radius [m]
  std::vector<Eigen::Vector3d> vertices_L;        // mesh elements: the scaled vertices in L
};

/// Support of the shape placed at X_WG along the unit direction d_W: max over its points of d_W·p [m].
double Support(const Shape& s, const Eigen::Isometry3d& X_WL, const Eigen::Vector3d& d_W) {
  const Eigen::Isometry3d X_WG = X_WL * s.X_LG;
  const Eigen::Vector3d d_G = X_WG.linear().transpose() * d_W;
  const double c = d_W.dot(X_WG.translation());
  switch (s.type) {
    case kinematics::ShapeType::kBox: return c + d_G.cwiseAbs().dot(s.box_half);
    case kinematics::ShapeType::kCylinder:
      return c + std::abs(d_G.z()) * s.cyl_half_length +
             s.cyl_radius * std::sqrt(std::max(0.0, d_G.x() * d_G.x() + d_G.y() * d_G.y()));
    case kinematics::ShapeType::kSphere: return c + s.cyl_radius * d_G.norm();
    case kinematics::ShapeType::kMesh: break;
  }
  const Eigen::Vector3d d_L = X_WL.linear().transpose() * d_W;
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& p : s.vertices_L) best = std::max(best, d_L.dot(p));
  return best + d_W.dot(X_WL.translation());
}

/// FCL distance between two placed geometries, as a lower bound (less the GJK slack, ≥ 0). FCL 0.7's two GJK
/// solvers each overestimate in some cases (libccd: box–box, e.g. 33 mm for 25 mm; FCL's own: a box near
/// the mug's mesh, 1.55 mm for 1.24 mm; tests/planner/closing_advancement_test.cc): the smaller is used.
double FclDistanceLowerBound(const Geometry* a, const fcl::Transform3d& X_Wa, const Geometry* b,
                             const fcl::Transform3d& X_Wb, double slack, FclQueryCounts* counts) {
  double best = std::numeric_limits<double>::infinity();
  for (const fcl::GJKSolverType solver : {fcl::GST_LIBCCD, fcl::GST_INDEP}) {
    fcl::DistanceRequestd request;
    request.gjk_solver_type = solver;
    fcl::DistanceResultd result;
    fcl::distance(a, X_Wa, b, X_Wb, request, result);
    if (counts != nullptr) ++counts->distance;
    best = std::min(best, result.min_distance);
  }
  return std::max(0.0, best - slack);
}

/// Squared distance from p to the box.
double SquaredDistanceToBox(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  return (p - p.cwiseMax(box.min()).cwiseMin(box.max())).squaredNorm();
}

int Steps(double extent, double spacing, int lo, int hi) {
  return std::clamp(static_cast<int>(std::ceil(extent / spacing)) + 1, lo, hi);
}

void BoxProbes(const Eigen::Vector3d& size, double spacing, std::vector<Eigen::Vector3d>* out) {
  const Eigen::Vector3d h = size / 2;
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    const int nu = Steps(size[u], spacing, 2, 12), nv = Steps(size[v], spacing, 2, 12);
    for (double side : {-1.0, 1.0}) {
      for (int i = 0; i < nu; ++i) {
        for (int j = 0; j < nv; ++j) {
          Eigen::Vector3d p;
          p[axis] = side * h[axis];
          p[u] = -h[u] + size[u] * i / (nu - 1);
          p[v] = -h[v] + size[v] * j / (nv - 1);
          out->push_back(p);
        }
      }
    }
  }
}

void CylinderProbes(double r, double length, double spacing, std::vector<Eigen::Vector3d>* out) {
  const int nt = Steps(2 * M_PI * r, spacing, 8, 48), nz = Steps(length, spacing, 2, 24);
  for (int k = 0; k < nz; ++k) {
    const double z = -length / 2 + length * k / (nz - 1);
    for (int i = 0; i < nt; ++i) {
      const double t = 2 * M_PI * i / nt;
      out->emplace_back(r * std::cos(t), r * std::sin(t), z);
    }
  }
  const int nr = Steps(r, spacing, 2, 8);
  for (double z : {-length / 2, length / 2}) {
    out->emplace_back(0, 0, z);
    for (int k = 1; k < nr; ++k) {
      const double rr = r * k / (nr - 1);
      const int n = std::max(6, static_cast<int>(std::ceil(2 * M_PI * rr / spacing)));
      for (int i = 0; i < n; ++i) {
        const double t = 2 * M_PI * i / n;
        out->emplace_back(rr * std::cos(t), rr * std::sin(t), z);
      }
    }
  }
}

void SphereProbes(double r, double spacing, std::vector<Eigen::Vector3d>* out) {
  const int n = std::clamp(static_cast<int>(std::ceil(4 * M_PI * r * r / (spacing * spacing))), 12, 400);
  const double golden = M_PI * (3 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n;
    const double s = std::sqrt(std::max(0.0, 1 - z * z));
    out->emplace_back(r * s * std::cos(golden * i), r * s * std::sin(golden * i), r * z);
  }
}

/// The mesh of a collision element, scaled by <mesh scale>. Errors name the URDF element and the URI.
objects::PolygonSoup ReadLinkMesh(const kinematics::CollisionShape& c, const std::string& link) {
  const std::string where = c.source.empty() ? "link '" + link + "'" : c.source;
  objects::PolygonSoup soup;
  try {
    soup = objects::ReadPolygonSoup(c.mesh_file, 1.0);
  } catch (const InputError& e) {
    throw InputError(internal::Concat(where, ": <mesh filename='", c.mesh_uri, "'>: ", e.what()));
  }
  for (auto& p : soup.points) p = p.cwiseProduct(c.mesh_scale);
  return soup;
}

std::shared_ptr<Geometry> MeshGeometry(const kinematics::CollisionShape& c, const std::string& link,
                                       std::vector<Eigen::Vector3d>* probes, double spacing,
                                       std::vector<Eigen::Vector3d>* vertices_L) {
  const objects::PolygonSoup soup = ReadLinkMesh(c, link);
  std::vector<fcl::Vector3d> points;
  points.reserve(soup.points.size());
  for (const auto& p : soup.points) {
    points.emplace_back(p);
    vertices_L->push_back(c.X_LG * p);
  }
  std::vector<fcl::Triangle> triangles;
  for (const auto& poly : soup.polygons) {
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
  }
  GRASPQ_THROW_UNLESS(!triangles.empty(), c.source, ": <mesh filename='", c.mesh_uri, "'> (", c.mesh_file,
                      ") has no triangles");
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  model->addSubModel(points, triangles);
  model->endModel();
  model->computeLocalAABB();
  // Probes: points on every triangle at about `spacing` (a barycentric grid, like the primitives' surface
  // grids), the spacing widened for large meshes so that a link gets at most ~kMaxMeshProbes points.
  constexpr double kMaxMeshProbes = 3000;
  double area = 0;
  for (const auto& t : triangles) {
    area += 0.5 * (Eigen::Vector3d(points[t[1]]) - points[t[0]]).cross(Eigen::Vector3d(points[t[2]]) - points[t[0]]).norm();
  }
  const double h = std::max(spacing, std::sqrt(2 * area / kMaxMeshProbes));
  for (const auto& t : triangles) {
    const Eigen::Vector3d a = points[t[0]], b = points[t[1]], d = points[t[2]];
    const double edge = std::max({(b - a).norm(), (d - a).norm(), (d - b).norm()});
    const int n = std::clamp(static_cast<int>(std::ceil(edge / h)), 1, 64);
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        probes->push_back(c.X_LG * (a + (b - a) * (static_cast<double>(i) / n) + (d - a) * (static_cast<double>(j) / n)));
      }
    }
  }
  return model;
}

}  // namespace

struct CollisionScene::Impl {
  std::vector<std::vector<Shape>> shapes;          // per link
  std::vector<std::vector<Eigen::Vector3d>> probes;  // per link, in L
  std::vector<std::vector<ShapeSphere>> spheres;     // per link, in L
  std::shared_ptr<const objects::CollisionMesh> object;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::AlignedBox3d object_box_W;  // world AABB of the object's vertices (broad phase)
  std::vector<Obstacle> obstacles;
  std::vector<std::shared_ptr<Geometry>> obstacle_geometry;
  std::vector<Eigen::Isometry3d> X_W_obstacle;
};

CollisionScene::CollisionScene(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                               const Eigen::Isometry3d& X_WO, const std::vector<Obstacle>& obstacles,
                               double probe_spacing)
    : impl_(std::make_unique<Impl>()) {
  GRASPQ_THROW_UNLESS(std::isfinite(probe_spacing) && probe_spacing > 0, "probe_spacing must be > 0 [m], got ",
                      probe_spacing);
  GRASPQ_THROW_UNLESS(X_WO.matrix().allFinite(), "object pose X_WO is not finite");
  impl_->object = object.collision_geometry();
  GRASPQ_DEMAND(impl_->object != nullptr, "object ", object.name(), " has no collision geometry");
  impl_->X_WO = X_WO;
  for (const auto& v : object.mesh().vertices) impl_->object_box_W.extend(X_WO * v);
  impl_->obstacles = obstacles;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const Obstacle& o = obstacles[i];
    o.Validate(static_cast<int>(i));
    if (o.type == Obstacle::Type::kHalfspace) {
      impl_->obstacle_geometry.push_back(std::make_shared<fcl::Halfspaced>(o.normal_W, o.offset));
      impl_->X_W_obstacle.push_back(Eigen::Isometry3d::Identity());
    } else {
      impl_->obstacle_geometry.push_back(std::make_shared<fcl::Boxd>(o.size));
      impl_->X_W_obstacle.push_back(o.X_WB);
    }
    impl_->obstacle_geometry.back()->computeLocalAABB();
  }
  const std::size_t nl = hand.links.size();
  impl_->shapes.resize(nl);
  impl_->probes.resize(nl);
  impl_->spheres.resize(nl);
  for (std::size_t l = 0; l < nl; ++l) {
    for (const kinematics::CollisionShape& c : hand.links[l].collisions) {
      Shape s;
      s.type = c.type;
      s.X_LG = c.X_LG;
      s.box_half = c.box_size / 2;
      s.cyl_radius = c.radius;
      s.cyl_half_length = c.length / 2;
      std::vector<Eigen::Vector3d> local;
      switch (c.type) {
        case kinematics::ShapeType::kBox:
          s.geometry = std::make_shared<fcl::Boxd>(c.box_size);
          BoxProbes(c.box_size, probe_spacing, &local);
          break;
        case kinematics::ShapeType::kCylinder:
          s.geometry = std::make_shared<fcl::Cylinderd>(c.radius, c.length);
          CylinderProbes(c.radius, c.length, probe_spacing, &local);
          break;
        case kinematics::ShapeType::kSphere:
          s.geometry = std::make_shared<fcl::Sphered>(c.radius);
          SphereProbes(c.radius, probe_spacing, &local);
          break;
        case kinematics::ShapeType::kMesh:
          s.geometry = MeshGeometry(c, hand.links[l].name, &impl_->probes[l], probe_spacing, &s.vertices_L);
          break;
      }
      for (const auto& p : local) impl_->probes[l].push_back(c.X_LG * p);
      s.geometry->computeLocalAABB();
      // Bounding sphere of the shape from its local AABB (FCL's aabb_local, in G).
      const auto& box = s.geometry->aabb_local;
      s.p_L = c.X_LG * Eigen::Vector3d(0.5 * (box.min_ + box.max_));
      s.radius = 0.5 * (box.max_ - box.min_).norm();
      impl_->spheres[l].push_back({s.p_L, s.radius});
      impl_->shapes[l].push_back(std::move(s));
    }
  }
}

CollisionScene::~CollisionScene() = default;
CollisionScene::CollisionScene(CollisionScene&&) noexcept = default;
CollisionScene& CollisionScene::operator=(CollisionScene&&) noexcept = default;

int CollisionScene::link_count() const { return static_cast<int>(impl_->shapes.size()); }

bool CollisionScene::HasGeometry(int link) const {
  return link >= 0 && link < link_count() && !impl_->shapes[static_cast<std::size_t>(link)].empty();
}

bool CollisionScene::CollidesWithObject(int link, const Eigen::Isometry3d& X_WL, FclQueryCounts* counts) const {
  fcl::CollisionRequestd request;
  for (const Shape& s : impl_->shapes[static_cast<std::size_t>(link)]) {
    if (SquaredDistanceToBox(impl_->object_box_W, X_WL * s.p_L) > s.radius * s.radius) continue;
    fcl::CollisionResultd result;
    const fcl::Transform3d X_WG = X_WL * s.X_LG;
    if (counts != nullptr) ++counts->collide;
    if (fcl::collide(s.geometry.get(), X_WG, impl_->object.get(), impl_->X_WO, request, result) > 0) return true;
  }
  return false;
}

int CollisionScene::CollidingObstacle(int link, const Eigen::Isometry3d& X_WL, FclQueryCounts* counts) const {
  fcl::CollisionRequestd request;
  for (std::size_t o = 0; o < impl_->obstacle_geometry.size(); ++o) {
    const Obstacle& ob = impl_->obstacles[o];
    for (const Shape& s : impl_->shapes[static_cast<std::size_t>(link)]) {
      const Eigen::Vector3d c = X_WL * s.p_L;
      if (ob.type == Obstacle::Type::kHalfspace) {
        const double h = ob.normal_W.dot(c) - ob.offset;  // height above the solid's boundary
        if (h > s.radius) continue;
        if (h < -s.radius) return static_cast<int>(o);
      } else {
        const Eigen::Vector3d c_B = ob.X_WB.inverse() * c;
        const Eigen::AlignedBox3d box(-0.5 * ob.size, 0.5 * ob.size);
        if (SquaredDistanceToBox(box, c_B) > s.radius * s.radius) continue;
      }
      fcl::CollisionResultd result;
      const fcl::Transform3d X_WG = X_WL * s.X_LG;
      if (counts != nullptr) ++counts->collide;
      if (fcl::collide(s.geometry.get(), X_WG, impl_->obstacle_geometry[o].get(), impl_->X_W_obstacle[o], request,
                       result) > 0) {
        return static_cast<int>(o);
      }
    }
  }
  return -1;
}

bool CollisionScene::LinksCollide(int a, const Eigen::Isometry3d& X_Wa, int b, const Eigen::Isometry3d& X_Wb,
                                  FclQueryCounts* counts) const {
  fcl::CollisionRequestd request;
  for (const Shape& sa : impl_->shapes[static_cast<std::size_t>(a)]) {
    const fcl::Transform3d X_WGa = X_Wa * sa.X_LG;
    const Eigen::Vector3d ca = X_Wa * sa.p_L;
    for (const Shape& sb : impl_->shapes[static_cast<std::size_t>(b)]) {
      const double r = sa.radius + sb.radius;
      if ((X_Wb * sb.p_L - ca).squaredNorm() > r * r) continue;
      fcl::CollisionResultd result;
      const fcl::Transform3d X_WGb = X_Wb * sb.X_LG;
      if (counts != nullptr) ++counts->collide;
      if (fcl::collide(sa.geometry.get(), X_WGa, sb.geometry.get(), X_WGb, request, result) > 0) return true;
    }
  }
  return false;
}

LinkCollision CollisionScene::Collide(int link, const Eigen::Isometry3d& X_WL, FclQueryCounts* counts) const {
  LinkCollision c;
  c.object = CollidesWithObject(link, X_WL, counts);
  c.obstacle = CollidingObstacle(link, X_WL, counts);
  return c;
}

LinkObjectProximity CollisionScene::ObjectProximity(int link, const Eigen::Isometry3d& X_WL,
                                                    FclQueryCounts* counts) const {
  LinkObjectProximity best;
  best.distance = std::numeric_limits<double>::infinity();
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  for (const Shape& s : impl_->shapes[static_cast<std::size_t>(link)]) {
    fcl::DistanceResultd result;
    const fcl::Transform3d X_WG = X_WL * s.X_LG;
    fcl::distance(s.geometry.get(), X_WG, impl_->object.get(), impl_->X_WO, request, result);
    if (counts != nullptr) ++counts->distance;
    const double d = std::max(0.0, result.min_distance);
    if (d < best.distance) {
      best.distance = d;
      best.p_W_link = result.nearest_points[0];
      best.p_W_object = result.nearest_points[1];
    }
  }
  return best;
}

bool CollisionScene::MaybeWithin(int link, const Eigen::Isometry3d& X_WL, double distance) const {
  for (const Shape& s : impl_->shapes[static_cast<std::size_t>(link)]) {
    const double r = s.radius + distance;
    if (SquaredDistanceToBox(impl_->object_box_W, X_WL * s.p_L) <= r * r) return true;
  }
  return false;
}

double CollisionScene::MeshSupport(int link, int shape, const Eigen::Vector3d& a_L) const {
  const Shape& s = impl_->shapes.at(static_cast<std::size_t>(link)).at(static_cast<std::size_t>(shape));
  if (s.vertices_L.empty()) return std::numeric_limits<double>::quiet_NaN();
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& p : s.vertices_L) best = std::max(best, a_L.dot(p));
  return best;
}

double CollisionScene::ObjectDistanceBound(int link, const Eigen::Isometry3d& X_WL, double enough,
                                           FclQueryCounts* counts, bool narrow_phase) const {
  if (!narrow_phase) enough = 0;
  double best = std::numeric_limits<double>::infinity();
  for (const Shape& s : impl_->shapes[static_cast<std::size_t>(link)]) {
    const double cheap =
        std::max(0.0, std::sqrt(SquaredDistanceToBox(impl_->object_box_W, X_WL * s.p_L)) - s.radius);
    if (cheap >= std::min(enough, best)) {
      best = std::min(best, cheap);
      continue;
    }
    best = std::min(best, FclDistanceLowerBound(s.geometry.get(), X_WL * s.X_LG, impl_->object.get(), impl_->X_WO,
                                                kDistanceSlack, counts));
  }
  return best;
}

double CollisionScene::ObstacleDistanceBound(int link, const Eigen::Isometry3d& X_WL, double enough,
                                             FclQueryCounts* counts, bool narrow_phase) const {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t o = 0; o < impl_->obstacle_geometry.size(); ++o) {
    const Obstacle& ob = impl_->obstacles[o];
    for (const Shape& s : impl_->shapes[static_cast<std::size_t>(link)]) {
      const Eigen::Vector3d c = X_WL * s.p_L;
      if (ob.type == Obstacle::Type::kHalfspace) {
        const double cheap = std::max(0.0, ob.normal_W.dot(c) - ob.offset - s.radius);
        // Exact: the lowest point of the shape along the normal (support function), no FCL call.
        best = std::min(best, cheap >= std::min(enough, best)
                                  ? cheap
                                  : std::max(0.0, -Support(s, X_WL, -ob.normal_W) - ob.offset));
        continue;
      }
      const Eigen::AlignedBox3d box(-0.5 * ob.size, 0.5 * ob.size);
      const double cheap = std::max(0.0, std::sqrt(SquaredDistanceToBox(box, ob.X_WB.inverse() * c)) - s.radius);
      if (!narrow_phase || cheap >= std::min(enough, best)) {
        best = std::min(best, cheap);
        continue;
      }
      best = std::min(best, FclDistanceLowerBound(s.geometry.get(), X_WL * s.X_LG, impl_->obstacle_geometry[o].get(),
                                                  impl_->X_W_obstacle[o], kDistanceSlack, counts));
    }
  }
  return best;
}

double CollisionScene::LinksDistanceBound(int a, const Eigen::Isometry3d& X_Wa, int b, const Eigen::Isometry3d& X_Wb,
                                          double enough, FclQueryCounts* counts, bool narrow_phase) const {
  if (!narrow_phase) enough = 0;
  double best = std::numeric_limits<double>::infinity();
  for (const Shape& sa : impl_->shapes[static_cast<std::size_t>(a)]) {
    const Eigen::Vector3d ca = X_Wa * sa.p_L;
    for (const Shape& sb : impl_->shapes[static_cast<std::size_t>(b)]) {
      const double cheap = std::max(0.0, (X_Wb * sb.p_L - ca).norm() - sa.radius - sb.radius);
      if (cheap >= std::min(enough, best)) {
        best = std::min(best, cheap);
        continue;
      }
      best = std::min(best, FclDistanceLowerBound(sa.geometry.get(), X_Wa * sa.X_LG, sb.geometry.get(),
                                                  X_Wb * sb.X_LG, kDistanceSlack, counts));
    }
  }
  return best;
}

const std::vector<ShapeSphere>& CollisionScene::Spheres(int link) const {
  return impl_->spheres[static_cast<std::size_t>(link)];
}

const std::vector<Eigen::Vector3d>& CollisionScene::Probes(int link) const {
  return impl_->probes[static_cast<std::size_t>(link)];
}
const Eigen::Isometry3d& CollisionScene::X_WO() const { return impl_->X_WO; }
const std::vector<Obstacle>& CollisionScene::obstacles() const { return impl_->obstacles; }

}  // namespace graspq::planner
