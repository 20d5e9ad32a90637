#pragma once
/// \file
/// Reading and writing mesh files. Reading uses CGAL's I/O (OBJ, STL ascii and binary, OFF, PLY
/// ascii and binary) and Assimp for COLLADA (.dae: node transforms and <unit meter> applied, <up_axis>
/// ignored as ROS tools do); writing is graspq's own small writer (used to produce data/objects; no DAE).
///
/// Units: files are often in millimetres; `scale` multiplies the file coordinates to give metres
/// (0.001 for a file in mm). graspq works in metres inside.

#include <string>

#include "graspq/objects/mesh.h"

namespace graspq::objects {

/// The mesh file formats graspq reads and writes.
enum class MeshFormat { kObj, kStl, kOff, kPly, kDae };

/// "obj", "stl", "off", "ply", "dae".
const char* MeshFormatName(MeshFormat format);

/// Format from the file extension (case-insensitive: .obj .stl .off .ply .dae).
/// \throws InputError naming the path and the extension if it is none of these.
MeshFormat MeshFormatFromPath(const std::string& path);

/// Reads the points and polygons of a mesh file and multiplies coordinates by `scale`.
/// Checks everything a reader may let through: the file exists and parses, it has at least one
/// polygon, every polygon has >= 3 indices that are in range, and every coordinate is finite.
/// Never crashes on broken input: CGAL reader failures and exceptions are translated.
/// \param scale file units -> metres; > 0 and finite.
/// \throws InputError naming the file and the problem (missing, unknown extension, parse error,
///         empty, index out of range, NaN/Inf coordinate, ...).
PolygonSoup ReadPolygonSoup(const std::string& path, double scale = 1.0);

/// Writes `mesh` to `path` in the format given by the extension (OBJ/OFF/PLY as ASCII, STL as
/// binary), coordinates divided by `scale` (so `scale` has the same meaning as for reading).
/// Not atomic: callers that need all-or-nothing output write to a temporary and rename.
/// \throws InputError naming the path if the extension is unknown or the file cannot be written.
void WriteMesh(const std::string& path, const TriangleMesh& mesh, double scale = 1.0);

}  // namespace graspq::objects
