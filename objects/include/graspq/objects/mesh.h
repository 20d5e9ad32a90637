#pragma once
/// \file
/// Plain mesh values used across graspq::objects. No third-party types.
///
/// Frames and units: every coordinate is a position in the object frame O, in metres (p_OV for a
/// vertex V). The planner places O in the world with X_WO. Triangles are counter-clockwise seen from
/// outside, so the right-hand-rule normal (v1 - v0) x (v2 - v0) points out of the solid.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace graspq::objects {

/// A triangle mesh: vertex positions p_OV [m] and triangles as vertex index triples.
/// For an ObjectModel the mesh is closed, 2-manifold and outward oriented (see validation.h).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;   ///< p_OV, metres, frame O.
  std::vector<Eigen::Vector3i> triangles;  ///< Indices into `vertices`, counter-clockwise from outside.

  /// Number of triangles.
  std::size_t size() const { return triangles.size(); }
};

/// What a file reader produces before any checking: points and polygons of any size (>= 3 once
/// validated), possibly with duplicates, degenerate polygons and inconsistent orientation.
struct PolygonSoup {
  std::vector<Eigen::Vector3d> points;     ///< Positions [m] (already multiplied by the load scale).
  std::vector<std::vector<int>> polygons;  ///< Indices into `points`.
};

}  // namespace graspq::objects
