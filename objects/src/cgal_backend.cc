// The one CGAL translation unit for I/O and repair (cgal_boolean.cc is the other, for the union).
// Everything CGAL can throw (CGAL::Failure_exception from its assertions, std::bad_alloc,
// std::exception) is caught (Guard, cgal_surface_mesh.h) and turned into a false return with a message.
#include "cgal_backend.h"

#include <exception>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>

#include "cgal_surface_mesh.h"

namespace graspq::objects::internal {
namespace {

struct StopCounting {};

}  // namespace

bool CgalReadPolygonSoup(const std::string& path, MeshFormat format, PolygonSoup* soup,
                         std::string* error) {
  return Guard(error, "CGAL reader", [&]() {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    bool ok = false;
    const auto np = CGAL::parameters::verbose(false);
    switch (format) {
      case MeshFormat::kObj: {
        std::ifstream in(path);
        ok = in.good() && CGAL::IO::read_OBJ(in, points, polygons, np);
        break;
      }
      case MeshFormat::kOff: {
        std::ifstream in(path);
        ok = in.good() && CGAL::IO::read_OFF(in, points, polygons, np);
        break;
      }
      case MeshFormat::kPly: {
        std::ifstream in(path, std::ios::binary);
        CGAL::IO::set_mode(in, CGAL::IO::BINARY);
        ok = in.good() && CGAL::IO::read_PLY(in, points, polygons, np);
        break;
      }
      case MeshFormat::kDae: break;  // read by Assimp (assimp_reader.cc), never here
      case MeshFormat::kStl: {
        std::vector<std::array<std::size_t, 3>> triangles;
        ok = CGAL::IO::read_STL(path, points, triangles, np);
        for (const auto& t : triangles) polygons.push_back({t[0], t[1], t[2]});
        break;
      }
    }
    if (!ok) {
      if (error) *error = "CGAL reader rejected the file (parse error or truncated)";
      return false;
    }
    soup->points.clear();
    soup->polygons.clear();
    soup->points.reserve(points.size());
    for (const auto& p : points) soup->points.emplace_back(p.x(), p.y(), p.z());
    soup->polygons.reserve(polygons.size());
    for (const auto& poly : polygons) {
      std::vector<int> ids;
      ids.reserve(poly.size());
      for (std::size_t i : poly) {
        // Out-of-range indices are kept (as -1 if they do not fit an int) and refused by the caller.
        ids.push_back(i > static_cast<std::size_t>(std::numeric_limits<int>::max())
                          ? -1
                          : static_cast<int>(i));
      }
      soup->polygons.push_back(std::move(ids));
    }
    return true;
  });
}

bool CgalTriangulatePolygon(const std::vector<Eigen::Vector3d>& corners,
                            std::vector<std::array<int, 3>>* triangles) {
  return Guard(nullptr, "triangulate polygon", [&]() {
    std::vector<Point> polyline;
    for (const auto& c : corners) polyline.emplace_back(c.x(), c.y(), c.z());
    std::vector<CGAL::Triple<int, int, int>> patch;
    PMP::triangulate_hole_polyline(polyline, std::back_inserter(patch));
    if (patch.size() != corners.size() - 2) return false;
    triangles->clear();
    for (const auto& t : patch) triangles->push_back({t.first, t.second, t.third});
    return true;
  });
}

bool CgalRemoveDegenerateFaces(TriangleMesh* mesh, std::string* error) {
  return Guard(error, "remove_degenerate_faces", [&]() {
    Mesh sm;
    if (!ToSurfaceMesh(*mesh, &sm)) {
      if (error) *error = "remove_degenerate_faces: not a 2-manifold oriented mesh";
      return false;
    }
    const bool all = PMP::remove_degenerate_faces(sm);
    sm.collect_garbage();
    if (!all || !sm.is_valid(false)) {
      if (error) *error = "CGAL could not remove every degenerate face";
      return false;
    }
    FromSurfaceMesh(sm, mesh);
    return true;
  });
}

bool CgalCountSelfIntersections(const TriangleMesh& mesh, std::size_t limit, std::size_t* count,
                                std::string* error) {
  *count = 0;
  return Guard(error, "self-intersection test", [&]() {
    Mesh sm;
    if (!ToSurfaceMesh(mesh, &sm)) {
      if (error) *error = "self-intersection test: not a 2-manifold oriented mesh";
      return false;
    }
    std::size_t n = 0;
    auto counter = boost::make_function_output_iterator(
        [&n, limit](const std::pair<Mesh::Face_index, Mesh::Face_index>&) {
          if (++n >= limit) throw StopCounting{};
        });
    try {
      PMP::self_intersections(sm, counter);
    } catch (const StopCounting&) {
    }
    *count = n;
    return true;
  });
}

}  // namespace graspq::objects::internal
