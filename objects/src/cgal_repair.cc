// The third CGAL translation unit (see cgal_backend.h): hole filling, 3D alpha wrapping and the
// sampled Hausdorff distances between a proxy and its input. Like the others, every CGAL failure is
// caught (Guard) and returned as data.
#define CGAL_EIGEN3_ENABLED 1  // fairing (PMP::fair) solves a sparse system with Eigen

#include <chrono>
#include <iterator>
#include <random>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/alpha_wrap_3.h>

#include "cgal_backend.h"
#include "cgal_surface_mesh.h"

namespace graspq::objects::internal {
namespace {

using Triangle = Kernel::Triangle_3;
using Halfedge = boost::graph_traits<Mesh>::halfedge_descriptor;

struct TimeBudgetExceeded {};
struct SizeBudgetExceeded {};

/// Alpha-wrap visitor that enforces the time and size budget by throwing out of the flood fill
/// (the wrapper's triangulation is then destroyed normally).
struct BudgetVisitor : CGAL::Alpha_wraps_3::internal::Wrapping_default_visitor {
  std::chrono::steady_clock::time_point deadline;
  std::size_t max_vertices = 0;
  std::size_t insertions = 0;

  template <typename Wrapper, typename P>
  void before_Steiner_point_insertion(const Wrapper& wrapper, const P&) {
    if (insertions++ % 64 == 0 && std::chrono::steady_clock::now() > deadline) throw TimeBudgetExceeded{};
    if (wrapper.triangulation().number_of_vertices() >= max_vertices) throw SizeBudgetExceeded{};
  }
};

std::vector<Point> Points(const TriangleMesh& m) {
  std::vector<Point> points;
  points.reserve(m.vertices.size());
  for (const auto& v : m.vertices) points.emplace_back(v.x(), v.y(), v.z());
  return points;
}

/// The non-degenerate triangles of `m` as CGAL triangles, with their index triples.
void Triangles(const TriangleMesh& m, const std::vector<Point>& points, std::vector<Triangle>* triangles,
               std::vector<std::array<std::size_t, 3>>* faces) {
  for (const auto& t : m.triangles) {
    const Triangle tri(points[t[0]], points[t[1]], points[t[2]]);
    if (tri.is_degenerate()) continue;
    triangles->push_back(tri);
    faces->push_back({static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                      static_cast<std::size_t>(t[2])});
  }
}

}  // namespace

bool CgalFillHoles(TriangleMesh* mesh, int max_edges, HoleFillResult* result, std::string* error) {
  *result = {};
  return Guard(error, "hole filling", [&]() {
    Mesh sm;
    if (!ToSurfaceMesh(*mesh, &sm)) {
      if (error) *error = "hole filling: not a 2-manifold oriented mesh";
      return false;
    }
    std::vector<Halfedge> cycles;
    PMP::extract_boundary_cycles(sm, std::back_inserter(cycles));
    for (const Halfedge h : cycles) {
      std::size_t edges = 0;
      for (const Halfedge e : CGAL::halfedges_around_face(h, sm)) {
        (void)e;
        ++edges;
      }
      if (static_cast<long>(edges) > max_edges) {
        ++result->too_large;
        continue;
      }
      std::vector<Mesh::Face_index> faces;
      std::vector<Mesh::Vertex_index> vertices;
      const auto r = PMP::triangulate_refine_and_fair_hole(sm, h, std::back_inserter(faces),
                                                          std::back_inserter(vertices));
      if (faces.empty()) {
        ++result->too_large;  // CGAL found no triangulation: left open, like a hole too large
        continue;
      }
      ++result->filled;
      result->added_faces += faces.size();
      if (!std::get<0>(r)) ++result->unfaired;
    }
    if (result->filled == 0) return true;
    if (!sm.is_valid(false)) {
      if (error) *error = "hole filling produced an invalid mesh";
      return false;
    }
    FromSurfaceMesh(sm, mesh);
    return true;
  });
}

WrapStatus CgalAlphaWrap(const TriangleMesh& input, double alpha, double offset, double max_seconds,
                         int max_vertices, TriangleMesh* proxy, std::string* error) {
  WrapStatus status = WrapStatus::kFailed;
  const bool ok = Guard(error, "alpha wrap", [&]() {
    const std::vector<Point> points = Points(input);
    std::vector<Triangle> triangles;
    std::vector<std::array<std::size_t, 3>> faces;
    Triangles(input, points, &triangles, &faces);
    if (faces.empty()) {
      status = WrapStatus::kNothingToWrap;
      if (error) *error = "no non-degenerate triangle to wrap";
      return false;
    }
    BudgetVisitor visitor;
    visitor.deadline = std::chrono::steady_clock::now() +
                       std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(max_seconds));
    visitor.max_vertices = static_cast<std::size_t>(max_vertices);
    Mesh out;
    try {
      CGAL::alpha_wrap_3(points, faces, alpha, offset, out, CGAL::parameters::default_values(),
                         CGAL::parameters::visitor(std::ref(visitor)));
    } catch (const TimeBudgetExceeded&) {
      status = WrapStatus::kTimeBudget;
      if (error) *error = "time budget exceeded";
      return false;
    } catch (const SizeBudgetExceeded&) {
      status = WrapStatus::kSizeBudget;
      if (error) *error = "size budget exceeded";
      return false;
    }
    out.collect_garbage();
    if (out.number_of_faces() == 0 || !CGAL::is_closed(out) || !out.is_valid(false)) {
      if (error) *error = "CGAL produced an empty or open wrap";
      return false;
    }
    FromSurfaceMesh(out, proxy);
    status = WrapStatus::kOk;
    return true;
  });
  return ok ? WrapStatus::kOk : status;
}

bool CgalHausdorff(const TriangleMesh& a, const TriangleMesh& b, int samples, double* a_to_b,
                   double* b_to_a, std::string* error) {
  return Guard(error, "Hausdorff distance", [&]() {
    using Primitive = CGAL::AABB_triangle_primitive<Kernel, std::vector<Triangle>::const_iterator>;
    using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
    const std::vector<Point> pa = Points(a), pb = Points(b);
    std::vector<Triangle> ta, tb;
    std::vector<std::array<std::size_t, 3>> fa, fb;
    Triangles(a, pa, &ta, &fa);
    Triangles(b, pb, &tb, &fb);
    if (ta.empty() || tb.empty()) {
      if (error) *error = "Hausdorff distance: a side has no non-degenerate triangle";
      return false;
    }
    auto one_sided = [samples](const std::vector<Point>& points, const std::vector<std::array<std::size_t, 3>>& faces,
                               const std::vector<Triangle>& to) {
      Tree tree(to.begin(), to.end());
      tree.accelerate_distance_queries();
      std::vector<Point> sample;
      PMP::sample_triangle_soup(points, faces, std::back_inserter(sample),
                                CGAL::parameters::use_random_uniform_sampling(true)
                                    .number_of_points_on_faces(static_cast<std::size_t>(samples))
                                    .do_sample_vertices(true)
                                    .do_sample_edges(false)
                                    .random_seed(20240611u));
      double d2 = 0;
      for (const Point& p : sample) d2 = std::max(d2, CGAL::to_double(tree.squared_distance(p)));
      return std::sqrt(d2);
    };
    *a_to_b = one_sided(pa, fa, tb);
    *b_to_a = one_sided(pb, fb, ta);
    return true;
  });
}

}  // namespace graspq::objects::internal
