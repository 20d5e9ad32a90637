// Generated shapes. Every tessellated shape is built from rings of `n` vertices between two poles
// (surfaces of revolution, the banana's swept tube) or as a grid (torus); vertices lie on the ideal
// surface (inscribed tessellation).
#include "graspq/objects/primitives.h"

#include <cmath>

#include <Eigen/Geometry>

#include "cgal_backend.h"
#include "graspq/common/error.h"

namespace graspq::objects {

/// Gives the generators write access to ObjectModel's analytic mass properties.
class ObjectModelAccess {
 public:
  static ObjectModel WithAnalytic(ObjectModel m, const MassProperties& analytic) {
    m.analytic_ = analytic;
    return m;
  }
};

namespace {

void RequirePositive(const char* what, double value) {
  GRASPQ_THROW_UNLESS(std::isfinite(value) && value > 0, what, " = ", value, " must be finite and > 0");
}

double SignedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6.0;
}

void MakeOutward(TriangleMesh* m) {
  if (SignedVolume(*m) < 0) {
    for (auto& t : m->triangles) std::swap(t[1], t[2]);
  }
}

/// Closed surface from a top pole, rings of equal size and a bottom pole.
TriangleMesh Tube(const Eigen::Vector3d& top, const std::vector<std::vector<Eigen::Vector3d>>& rings,
                  const Eigen::Vector3d& bottom) {
  TriangleMesh m;
  const int n = static_cast<int>(rings.front().size());
  m.vertices.push_back(top);
  for (const auto& ring : rings) m.vertices.insert(m.vertices.end(), ring.begin(), ring.end());
  m.vertices.push_back(bottom);
  const int nr = static_cast<int>(rings.size());
  auto id = [n](int ring, int k) { return 1 + ring * n + (k % n); };
  const int last = static_cast<int>(m.vertices.size()) - 1;
  for (int k = 0; k < n; ++k) m.triangles.emplace_back(0, id(0, k), id(0, k + 1));
  for (int r = 0; r + 1 < nr; ++r) {
    for (int k = 0; k < n; ++k) {
      m.triangles.emplace_back(id(r, k), id(r + 1, k), id(r + 1, k + 1));
      m.triangles.emplace_back(id(r, k), id(r + 1, k + 1), id(r, k + 1));
    }
  }
  for (int k = 0; k < n; ++k) m.triangles.emplace_back(last, id(nr - 1, k + 1), id(nr - 1, k));
  MakeOutward(&m);
  return m;
}

/// Surface of revolution about z of a profile (rho, z) whose first and last points are on the axis.
TriangleMesh Revolve(const std::vector<Eigen::Vector2d>& profile, int n) {
  std::vector<std::vector<Eigen::Vector3d>> rings;
  for (std::size_t i = 1; i + 1 < profile.size(); ++i) {
    std::vector<Eigen::Vector3d> ring(n);
    for (int k = 0; k < n; ++k) {
      const double phi = 2.0 * M_PI * k / n;
      ring[k] = Eigen::Vector3d(profile[i].x() * std::cos(phi), profile[i].x() * std::sin(phi), profile[i].y());
    }
    rings.push_back(std::move(ring));
  }
  return Tube(Eigen::Vector3d(0, 0, profile.front().y()), rings, Eigen::Vector3d(0, 0, profile.back().y()));
}

int Rings(int segments) { return std::max(2, segments / 2); }

MassProperties Diagonal(double volume, const Eigen::Vector3d& j, const MassSpec& spec) {
  return MakeMassProperties(volume, Eigen::Vector3d::Zero(), j.asDiagonal(), spec);
}

}  // namespace

void PrimitiveOptions::Validate() const {
  GRASPQ_THROW_UNLESS(segments >= 3 && segments <= 4096, "primitive options: segments = ", segments,
                      " must be in [3, 4096]");
  mass.Validate();
}

TriangleMesh BoxMesh(const Eigen::Vector3d& size) {
  for (int k = 0; k < 3; ++k) RequirePositive("box size", size[k]);
  TriangleMesh m;
  const Eigen::Vector3d h = size / 2;
  for (int i = 0; i < 8; ++i) {
    m.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.emplace_back(q[0], q[1], q[2]);
    m.triangles.emplace_back(q[0], q[2], q[3]);
  }
  MakeOutward(&m);
  return m;
}

TriangleMesh SphereMesh(double radius, int segments) {
  RequirePositive("sphere radius", radius);
  GRASPQ_THROW_UNLESS(segments >= 3, "sphere segments = ", segments, " must be >= 3");
  const int rings = Rings(segments);
  std::vector<Eigen::Vector2d> profile;
  for (int i = 0; i <= rings; ++i) {
    const double th = M_PI * i / rings;
    profile.emplace_back(i == 0 || i == rings ? 0.0 : radius * std::sin(th), radius * std::cos(th));
  }
  return Revolve(profile, segments);
}

double SphereMeshVolume(double radius, int segments) {
  // Bands between rings are frusta of regular n-gon pyramids (the quads are planar trapezoids):
  // V = Σ h/3 · (n/2) sin(2π/n) · (ρ_i² + ρ_i ρ_{i+1} + ρ_{i+1}²).
  const int rings = Rings(segments);
  const double k = 0.5 * segments * std::sin(2.0 * M_PI / segments);
  double v = 0;
  for (int i = 0; i < rings; ++i) {
    const double t0 = M_PI * i / rings, t1 = M_PI * (i + 1) / rings;
    const double r0 = i == 0 ? 0.0 : radius * std::sin(t0);
    const double r1 = i + 1 == rings ? 0.0 : radius * std::sin(t1);
    const double h = radius * (std::cos(t0) - std::cos(t1));
    v += h / 3.0 * k * (r0 * r0 + r0 * r1 + r1 * r1);
  }
  return v;
}

TriangleMesh CylinderMesh(double radius, double height, int segments) {
  RequirePositive("cylinder radius", radius);
  RequirePositive("cylinder height", height);
  GRASPQ_THROW_UNLESS(segments >= 3, "cylinder segments = ", segments, " must be >= 3");
  return Revolve({{0, height / 2}, {radius, height / 2}, {radius, -height / 2}, {0, -height / 2}}, segments);
}

double CylinderMeshVolume(double radius, double height, int segments) {
  return 0.5 * segments * radius * radius * std::sin(2.0 * M_PI / segments) * height;
}

TriangleMesh CapsuleMesh(double radius, double length, int segments) {
  RequirePositive("capsule radius", radius);
  RequirePositive("capsule length", length);
  GRASPQ_THROW_UNLESS(segments >= 3, "capsule segments = ", segments, " must be >= 3");
  const int m = std::max(1, segments / 4);
  std::vector<Eigen::Vector2d> profile;
  for (int i = 0; i <= m; ++i) {
    const double th = 0.5 * M_PI * i / m;
    profile.emplace_back(i == 0 ? 0.0 : radius * std::sin(th), length / 2 + radius * std::cos(th));
  }
  for (int i = 0; i <= m; ++i) {
    const double th = 0.5 * M_PI + 0.5 * M_PI * i / m;
    profile.emplace_back(i == m ? 0.0 : radius * std::sin(th), -length / 2 + radius * std::cos(th));
  }
  return Revolve(profile, segments);
}

TriangleMesh TorusMesh(double major_radius, double minor_radius, int segments) {
  RequirePositive("torus major radius", major_radius);
  RequirePositive("torus minor radius", minor_radius);
  GRASPQ_THROW_UNLESS(minor_radius < major_radius, "torus minor radius ", minor_radius,
                      " must be < major radius ", major_radius);
  GRASPQ_THROW_UNLESS(segments >= 3, "torus segments = ", segments, " must be >= 3");
  const int n = segments, m = std::max(3, segments / 2);
  TriangleMesh t;
  for (int i = 0; i < n; ++i) {
    const double u = 2.0 * M_PI * i / n;
    for (int j = 0; j < m; ++j) {
      const double v = 2.0 * M_PI * j / m;
      const double rho = major_radius + minor_radius * std::cos(v);
      t.vertices.emplace_back(rho * std::cos(u), rho * std::sin(u), minor_radius * std::sin(v));
    }
  }
  auto id = [n, m](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < m; ++j) {
      t.triangles.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      t.triangles.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  }
  MakeOutward(&t);
  return t;
}

MassProperties BoxMassProperties(const Eigen::Vector3d& size, const MassSpec& mass) {
  const double a = size.x(), b = size.y(), c = size.z();
  const double v = a * b * c;
  return Diagonal(v, v / 12.0 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b), mass);
}

MassProperties SphereMassProperties(double r, const MassSpec& mass) {
  const double v = 4.0 / 3.0 * M_PI * r * r * r;
  return Diagonal(v, Eigen::Vector3d::Constant(0.4 * v * r * r), mass);
}

MassProperties CylinderMassProperties(double r, double h, const MassSpec& mass) {
  const double v = M_PI * r * r * h;
  const double ixx = v * (3 * r * r + h * h) / 12.0;
  return Diagonal(v, Eigen::Vector3d(ixx, ixx, 0.5 * v * r * r), mass);
}

MassProperties CapsuleMassProperties(double r, double l, const MassSpec& mass) {
  const double vc = M_PI * r * r * l, vs = 4.0 / 3.0 * M_PI * r * r * r;
  const double izz = 0.5 * vc * r * r + 0.4 * vs * r * r;
  // Hemispheres: about the capsule centre, 2/5 r² + l²/4 + 3 l r / 8 per unit volume.
  const double ixx = vc * (l * l / 12.0 + r * r / 4.0) + vs * (0.4 * r * r + l * l / 4.0 + 3.0 * l * r / 8.0);
  return Diagonal(vc + vs, Eigen::Vector3d(ixx, ixx, izz), mass);
}

MassProperties TorusMassProperties(double R, double r, const MassSpec& mass) {
  const double v = 2.0 * M_PI * M_PI * R * r * r;
  const double ixx = v * (R * R / 2.0 + 5.0 / 8.0 * r * r);
  return Diagonal(v, Eigen::Vector3d(ixx, ixx, v * (R * R + 0.75 * r * r)), mass);
}

namespace {
ObjectModel Finish(const TriangleMesh& mesh, const std::string& name, const PrimitiveOptions& options,
                   const std::optional<MassProperties>& analytic) {
  ObjectModel m = ObjectModel::FromMesh(mesh, name, options.mass);
  if (!analytic) return m;
  // The analytic values with the same density as the mesh (so a given total mass refers to the mesh).
  MassSpec same;
  same.density = m.mass_properties().density;
  MassProperties a = MakeMassProperties(analytic->volume, analytic->p_OCm,
                                        analytic->I_Cm_O / analytic->density, same);
  return ObjectModelAccess::WithAnalytic(std::move(m), a);
}
std::string Num(double v) { return ::graspq::internal::Concat(v); }
}  // namespace

ObjectModel MakeBox(const Eigen::Vector3d& size, const PrimitiveOptions& options) {
  options.Validate();
  const TriangleMesh mesh = BoxMesh(size);
  return Finish(mesh, "box(" + Num(size.x()) + "," + Num(size.y()) + "," + Num(size.z()) + ")", options,
                BoxMassProperties(size, MassSpec{}));
}

ObjectModel MakeSphere(double radius, const PrimitiveOptions& options) {
  options.Validate();
  const TriangleMesh mesh = SphereMesh(radius, options.segments);
  return Finish(mesh, "sphere(r=" + Num(radius) + ")", options,
                SphereMassProperties(radius, MassSpec{}));
}

ObjectModel MakeCylinder(double radius, double height, const PrimitiveOptions& options) {
  options.Validate();
  const TriangleMesh mesh = CylinderMesh(radius, height, options.segments);
  return Finish(mesh,
                "cylinder(r=" + Num(radius) + ",h=" + Num(height) + ")", options,
                CylinderMassProperties(radius, height, MassSpec{}));
}

ObjectModel MakeCapsule(double radius, double length, const PrimitiveOptions& options) {
  options.Validate();
  const TriangleMesh mesh = CapsuleMesh(radius, length, options.segments);
  return Finish(mesh,
                "capsule(r=" + Num(radius) + ",l=" + Num(length) + ")", options,
                CapsuleMassProperties(radius, length, MassSpec{}));
}

ObjectModel MakeTorus(double major_radius, double minor_radius, const PrimitiveOptions& options) {
  options.Validate();
  const TriangleMesh mesh = TorusMesh(major_radius, minor_radius, options.segments);
  return Finish(mesh,
                "torus(R=" + Num(major_radius) + ",r=" + Num(minor_radius) + ")", options,
                TorusMassProperties(major_radius, minor_radius, MassSpec{}));
}

// ---- Everyday objects ----

void MugParams::Validate() const {
  for (const auto& [name, v] : {std::pair<const char*, double>{"mug outer_radius", outer_radius},
                                {"mug height", height}, {"mug wall", wall},
                                {"mug handle_radius", handle_radius}, {"mug handle_tube", handle_tube}}) {
    RequirePositive(name, v);
  }
  GRASPQ_THROW_UNLESS(2 * wall < outer_radius && 2 * wall < height, "mug wall ", wall,
                      " m is too thick for radius ", outer_radius, " and height ", height);
  GRASPQ_THROW_UNLESS(handle_tube < handle_radius, "mug handle_tube ", handle_tube,
                      " must be < handle_radius ", handle_radius);
  GRASPQ_THROW_UNLESS(handle_tube > wall / 2, "mug handle_tube ", handle_tube, " must be > wall/2 = ", wall / 2,
                      " so that the handle reaches through the wall");
  GRASPQ_THROW_UNLESS(2 * (handle_radius + handle_tube) < height, "mug handle (radius ", handle_radius,
                      " + tube ", handle_tube, ") does not fit the height ", height);
}

TriangleMesh MugMesh(const MugParams& p, int segments) {
  p.Validate();
  GRASPQ_THROW_UNLESS(segments >= 8, "mug segments = ", segments, " must be >= 8");
  const double R = p.outer_radius, H = p.height, w = p.wall;
  // Cup: closed profile from the inner bottom centre up the inside, over the rim, down the outside.
  const TriangleMesh cup = Revolve({{0, w}, {R - w, w}, {R - w, H}, {R, H}, {R, 0}, {0, 0}}, segments);
  // Handle: a torus in the xz plane whose tube's innermost point lies in the wall (x = R - w/2), so
  // its left arc is fused into the wall and its right arc is the grip.
  const TriangleMesh ring = TorusMesh(p.handle_radius, p.handle_tube, segments);
  TriangleMesh handle = ring;
  const double xc = R - w / 2 + p.handle_tube + p.handle_radius;
  for (auto& v : handle.vertices) v = Eigen::Vector3d(v.x() + xc, -v.z(), v.y() + H / 2);
  MakeOutward(&handle);
  TriangleMesh mug;
  std::string error;
  GRASPQ_DEMAND(internal::CgalUnion(cup, handle, &mug, &error), error);
  return mug;
}

void BottleParams::Validate() const {
  for (const auto& [name, v] : {std::pair<const char*, double>{"bottle body_radius", body_radius},
                                {"bottle body_height", body_height}, {"bottle shoulder_height", shoulder_height},
                                {"bottle neck_radius", neck_radius}, {"bottle neck_height", neck_height}}) {
    RequirePositive(name, v);
  }
  GRASPQ_THROW_UNLESS(neck_radius < body_radius, "bottle neck_radius ", neck_radius,
                      " must be < body_radius ", body_radius);
}

TriangleMesh BottleMesh(const BottleParams& p, int segments) {
  p.Validate();
  GRASPQ_THROW_UNLESS(segments >= 3, "bottle segments = ", segments, " must be >= 3");
  const double top = p.body_height + p.shoulder_height + p.neck_height;
  std::vector<Eigen::Vector2d> profile{{0, top}, {p.neck_radius, top}};
  const int k = std::max(4, segments / 4);
  for (int i = 0; i <= k; ++i) {
    const double t = static_cast<double>(i) / k;
    profile.emplace_back(p.neck_radius + (p.body_radius - p.neck_radius) * 0.5 * (1 - std::cos(M_PI * t)),
                         p.body_height + p.shoulder_height * (1 - t));
  }
  profile.emplace_back(p.body_radius, 0.0);
  profile.emplace_back(0.0, 0.0);
  return Revolve(profile, segments);
}

void BananaParams::Validate() const {
  RequirePositive("banana arc_radius", arc_radius);
  RequirePositive("banana arc_angle", arc_angle);
  RequirePositive("banana max_radius", max_radius);
  GRASPQ_THROW_UNLESS(arc_angle < M_PI, "banana arc_angle ", arc_angle, " rad must be < pi");
  GRASPQ_THROW_UNLESS(max_radius < 0.5 * arc_radius, "banana max_radius ", max_radius,
                      " must be < arc_radius / 2 = ", 0.5 * arc_radius);
}

TriangleMesh BananaMesh(const BananaParams& p, int segments) {
  p.Validate();
  GRASPQ_THROW_UNLESS(segments >= 3, "banana segments = ", segments, " must be >= 3");
  const int m = std::max(4, segments);
  auto centre = [&](double t) {
    return Eigen::Vector3d(p.arc_radius * std::sin(t), 0, p.arc_radius * (1 - std::cos(t)));
  };
  std::vector<std::vector<Eigen::Vector3d>> rings;
  for (int i = 1; i < m; ++i) {
    const double s = -std::cos(M_PI * i / m);
    const double t = s * p.arc_angle / 2;
    const double a = p.max_radius * std::sin(M_PI * i / m);
    const Eigen::Vector3d c = centre(t), n1(-std::sin(t), 0, std::cos(t)), n2(0, 1, 0);
    std::vector<Eigen::Vector3d> ring(segments);
    for (int k = 0; k < segments; ++k) {
      const double phi = 2.0 * M_PI * k / segments;
      ring[k] = c + a * (std::cos(phi) * n1 + std::sin(phi) * n2);
    }
    rings.push_back(std::move(ring));
  }
  return Tube(centre(-p.arc_angle / 2), rings, centre(p.arc_angle / 2));
}

ObjectModel MakeMug(const MugParams& params, const PrimitiveOptions& options) {
  options.Validate();
  return ObjectModel::FromMesh(MugMesh(params, options.segments), "mug", options.mass);
}

ObjectModel MakeBottle(const BottleParams& params, const PrimitiveOptions& options) {
  options.Validate();
  return ObjectModel::FromMesh(BottleMesh(params, options.segments), "bottle", options.mass);
}

ObjectModel MakeBanana(const BananaParams& params, const PrimitiveOptions& options) {
  options.Validate();
  return ObjectModel::FromMesh(BananaMesh(params, options.segments), "banana", options.mass);
}

}  // namespace graspq::objects
