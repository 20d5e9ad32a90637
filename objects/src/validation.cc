// Mesh checking and safe repair (see validation.h for what is repaired and what is refused).
// Topology (edges, fans, components, orientation) is graspq's own code; CGAL is used behind
// cgal_backend.h for polygon triangulation, degenerate-face collapse and the self-intersection test.
#include "graspq/objects/validation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numeric>
#include <queue>
#include <unordered_map>

#include <Eigen/Geometry>

#include "cgal_backend.h"
#include "graspq/common/error.h"

namespace graspq::objects {

void RepairOptions::Validate() const {}

std::size_t MeshReport::RepairCount(const std::string& kind) const {
  std::size_t n = 0;
  for (const auto& r : repairs) {
    if (r.kind == kind) n += r.count;
  }
  return n;
}

namespace {

using Edge = std::uint64_t;
Edge EdgeKey(int a, int b) {
  const auto lo = static_cast<std::uint64_t>(std::min(a, b));
  const auto hi = static_cast<std::uint64_t>(std::max(a, b));
  return (lo << 32) | hi;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void Unite(int a, int b) { parent[Find(a)] = Find(b); }
};

struct EdgeUse {
  int face;
  bool forward;  // face traverses the edge from its lower to its higher vertex index
};

/// Topology of a triangle mesh.
struct Topology {
  std::unordered_map<Edge, std::vector<EdgeUse>> edges;
  std::size_t boundary_edges = 0, non_manifold_edges = 0, non_manifold_vertices = 0;
  std::vector<int> component;  // per face, component id (connected through edges)
  int components = 0;
};

Topology Analyze(const TriangleMesh& mesh) {
  Topology topo;
  const int nf = static_cast<int>(mesh.triangles.size());
  topo.edges.reserve(mesh.triangles.size() * 2);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      topo.edges[EdgeKey(a, b)].push_back({f, a < b});
    }
  }
  UnionFind faces(nf);
  for (const auto& [key, uses] : topo.edges) {
    if (uses.size() == 1) ++topo.boundary_edges;
    if (uses.size() > 2) ++topo.non_manifold_edges;
    for (std::size_t i = 1; i < uses.size(); ++i) faces.Unite(uses[0].face, uses[i].face);
  }
  std::unordered_map<int, int> ids;
  topo.component.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const int root = faces.Find(f);
    auto it = ids.find(root);
    if (it == ids.end()) it = ids.emplace(root, topo.components++).first;
    topo.component[f] = it->second;
  }
  // Non-manifold vertices: the faces around a vertex must form one fan (connected through the
  // manifold edges at that vertex).
  const std::size_t nv = mesh.vertices.size();
  std::vector<int> start(nv + 1, 0);
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) ++start[t[k] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> incident(start.back());
  std::vector<int> fill(start.begin(), start.end() - 1);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) incident[fill[mesh.triangles[f][k]]++] = f;
  }
  std::unordered_map<int, int> local;
  for (std::size_t v = 0; v < nv; ++v) {
    const int b = start[v], e = start[v + 1];
    if (e - b <= 1) continue;
    local.clear();
    for (int i = b; i < e; ++i) local[incident[i]] = i - b;
    UnionFind fan(e - b);
    for (int i = b; i < e; ++i) {
      const auto& t = mesh.triangles[incident[i]];
      for (int k = 0; k < 3; ++k) {
        if (t[k] == static_cast<int>(v)) continue;
        const auto& uses = topo.edges.at(EdgeKey(static_cast<int>(v), t[k]));
        if (uses.size() != 2) continue;
        for (const auto& u : uses) {
          const auto it = local.find(u.face);
          if (it != local.end()) fan.Unite(i - b, it->second);
        }
      }
    }
    int roots = 0;
    for (int i = 0; i < e - b; ++i) roots += fan.Find(i) == i ? 1 : 0;
    if (roots > 1) ++topo.non_manifold_vertices;
  }
  return topo;
}

double SignedVolume6(const TriangleMesh& mesh, const std::vector<int>& faces) {
  double v = 0;
  for (int f : faces) {
    const auto& t = mesh.triangles[f];
    v += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  }
  return v;
}

/// Generalized winding number of p with respect to the triangles `faces` (van Oosterom–Strackee).
double WindingNumber(const TriangleMesh& mesh, const std::vector<int>& faces, const Eigen::Vector3d& p) {
  double sum = 0;
  for (int f : faces) {
    const auto& t = mesh.triangles[f];
    const Eigen::Vector3d a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p,
                          c = mesh.vertices[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    sum += 2.0 * std::atan2(num, den);
  }
  return sum / (4.0 * M_PI);
}

bool IsZeroArea(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  const Eigen::Vector3d& a = mesh.vertices[t[0]];
  const Eigen::Vector3d& b = mesh.vertices[t[1]];
  const Eigen::Vector3d& c = mesh.vertices[t[2]];
  const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return (b - a).cross(c - a).norm() <= 1e-14 * l2;
}

/// Whether triangle t traverses the edge lo -> hi (as opposed to hi -> lo).
bool Forward(const Eigen::Vector3i& t, int lo, int hi) {
  for (int k = 0; k < 3; ++k) {
    if (t[k] == lo && t[(k + 1) % 3] == hi) return true;
  }
  return false;
}

struct OrientResult {
  bool orientable = true;
  std::size_t flipped = 0;     // faces whose orientation was changed
  bool outward = false;        // closed and every shell has the sign its nesting asks for
};

/// Makes orientation consistent across manifold edges and outward per shell. With apply=false
/// only counts what would change.
OrientResult Orient(TriangleMesh* mesh, const Topology& topo, bool closed, bool apply) {
  OrientResult res;
  const int nf = static_cast<int>(mesh->triangles.size());
  std::vector<signed char> flip(nf, -1);
  // Adjacency through manifold edges with the "same direction" flag.
  for (int seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    std::queue<int> q;
    q.push(seed);
    while (!q.empty()) {
      const int f = q.front();
      q.pop();
      const auto& t = mesh->triangles[f];
      for (int k = 0; k < 3; ++k) {
        const auto& uses = topo.edges.at(EdgeKey(t[k], t[(k + 1) % 3]));
        if (uses.size() != 2) continue;
        const int g = uses[0].face == f ? uses[1].face : uses[0].face;
        if (g == f) continue;
        // Consistent if the two faces traverse the edge in opposite directions (after flips).
        const int a = t[k], b = t[(k + 1) % 3];
        const bool mine = (a < b) != (flip[f] == 1);
        const signed char want = static_cast<signed char>(Forward(mesh->triangles[g], std::min(a, b), std::max(a, b)) == mine ? 1 : 0);
        if (flip[g] < 0) {
          flip[g] = want;
          q.push(g);
        } else if (flip[g] != want) {
          res.orientable = false;
        }
      }
    }
  }
  auto oriented_copy = [&](int f) {
    Eigen::Vector3i t = mesh->triangles[f];
    if (flip[f] == 1) std::swap(t[1], t[2]);
    return t;
  };
  TriangleMesh consistent = *mesh;
  for (int f = 0; f < nf; ++f) consistent.triangles[f] = oriented_copy(f);
  // Shell orientation by nesting depth parity (inner shells of a hollow solid face the cavity).
  std::vector<std::vector<int>> shells(topo.components);
  for (int f = 0; f < nf; ++f) shells[topo.component[f]].push_back(f);
  std::vector<Eigen::AlignedBox3d> boxes(shells.size());
  std::vector<double> vol(shells.size());
  for (std::size_t s = 0; s < shells.size(); ++s) {
    for (int f : shells[s]) {
      for (int k = 0; k < 3; ++k) boxes[s].extend(consistent.vertices[consistent.triangles[f][k]]);
    }
    vol[s] = SignedVolume6(consistent, shells[s]);
  }
  std::vector<bool> flip_shell(shells.size(), false);
  bool outward = closed && res.orientable;
  for (std::size_t s = 0; s < shells.size(); ++s) {
    int depth = 0;
    if (closed && res.orientable && shells.size() > 1) {
      // A point of shell s: the centroid of its largest face.
      int best = shells[s][0];
      double best_area = -1;
      for (int f : shells[s]) {
        const auto& t = consistent.triangles[f];
        const double a = (consistent.vertices[t[1]] - consistent.vertices[t[0]])
                             .cross(consistent.vertices[t[2]] - consistent.vertices[t[0]])
                             .norm();
        if (a > best_area) best_area = a, best = f;
      }
      const auto& t = consistent.triangles[best];
      const Eigen::Vector3d p =
          (consistent.vertices[t[0]] + consistent.vertices[t[1]] + consistent.vertices[t[2]]) / 3.0;
      for (std::size_t o = 0; o < shells.size(); ++o) {
        if (o == s || !boxes[o].contains(boxes[s])) continue;
        if (std::abs(WindingNumber(consistent, shells[o], p)) > 0.5) ++depth;
      }
    }
    const bool want_positive = depth % 2 == 0;
    if (closed && res.orientable && vol[s] != 0 && (vol[s] > 0) != want_positive) flip_shell[s] = true;
    if (vol[s] == 0) outward = false;
  }
  for (int f = 0; f < nf; ++f) {
    if (flip_shell[topo.component[f]]) flip[f] = static_cast<signed char>(1 - flip[f]);
    if (flip[f] == 1) ++res.flipped;
  }
  res.outward = outward;
  if (apply) {
    for (int f = 0; f < nf; ++f) {
      if (flip[f] == 1) std::swap(mesh->triangles[f][1], mesh->triangles[f][2]);
    }
  }
  return res;
}

void AddRepair(MeshReport* report, const std::string& kind, std::size_t count) {
  if (count > 0) report->repairs.push_back({kind, count});
}

/// Removes vertices no triangle uses; returns how many.
std::size_t Compact(TriangleMesh* mesh) {
  std::vector<int> map(mesh->vertices.size(), -1);
  std::vector<Eigen::Vector3d> kept;
  for (auto& t : mesh->triangles) {
    for (int k = 0; k < 3; ++k) {
      int& m = map[t[k]];
      if (m < 0) {
        m = static_cast<int>(kept.size());
        kept.push_back(mesh->vertices[t[k]]);
      }
      t[k] = m;
    }
  }
  const std::size_t removed = mesh->vertices.size() - kept.size();
  mesh->vertices = std::move(kept);
  return removed;
}

CheckedMesh CheckTriangles(TriangleMesh mesh, const RepairOptions& options, MeshReport report) {
  const bool repair = options.repair;
  const std::string& src = report.source;
  // 1. Stitch: merge vertices at exactly the same position.
  if (repair) {
    std::map<std::array<double, 3>, int> seen;
    std::vector<int> map(mesh.vertices.size());
    std::size_t merged = 0;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const auto& v = mesh.vertices[i];
      const auto [it, inserted] = seen.emplace(std::array<double, 3>{v.x(), v.y(), v.z()}, static_cast<int>(i));
      map[i] = it->second;
      if (!inserted) ++merged;
    }
    for (auto& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) t[k] = map[t[k]];
    }
    AddRepair(&report, "merged_duplicate_vertices", merged);
  }
  // 2. Faces with a repeated vertex.
  {
    std::vector<Eigen::Vector3i> kept;
    kept.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
      if (t[0] != t[1] && t[1] != t[2] && t[2] != t[0]) kept.push_back(t);
    }
    const std::size_t removed = mesh.triangles.size() - kept.size();
    if (repair) {
      AddRepair(&report, "removed_degenerate_faces", removed);
      mesh.triangles = std::move(kept);
    } else if (removed > 0) {
      report.problems.push_back(::graspq::internal::Concat(removed, " faces with a repeated vertex"));
    }
  }
  // 3. Duplicate faces (same vertex set).
  {
    std::map<std::array<int, 3>, std::vector<int>> by_set;
    for (int f = 0; f < static_cast<int>(mesh.triangles.size()); ++f) {
      std::array<int, 3> key{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2]};
      std::sort(key.begin(), key.end());
      by_set[key].push_back(f);
    }
    std::vector<bool> drop(mesh.triangles.size(), false);
    std::size_t removed = 0;
    auto parity = [&](int f) {  // which of the two cyclic orders of the vertex set
      const auto& t = mesh.triangles[f];
      const int r = (t[0] < t[1] && t[0] < t[2]) ? 0 : (t[1] < t[2] ? 1 : 2);
      return t[(r + 1) % 3] < t[(r + 2) % 3] ? 0 : 1;
    };
    for (const auto& [key, fs] : by_set) {
      if (fs.size() < 2) continue;
      int pos = 0, neg = 0;
      for (int f : fs) (parity(f) == 0 ? pos : neg)++;
      // Opposite pairs cancel (an internal double wall); the rest collapse to one face.
      const int keep_class = pos > neg ? 0 : (neg > pos ? 1 : -1);
      bool kept = false;
      for (int f : fs) {
        if (keep_class >= 0 && !kept && parity(f) == keep_class) {
          kept = true;
          continue;
        }
        drop[f] = true;
        ++removed;
      }
    }
    if (repair) {
      std::vector<Eigen::Vector3i> kept;
      for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
        if (!drop[f]) kept.push_back(mesh.triangles[f]);
      }
      mesh.triangles = std::move(kept);
      AddRepair(&report, "removed_duplicate_faces", removed);
    } else if (removed > 0) {
      report.problems.push_back(::graspq::internal::Concat(removed, " duplicate faces"));
    }
  }
  AddRepair(&report, "removed_unreferenced_vertices", Compact(&mesh));
  GRASPQ_THROW_UNLESS(!mesh.triangles.empty(), "mesh '", src,
                      "': no usable face left (all faces are degenerate or duplicates)");

  // 4. Topology, orientation, degenerate (zero-area) faces; a second pass after the CGAL collapse.
  Topology topo = Analyze(mesh);
  for (int pass = 0; pass < 2; ++pass) {
    const bool manifold = topo.non_manifold_edges == 0 && topo.non_manifold_vertices == 0;
    const bool closed = topo.boundary_edges == 0;
    if (!manifold) break;
    const OrientResult o = Orient(&mesh, topo, closed, repair);
    if (!o.orientable) break;
    if (repair) {
      AddRepair(&report, "reoriented_faces", o.flipped);
    }
    if (pass == 1) break;
    std::size_t zero = 0;
    for (const auto& t : mesh.triangles) zero += IsZeroArea(mesh, t) ? 1 : 0;
    if (zero == 0 || !repair) break;
    TriangleMesh collapsed = mesh;
    std::string error;
    if (internal::CgalRemoveDegenerateFaces(&collapsed, &error)) {
      const Topology t2 = Analyze(collapsed);
      std::size_t left = 0;
      for (const auto& t : collapsed.triangles) left += IsZeroArea(collapsed, t) ? 1 : 0;
      if (t2.boundary_edges <= topo.boundary_edges && t2.non_manifold_edges == 0 &&
          t2.non_manifold_vertices == 0 && !collapsed.triangles.empty() && left < zero) {
        // CGAL collapses or flips: count the zero-area faces that are gone.
        AddRepair(&report, "removed_degenerate_faces", zero - left);
        mesh = std::move(collapsed);
        topo = t2;
        continue;
      }
    }
    report.warnings.push_back(::graspq::internal::Concat(zero, " zero-area faces could not be collapsed (", error,
                                               "); they are kept and ignored by the queries"));
    break;
  }

  // 5. Final state.
  const OrientResult final_o = Orient(&mesh, topo, topo.boundary_edges == 0, false);
  report.vertices = mesh.vertices.size();
  report.triangles = mesh.triangles.size();
  report.components = static_cast<std::size_t>(topo.components);
  report.boundary_edges = topo.boundary_edges;
  report.non_manifold_edges = topo.non_manifold_edges;
  report.non_manifold_vertices = topo.non_manifold_vertices;
  report.closed = topo.boundary_edges == 0;
  report.manifold = topo.non_manifold_edges == 0 && topo.non_manifold_vertices == 0;
  report.oriented = report.manifold && final_o.orientable && final_o.flipped == 0;
  report.outward = report.closed && report.oriented && final_o.outward;
  report.degenerate_faces = 0;
  for (const auto& t : mesh.triangles) report.degenerate_faces += IsZeroArea(mesh, t) ? 1 : 0;
  if (!repair && report.degenerate_faces > 0) {
    report.problems.push_back(::graspq::internal::Concat(report.degenerate_faces, " zero-area faces"));
  }
  if (!report.closed) {
    report.problems.push_back(::graspq::internal::Concat(
        "open surface: ", topo.boundary_edges,
        " boundary edges (holes); volume, mass properties and inside tests need a closed surface"));
  }
  if (topo.non_manifold_edges > 0) {
    report.problems.push_back(
        ::graspq::internal::Concat("not 2-manifold: ", topo.non_manifold_edges, " edges shared by more than two faces"));
  }
  if (topo.non_manifold_vertices > 0) {
    report.problems.push_back(::graspq::internal::Concat("not 2-manifold: ", topo.non_manifold_vertices,
                                               " vertices where separate surface sheets touch"));
  }
  if (report.manifold && !final_o.orientable) {
    report.problems.push_back("not orientable (no consistent choice of inside and outside)");
  } else if (report.manifold && final_o.flipped > 0) {
    report.problems.push_back(::graspq::internal::Concat(
        final_o.flipped, " faces are inconsistently oriented or the surface faces inward",
        repair ? "" : " (repair is off)"));
  }
  if (report.closed && report.oriented && !final_o.outward) {
    report.problems.push_back("a shell encloses zero volume (flat)");
  }
  if (options.check_self_intersections && report.manifold && final_o.orientable) {
    std::size_t pairs = 0;
    std::string error;
    if (internal::CgalCountSelfIntersections(mesh, 1000, &pairs, &error)) {
      report.self_intersection_checked = true;
      report.self_intersecting_pairs = pairs;
      if (pairs > 0) {
        const std::string msg = ::graspq::internal::Concat("self-intersecting: ", pairs >= 1000 ? "at least " : "",
                                                 pairs, " pairs of faces intersect");
        if (options.allow_self_intersections) {
          report.warnings.push_back(msg + " (allowed: volume and inside tests may be wrong)");
        } else {
          report.problems.push_back(msg);
        }
      }
    } else {
      report.warnings.push_back("self-intersection test failed: " + error);
    }
  }
  return {std::move(mesh), std::move(report)};
}

}  // namespace

CheckedMesh CheckAndRepairMesh(const PolygonSoup& soup, const RepairOptions& options,
                               const std::string& source) {
  options.Validate();
  GRASPQ_THROW_UNLESS(!soup.polygons.empty(), "mesh '", source, "': empty mesh (no faces)");
  const int nv = static_cast<int>(soup.points.size());
  for (std::size_t i = 0; i < soup.points.size(); ++i) {
    GRASPQ_THROW_UNLESS(soup.points[i].allFinite(), "mesh '", source, "': vertex ", i,
                        " has a non-finite coordinate (", soup.points[i].transpose(), ")");
  }
  MeshReport report;
  report.source = source;
  report.input_vertices = soup.points.size();
  report.input_polygons = soup.polygons.size();
  TriangleMesh mesh;
  mesh.vertices = soup.points;
  std::size_t triangulated = 0;
  std::vector<Eigen::Vector3d> corners;
  std::vector<std::array<int, 3>> tris;
  for (std::size_t f = 0; f < soup.polygons.size(); ++f) {
    const auto& poly = soup.polygons[f];
    GRASPQ_THROW_UNLESS(poly.size() >= 3, "mesh '", source, "': face ", f, " has ", poly.size(),
                        " vertices (needs at least 3)");
    for (int id : poly) {
      GRASPQ_THROW_UNLESS(id >= 0 && id < nv, "mesh '", source, "': face ", f, " refers to vertex ",
                          id, " but there are ", nv, " vertices");
    }
    if (poly.size() == 3) {
      mesh.triangles.emplace_back(poly[0], poly[1], poly[2]);
      continue;
    }
    ++triangulated;
    corners.clear();
    for (int id : poly) corners.push_back(soup.points[id]);
    bool ok = false;
    if (poly.size() > 4) ok = internal::CgalTriangulatePolygon(corners, &tris);
    if (ok) {
      for (const auto& t : tris) mesh.triangles.emplace_back(poly[t[0]], poly[t[1]], poly[t[2]]);
    } else if (poly.size() == 4) {
      // Quad: split along the shorter diagonal.
      const bool d02 = (corners[0] - corners[2]).squaredNorm() <= (corners[1] - corners[3]).squaredNorm();
      if (d02) {
        mesh.triangles.emplace_back(poly[0], poly[1], poly[2]);
        mesh.triangles.emplace_back(poly[0], poly[2], poly[3]);
      } else {
        mesh.triangles.emplace_back(poly[0], poly[1], poly[3]);
        mesh.triangles.emplace_back(poly[1], poly[2], poly[3]);
      }
    } else {
      for (std::size_t k = 1; k + 1 < poly.size(); ++k) mesh.triangles.emplace_back(poly[0], poly[k], poly[k + 1]);
    }
  }
  AddRepair(&report, "triangulated_polygons", triangulated);
  return CheckTriangles(std::move(mesh), options, std::move(report));
}

CheckedMesh CheckAndRepairMesh(const TriangleMesh& mesh, const RepairOptions& options,
                               const std::string& source) {
  PolygonSoup soup;
  soup.points = mesh.vertices;
  soup.polygons.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) soup.polygons.push_back({t[0], t[1], t[2]});
  return CheckAndRepairMesh(soup, options, source);
}

}  // namespace graspq::objects
