#pragma once
/// \file
/// Generated objects: primitives with analytic mass properties (box, sphere, cylinder, capsule,
/// torus) and everyday test objects (mug with a handle, bottle, banana-like curved capsule).
///
/// Frames: each shape is centred as stated below in its own object frame O, axis of symmetry along z.
/// Units: metres. Tessellated shapes are inscribed (all vertices lie on the ideal surface), so the
/// polyhedron's volume is slightly below the ideal one; ObjectModel::mass_properties() is the
/// polyhedron's and ObjectModel::analytic_mass_properties() the ideal shape's.

#include <Eigen/Core>

#include "graspq/objects/mass_properties.h"
#include "graspq/objects/mesh.h"
#include "graspq/objects/object_model.h"

namespace graspq::objects {

/// Options shared by the generators.
struct PrimitiveOptions {
  int segments = 48;  ///< divisions around the z axis (>= 3); rings along it follow from it
  MassSpec mass;      ///< density or mass of the solid
  /// \throws InputError if segments < 3 or the mass spec is invalid.
  void Validate() const;
};

// ---- Meshes (pure geometry) ----

/// Box with edge lengths `size` (x, y, z) [m], centred at O, 12 triangles.
TriangleMesh BoxMesh(const Eigen::Vector3d& size);
/// UV sphere of radius r centred at O: `segments` around z, segments/2 rings, poles on ±z.
TriangleMesh SphereMesh(double radius, int segments);
/// Cylinder of radius r and height h along z, centred at O (z in [-h/2, h/2]).
TriangleMesh CylinderMesh(double radius, double height, int segments);
/// Capsule: cylinder of radius r and length `length` (between the hemisphere centres) along z plus
/// two hemispherical caps; centred at O, total height length + 2r.
TriangleMesh CapsuleMesh(double radius, double length, int segments);
/// Torus in the xy plane centred at O: major radius R (centre of the tube), minor radius r < R.
TriangleMesh TorusMesh(double major_radius, double minor_radius, int segments);

// ---- Analytic mass properties of the ideal shapes (about their centre, in O) ----

/// Box of edge lengths `size`.
MassProperties BoxMassProperties(const Eigen::Vector3d& size, const MassSpec& mass);
/// Solid sphere.
MassProperties SphereMassProperties(double radius, const MassSpec& mass);
/// Solid cylinder along z.
MassProperties CylinderMassProperties(double radius, double height, const MassSpec& mass);
/// Solid capsule along z (cylinder length between the hemisphere centres).
MassProperties CapsuleMassProperties(double radius, double length, const MassSpec& mass);
/// Solid torus in the xy plane.
MassProperties TorusMassProperties(double major_radius, double minor_radius, const MassSpec& mass);

/// Exact volume of the inscribed UV-sphere polyhedron SphereMesh(radius, segments) (closed form),
/// used to test the divergence-theorem integration to rounding accuracy.
double SphereMeshVolume(double radius, int segments);
/// Exact volume of CylinderMesh(radius, height, segments): n/2 · r² sin(2π/n) · h.
double CylinderMeshVolume(double radius, double height, int segments);

// ---- Objects (mesh + analytic mass properties) ----
// All throw InputError if a dimension is not finite and > 0 or the options are invalid.

/// Box object; its mesh mass properties equal the analytic ones exactly (up to rounding).
ObjectModel MakeBox(const Eigen::Vector3d& size, const PrimitiveOptions& options = {});
/// Sphere object.
ObjectModel MakeSphere(double radius, const PrimitiveOptions& options = {});
/// Cylinder object along z.
ObjectModel MakeCylinder(double radius, double height, const PrimitiveOptions& options = {});
/// Capsule object along z.
ObjectModel MakeCapsule(double radius, double length, const PrimitiveOptions& options = {});
/// Torus object in the xy plane; requires minor_radius < major_radius.
ObjectModel MakeTorus(double major_radius, double minor_radius,
                      const PrimitiveOptions& options = {});

/// Dimensions of the generated mug (defaults: a 300 ml coffee mug).
struct MugParams {
  double outer_radius = 0.041;   ///< m
  double height = 0.095;         ///< m, base at z = 0, rim at z = height
  double wall = 0.004;           ///< wall and bottom thickness, m
  double handle_radius = 0.028;  ///< radius of the handle's centre line, m (half torus in the xz plane)
  double handle_tube = 0.006;    ///< radius of the handle's tube, m
  /// \throws InputError if any value is not finite and > 0 or the shape is impossible.
  void Validate() const;
};
/// Dimensions of the generated bottle (defaults: a 500 ml plastic bottle).
struct BottleParams {
  double body_radius = 0.032;   ///< m
  double body_height = 0.15;    ///< m, cylindrical body from z = 0
  double shoulder_height = 0.04;  ///< m, smooth transition to the neck
  double neck_radius = 0.013;   ///< m
  double neck_height = 0.025;   ///< m
  /// \throws InputError if any value is not finite and > 0 or neck_radius >= body_radius.
  void Validate() const;
};
/// Dimensions of the generated banana: a tube swept along a circular arc, radius tapering towards the
/// rounded ends.
struct BananaParams {
  double arc_radius = 0.12;      ///< radius of the centre-line arc, m (arc in the xz plane)
  double arc_angle = 1.4;        ///< rad, angle the centre line spans
  double max_radius = 0.018;     ///< tube radius at the middle, m
  /// \throws InputError if any value is not finite and > 0, arc_angle >= π or max_radius >= arc_radius.
  void Validate() const;
};

/// Mug: a revolved cup (solid wall and bottom, open top) united with a half-torus handle on +x by
/// CGAL corefinement. O at the centre of the base, z up. Solid, so mass properties are the
/// ceramic's. No analytic mass properties.
ObjectModel MakeMug(const MugParams& params = {}, const PrimitiveOptions& options = {});
/// Bottle: closed surface of revolution (body, shoulder, neck), O at the centre of the base, z up.
ObjectModel MakeBottle(const BottleParams& params = {}, const PrimitiveOptions& options = {});
/// Banana: curved capsule, closed single surface. Its centre line is the arc
/// c(t) = arc_radius · (sin t, 0, 1 − cos t), t ∈ [−arc_angle/2, arc_angle/2], so O is at the middle
/// of the centre line and the ends curve up towards +z; the tube radius is
/// a(s) = max_radius · sqrt(1 − s²) with s = 2t / arc_angle (ellipsoidal ends closing to a point).
ObjectModel MakeBanana(const BananaParams& params = {}, const PrimitiveOptions& options = {});

/// The meshes of the everyday objects (same as the objects' meshes).
TriangleMesh MugMesh(const MugParams& params, int segments);
TriangleMesh BottleMesh(const BottleParams& params, int segments);
TriangleMesh BananaMesh(const BananaParams& params, int segments);

}  // namespace graspq::objects
