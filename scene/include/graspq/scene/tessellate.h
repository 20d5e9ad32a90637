#pragma once
/// \file
/// Triangle and line geometry for the scene: URDF collision primitives (box, cylinder, sphere) and mesh
/// files, object meshes, and the glyphs that draw contacts (spheres), friction cones, arrows and paths.
/// All functions return geometry in the frame they document; vertices in metres.

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/mesh.h"
#include "graspq/scene/scene.h"

namespace graspq::scene {

/// Segments of round shapes (cylinder and cone circumference; sphere longitude). Latitude uses half.
inline constexpr int kRoundSegments = 24;

/// Appends `src` transformed by X_AS (geometry given in S, appended in A) to `dst` (same topology).
void AppendTransformed(const Mesh& src, const Eigen::Isometry3d& X_AS, Mesh* dst);

/// Box of full edge lengths `size` centred on the origin, flat-shaded (24 vertices, 12 triangles).
Mesh BoxMesh(const Eigen::Vector3d& size);
/// Cylinder of `radius` and `length` along z, centred on the origin, closed by two caps.
Mesh CylinderMesh(double radius, double length, int segments = kRoundSegments);
/// UV sphere of `radius` centred on the origin.
Mesh SphereMesh(double radius, int segments = kRoundSegments);
/// Closed cone with its apex at the origin and its axis along +z: height `height`, base radius `radius`.
Mesh ConeMesh(double radius, double height, int segments = kRoundSegments);
/// An object mesh (frame O) with smooth per-vertex normals (area-weighted).
Mesh FromTriangleMesh(const objects::TriangleMesh& mesh);
/// Line segments through the given points (a polyline).
Mesh PolylineMesh(const std::vector<Eigen::Vector3d>& points);

/// The collision geometry of one URDF collision element in the link frame L (the shape's X_LG applied).
/// kMesh: the file is read (OBJ/STL/OFF/PLY through objects/mesh_io.h), polygons fan-triangulated and
/// scaled per axis by mesh_scale. Throws InputError (naming the file) if a mesh file cannot be read.
Mesh CollisionShapeMesh(const kinematics::CollisionShape& shape);

}  // namespace graspq::scene
