#include "graspq/scene/tessellate.h"

#include <cmath>

#include "graspq/common/error.h"
#include "graspq/objects/mesh_io.h"

namespace graspq::scene {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint32_t AddVertex(Mesh* m, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  m->positions.push_back(p.cast<float>());
  m->normals.push_back(n.normalized().cast<float>());
  return static_cast<std::uint32_t>(m->positions.size() - 1);
}

void AddTriangle(Mesh* m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m->indices.insert(m->indices.end(), {a, b, c});
}

/// A flat-shaded triangle (its own three vertices).
void AddFlatTriangle(Mesh* m, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.norm() == 0.0) return;
  AddTriangle(m, AddVertex(m, a, n), AddVertex(m, b, n), AddVertex(m, c, n));
}

}  // namespace

void AppendTransformed(const Mesh& src, const Eigen::Isometry3d& X_AS, Mesh* dst) {
  GRASPQ_THROW_UNLESS(src.topology == dst->topology, "scene: cannot merge a line mesh with a triangle mesh");
  const auto base = static_cast<std::uint32_t>(dst->positions.size());
  const Eigen::Matrix3f R = X_AS.linear().cast<float>();
  const Eigen::Vector3f t = X_AS.translation().cast<float>();
  for (const auto& p : src.positions) dst->positions.push_back(R * p + t);
  for (const auto& n : src.normals) dst->normals.push_back(R * n);
  for (const auto i : src.indices) dst->indices.push_back(base + i);
}

Mesh BoxMesh(const Eigen::Vector3d& size) {
  Mesh m;
  const Eigen::Vector3d h = size / 2;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double s : {-1.0, 1.0}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = s;
      auto corner = [&](double a, double b) {
        Eigen::Vector3d p;
        p[axis] = s * h[axis];
        p[u] = a * h[u];
        p[v] = b * h[v];
        return AddVertex(&m, p, n);
      };
      const auto c0 = corner(-1, -1), c1 = corner(1, -1), c2 = corner(1, 1), c3 = corner(-1, 1);
      // (u, v, axis) is right-handed: counter-clockwise seen from +axis.
      if (s > 0) {
        AddTriangle(&m, c0, c1, c2);
        AddTriangle(&m, c0, c2, c3);
      } else {
        AddTriangle(&m, c0, c2, c1);
        AddTriangle(&m, c0, c3, c2);
      }
    }
  }
  return m;
}

Mesh CylinderMesh(double radius, double length, int segments) {
  Mesh m;
  const double h = length / 2;
  // Side: smooth normals.
  for (int i = 0; i <= segments; ++i) {
    const double a = 2 * kPi * i / segments;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), 0);
    AddVertex(&m, radius * d + Eigen::Vector3d(0, 0, -h), d);
    AddVertex(&m, radius * d + Eigen::Vector3d(0, 0, h), d);
  }
  for (int i = 0; i < segments; ++i) {
    const auto b0 = static_cast<std::uint32_t>(2 * i), t0 = b0 + 1, b1 = b0 + 2, t1 = b0 + 3;
    AddTriangle(&m, b0, b1, t1);
    AddTriangle(&m, b0, t1, t0);
  }
  // Caps.
  for (const double s : {-1.0, 1.0}) {
    const Eigen::Vector3d n(0, 0, s);
    const auto centre = AddVertex(&m, Eigen::Vector3d(0, 0, s * h), n);
    const auto first = static_cast<std::uint32_t>(m.positions.size());
    for (int i = 0; i <= segments; ++i) {
      const double a = 2 * kPi * i / segments;
      AddVertex(&m, Eigen::Vector3d(radius * std::cos(a), radius * std::sin(a), s * h), n);
    }
    for (int i = 0; i < segments; ++i) {
      const auto a = first + static_cast<std::uint32_t>(i), b = a + 1;
      if (s > 0) {
        AddTriangle(&m, centre, a, b);
      } else {
        AddTriangle(&m, centre, b, a);
      }
    }
  }
  return m;
}

Mesh SphereMesh(double radius, int segments) {
  Mesh m;
  const int rings = std::max(2, segments / 2);
  for (int r = 0; r <= rings; ++r) {
    const double theta = kPi * r / rings;  // from +z down to -z
    for (int i = 0; i <= segments; ++i) {
      const double phi = 2 * kPi * i / segments;
      const Eigen::Vector3d d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
      AddVertex(&m, radius * d, d);
    }
  }
  const auto row = static_cast<std::uint32_t>(segments + 1);
  for (int r = 0; r < rings; ++r) {
    for (int i = 0; i < segments; ++i) {
      const auto a = static_cast<std::uint32_t>(r) * row + static_cast<std::uint32_t>(i);
      const auto b = a + row;
      if (r > 0) AddTriangle(&m, a, b, a + 1);
      if (r + 1 < rings) AddTriangle(&m, a + 1, b, b + 1);
    }
  }
  return m;
}

Mesh ConeMesh(double radius, double height, int segments) {
  Mesh m;
  const Eigen::Vector3d apex = Eigen::Vector3d::Zero();
  for (int i = 0; i < segments; ++i) {
    const double a0 = 2 * kPi * i / segments, a1 = 2 * kPi * (i + 1) / segments;
    const Eigen::Vector3d p0(radius * std::cos(a0), radius * std::sin(a0), height);
    const Eigen::Vector3d p1(radius * std::cos(a1), radius * std::sin(a1), height);
    AddFlatTriangle(&m, apex, p1, p0);                              // side, facing outwards
    AddFlatTriangle(&m, Eigen::Vector3d(0, 0, height), p0, p1);     // base, facing +z
  }
  return m;
}

Mesh FromTriangleMesh(const objects::TriangleMesh& mesh) {
  Mesh m;
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a);  // length = 2·area: area weighting
    for (int k = 0; k < 3; ++k) normals[static_cast<std::size_t>(t[k])] += n;
  }
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d n = normals[i].norm() > 0 ? normals[i].normalized() : Eigen::Vector3d::UnitZ();
    m.positions.push_back(mesh.vertices[i].cast<float>());
    m.normals.push_back(n.cast<float>());
  }
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) m.indices.push_back(static_cast<std::uint32_t>(t[k]));
  }
  return m;
}

Mesh PolylineMesh(const std::vector<Eigen::Vector3d>& points) {
  Mesh m;
  m.topology = Topology::kLines;
  for (const auto& p : points) m.positions.push_back(p.cast<float>());
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    m.indices.push_back(static_cast<std::uint32_t>(i));
    m.indices.push_back(static_cast<std::uint32_t>(i + 1));
  }
  return m;
}

Mesh CollisionShapeMesh(const kinematics::CollisionShape& shape) {
  Mesh local;
  switch (shape.type) {
    case kinematics::ShapeType::kBox:
      local = BoxMesh(shape.box_size);
      break;
    case kinematics::ShapeType::kCylinder:
      local = CylinderMesh(shape.radius, shape.length);
      break;
    case kinematics::ShapeType::kSphere:
      local = SphereMesh(shape.radius);
      break;
    case kinematics::ShapeType::kMesh: {
      const objects::PolygonSoup soup = objects::ReadPolygonSoup(shape.mesh_file);
      objects::TriangleMesh tm;
      for (const auto& p : soup.points) tm.vertices.push_back(p.cwiseProduct(shape.mesh_scale));
      for (const auto& poly : soup.polygons) {
        for (std::size_t k = 1; k + 1 < poly.size(); ++k) tm.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
      }
      local = FromTriangleMesh(tm);
      break;
    }
  }
  Mesh out;
  AppendTransformed(local, shape.X_LG, &out);
  return out;
}

}  // namespace graspq::scene
