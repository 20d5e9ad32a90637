// Mesh checking and safe repair (see validation.h for what is repaired and what is refused).
// Topology (edges, fans, components, orientation) is graspq's own code; CGAL is used behind
// cgal_backend.h for polygon triangulation, degenerate-face collapse and the self-intersection test.
#include "graspq/objects/validation.h"

#include <algorithm>
#include <chrono>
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

const char* RepairModeName(RepairMode mode) {
  switch (mode) {
    case RepairMode::kAuto: return "auto";
    case RepairMode::kTopology: return "topology";
    case RepairMode::kWrap: return "wrap";
    case RepairMode::kNone: return "none";
  }
  return "?";
}

RepairMode ParseRepairMode(const std::string& name, const std::string& what) {
  for (RepairMode m : {RepairMode::kAuto, RepairMode::kTopology, RepairMode::kWrap, RepairMode::kNone}) {
    if (name == RepairModeName(m)) return m;
  }
  throw InputError(::graspq::internal::Concat(what, ": '", name, "' is not one of auto, topology, wrap, none"));
}

const char* SurfaceSourceName(SurfaceSource source) {
  switch (source) {
    case SurfaceSource::kInput: return "input";
    case SurfaceSource::kRepaired: return "repaired";
    case SurfaceSource::kProxy: return "alpha_wrap_proxy";
  }
  return "?";
}

void RepairOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(merge_tolerance) && merge_tolerance >= 0 && merge_tolerance <= 1e-2,
                      "repair options: merge_tolerance ", merge_tolerance, " must be in [0, 0.01]");
  GRASPQ_THROW_UNLESS(max_hole_edges >= 0, "repair options: max_hole_edges ", max_hole_edges, " must be >= 0");
  GRASPQ_THROW_UNLESS(std::isfinite(wrap_alpha) && wrap_alpha >= 0, "repair options: wrap_alpha ", wrap_alpha,
                      " m must be finite and >= 0 (0: from the bounding box)");
  GRASPQ_THROW_UNLESS(std::isfinite(wrap_offset) && wrap_offset >= 0, "repair options: wrap_offset ",
                      wrap_offset, " m must be finite and >= 0 (0: alpha / 30)");
  GRASPQ_THROW_UNLESS(wrap_alpha == 0 || wrap_offset < wrap_alpha, "repair options: wrap_offset ", wrap_offset,
                      " m must be smaller than wrap_alpha ", wrap_alpha, " m");
  GRASPQ_THROW_UNLESS(std::isfinite(max_wrap_seconds) && max_wrap_seconds > 0, "repair options: max_wrap_seconds ",
                      max_wrap_seconds, " must be finite and > 0");
  GRASPQ_THROW_UNLESS(std::isfinite(hand_fingertip_width) && hand_fingertip_width >= 0,
                      "repair options: hand_fingertip_width ", hand_fingertip_width, " m must be finite and >= 0");
  GRASPQ_THROW_UNLESS(max_wrap_vertices > 0, "repair options: max_wrap_vertices ", max_wrap_vertices, " must be > 0");
  GRASPQ_THROW_UNLESS(std::isfinite(max_wrap_ratio) && max_wrap_ratio > 0, "repair options: max_wrap_ratio ",
                      max_wrap_ratio, " must be finite and > 0");
}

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

/// Removes vertices no triangle uses, keeping the order of the others; returns how many.
std::size_t Compact(TriangleMesh* mesh) {
  std::vector<int> map(mesh->vertices.size(), -1);
  for (const auto& t : mesh->triangles) {
    for (int k = 0; k < 3; ++k) map[t[k]] = 0;
  }
  std::vector<Eigen::Vector3d> kept;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (map[i] < 0) continue;
    map[i] = static_cast<int>(kept.size());
    kept.push_back(mesh->vertices[i]);
  }
  for (auto& t : mesh->triangles) {
    for (int k = 0; k < 3; ++k) t[k] = map[t[k]];
  }
  const std::size_t removed = mesh->vertices.size() - kept.size();
  mesh->vertices = std::move(kept);
  return removed;
}

/// Which steps one run of CheckTriangles does (the modes combine them, see CheckAndRepairMesh).
struct Stage {
  bool repair = true;             // false: report only (RepairMode::kNone)
  bool split_non_manifold = true; // split non-manifold vertices
  double weld_distance = 0.0;     // > 0: weld vertices closer than this [m]
  int max_hole_edges = 0;         // > 0: fill holes up to this many boundary edges
};

/// Welds vertices closer than `tol` (greedy in index order: a vertex joins the first kept vertex
/// within tol, found through a hash grid of cell size tol). Returns how many were welded; 0 without
/// change if the coordinates are too large for the grid.
std::size_t Weld(TriangleMesh* mesh, double tol) {
  if (!(tol > 0)) return 0;
  for (const auto& v : mesh->vertices) {
    if ((v / tol).cwiseAbs().maxCoeff() > 1e15) return 0;
  }
  struct Hash {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
      return static_cast<std::size_t>(k[0] * 73856093LL ^ k[1] * 19349663LL ^ k[2] * 83492791LL);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, Hash> grid;
  std::vector<int> map(mesh->vertices.size());
  std::size_t welded = 0;
  for (std::size_t i = 0; i < mesh->vertices.size(); ++i) {
    const Eigen::Vector3d& p = mesh->vertices[i];
    const std::array<std::int64_t, 3> c{static_cast<std::int64_t>(std::floor(p.x() / tol)),
                                        static_cast<std::int64_t>(std::floor(p.y() / tol)),
                                        static_cast<std::int64_t>(std::floor(p.z() / tol))};
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (int r : it->second) {
            if ((mesh->vertices[r] - p).norm() <= tol) {
              found = r;
              break;
            }
          }
        }
      }
    }
    if (found >= 0) {
      map[i] = found;
      ++welded;
    } else {
      map[i] = static_cast<int>(i);
      grid[c].push_back(static_cast<int>(i));
    }
  }
  for (auto& t : mesh->triangles) {
    for (int k = 0; k < 3; ++k) t[k] = map[t[k]];
  }
  return welded;
}

/// Gives every fan of faces around a non-manifold vertex but the first its own copy of the vertex
/// (fans as in Analyze: faces connected through manifold edges at the vertex). Returns how many
/// vertices were added.
std::size_t SplitNonManifoldVertices(TriangleMesh* mesh, const Topology& topo) {
  const std::vector<Eigen::Vector3i> original = mesh->triangles;  // topo's edges refer to these
  const std::size_t nv = mesh->vertices.size();
  const int nf = static_cast<int>(mesh->triangles.size());
  std::vector<std::vector<int>> incident(nv);
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) incident[mesh->triangles[f][k]].push_back(f);
  }
  std::size_t added = 0;
  std::unordered_map<int, int> local;
  for (std::size_t v = 0; v < nv; ++v) {
    const std::vector<int>& fs = incident[v];
    if (fs.size() <= 1) continue;
    local.clear();
    for (std::size_t i = 0; i < fs.size(); ++i) local[fs[i]] = static_cast<int>(i);
    UnionFind fan(fs.size());
    for (std::size_t i = 0; i < fs.size(); ++i) {
      const auto& t = original[fs[i]];
      for (int k = 0; k < 3; ++k) {
        if (t[k] == static_cast<int>(v)) continue;
        const auto& uses = topo.edges.at(EdgeKey(static_cast<int>(v), t[k]));
        if (uses.size() != 2) continue;
        for (const auto& u : uses) {
          const auto it = local.find(u.face);
          if (it != local.end()) fan.Unite(static_cast<int>(i), it->second);
        }
      }
    }
    std::map<int, int> copy_of_root;  // fan root -> vertex index (the first fan keeps v)
    for (std::size_t i = 0; i < fs.size(); ++i) {
      const int root = fan.Find(static_cast<int>(i));
      auto it = copy_of_root.find(root);
      if (it == copy_of_root.end()) {
        int id = static_cast<int>(v);
        if (!copy_of_root.empty()) {
          id = static_cast<int>(mesh->vertices.size());
          const Eigen::Vector3d p = mesh->vertices[v];
          mesh->vertices.push_back(p);
          ++added;
        }
        it = copy_of_root.emplace(root, id).first;
      }
      for (int k = 0; k < 3; ++k) {
        if (original[fs[i]][k] == static_cast<int>(v)) mesh->triangles[fs[i]][k] = it->second;
      }
    }
  }
  return added;
}

CheckedMesh CheckTriangles(TriangleMesh mesh, const RepairOptions& options, const Stage& stage, MeshReport report) {
  const bool repair = stage.repair;
  const std::string& src = report.source;
  if (repair && stage.weld_distance > 0) {
    AddRepair(&report, "welded_near_duplicate_vertices", Weld(&mesh, stage.weld_distance));
    report.repair.merge_distance = stage.weld_distance;
  }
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

  // 4. Topology: split non-manifold vertices, fill small holes (oriented first: CGAL needs a
  // halfedge mesh), then orientation and degenerate (zero-area) faces, a second pass after the CGAL
  // collapse.
  Topology topo = Analyze(mesh);
  if (repair && stage.split_non_manifold && topo.non_manifold_vertices > 0) {
    AddRepair(&report, "split_non_manifold_vertices", SplitNonManifoldVertices(&mesh, topo));
    topo = Analyze(mesh);
  }
  if (repair && stage.max_hole_edges > 0 && topo.boundary_edges > 0 && topo.non_manifold_edges == 0 &&
      topo.non_manifold_vertices == 0) {
    TriangleMesh oriented = mesh;
    if (Orient(&oriented, topo, false, true).orientable) {
      internal::HoleFillResult filled;
      std::string error;
      if (internal::CgalFillHoles(&oriented, stage.max_hole_edges, &filled, &error)) {
        if (filled.filled > 0) {
          AddRepair(&report, "filled_holes", filled.filled);
          AddRepair(&report, "filled_hole_faces", filled.added_faces);
          report.repair.filled_holes = filled.filled;
          report.repair.unfaired_holes = filled.unfaired;
          if (filled.unfaired > 0) {
            report.warnings.push_back(::graspq::internal::Concat(
                filled.unfaired, " filled holes could not be faired (triangulated and refined only)"));
          }
          mesh = std::move(oriented);
          topo = Analyze(mesh);
        }
        if (filled.too_large > 0) {
          report.warnings.push_back(::graspq::internal::Concat(filled.too_large, " holes have more than ",
                                                               stage.max_hole_edges,
                                                               " boundary edges (or no triangulation) and are left open"));
        }
      } else {
        report.warnings.push_back("hole filling failed: " + error);
      }
    }
  }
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

/// Signed volume of all triangles [m³] (divergence theorem; meaningful for a closed mesh only).
double SignedVolume(const TriangleMesh& mesh) {
  std::vector<int> all(mesh.triangles.size());
  std::iota(all.begin(), all.end(), 0);
  return SignedVolume6(mesh, all) / 6.0;
}

/// The input's bounding-box diagonal over the vertices that faces use [m].
double UsedDiagonal(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[t[k]]);
  }
  return box.isEmpty() ? 0.0 : box.diagonal().norm();
}

/// Alpha-wraps `input` (see RepairOptions for alpha, offset and the budget) and checks the proxy.
/// \throws InputError naming the source if there is nothing to wrap, the budget is exceeded or CGAL
///         fails.
CheckedMesh Wrap(const TriangleMesh& input, const RepairOptions& options, MeshReport report) {
  const std::string src = report.source;
  const double diagonal = UsedDiagonal(input);
  GRASPQ_THROW_UNLESS(diagonal > 0, "mesh '", src, "': cannot wrap: every vertex is at the same point");
  double alpha = options.wrap_alpha > 0 ? options.wrap_alpha : diagonal / 20.0;
  if (options.wrap_alpha == 0 && options.hand_fingertip_width > 0) {
    alpha = std::min(alpha, 0.5 * options.hand_fingertip_width);
  }
  const double offset = options.wrap_offset > 0 ? options.wrap_offset : alpha / 30.0;
  GRASPQ_THROW_UNLESS(offset < alpha, "mesh '", src, "': wrap offset ", offset, " m must be below alpha ", alpha, " m");
  GRASPQ_THROW_UNLESS(diagonal / alpha <= options.max_wrap_ratio, "mesh '", src, "': alpha wrap with alpha = ",
                      alpha, " m on a bounding box of diagonal ", diagonal, " m exceeds the size budget (ratio ",
                      diagonal / alpha, " > ", options.max_wrap_ratio,
                      ", the proxy would have ~(ratio)^2 triangles): check the mesh's units (--object-scale) "
                      "or use a larger alpha");
  TriangleMesh proxy;
  std::string error;
  const auto start = std::chrono::steady_clock::now();
  const internal::WrapStatus status = internal::CgalAlphaWrap(input, alpha, offset, options.max_wrap_seconds,
                                                              options.max_wrap_vertices, &proxy, &error);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  switch (status) {
    case internal::WrapStatus::kOk: break;
    case internal::WrapStatus::kNothingToWrap:
      throw InputError(::graspq::internal::Concat("mesh '", src, "': cannot wrap: all faces are degenerate (zero area)"));
    case internal::WrapStatus::kTimeBudget:
      throw InputError(::graspq::internal::Concat("mesh '", src, "': alpha wrap (alpha ", alpha, " m, offset ", offset,
                                                  " m) exceeded its time budget of ", options.max_wrap_seconds,
                                                  " s: use a larger alpha or repair the mesh beforehand"));
    case internal::WrapStatus::kSizeBudget:
      throw InputError(::graspq::internal::Concat("mesh '", src, "': alpha wrap (alpha ", alpha, " m, offset ", offset,
                                                  " m) exceeded its size budget of ", options.max_wrap_vertices,
                                                  " Delaunay vertices: use a larger alpha or check the units"));
    case internal::WrapStatus::kFailed:
      throw InputError(::graspq::internal::Concat("mesh '", src, "': alpha wrap failed: ", error));
  }
  RepairOptions proxy_options = options;
  proxy_options.allow_self_intersections = false;
  Stage stage;  // the proxy is manifold by construction: only exact, combinatorial steps may apply
  report.repairs.push_back({"alpha_wrap", proxy.triangles.size()});
  CheckedMesh checked = CheckTriangles(std::move(proxy), proxy_options, stage, std::move(report));
  RepairReport& r = checked.report.repair;
  r.surface = SurfaceSource::kProxy;
  r.wrapped = true;
  r.alpha = alpha;
  r.offset = offset;
  r.wrap_seconds = seconds;
  r.proxy_triangles = checked.mesh.triangles.size();
  if (!internal::CgalHausdorff(input, checked.mesh, 10000, &r.hausdorff_input_to_proxy,
                               &r.hausdorff_proxy_to_input, &error)) {
    checked.report.warnings.push_back("Hausdorff distance not computed: " + error);
  }
  // A proxy much thinner than alpha is a shell around an open surface (a hole wider than alpha let
  // the wrap inside) or around a sheet: its volume and inertia are not the object's.
  double area = 0;
  for (const auto& t : checked.mesh.triangles) {
    const auto& v = checked.mesh.vertices;
    area += 0.5 * (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).norm();
  }
  const double thickness = area > 0 ? 2 * SignedVolume(checked.mesh) / area : 0.0;
  if (thickness < alpha) {
    checked.report.warnings.push_back(::graspq::internal::Concat(
        "the alpha-wrap proxy is a thin shell (mean thickness ", thickness, " m < alpha ", alpha,
        " m): the input is probably open with a hole wider than alpha, or a sheet; its mass properties are "
        "the shell's, not the object's (pass a larger alpha to close the hole)"));
  }
  if (!checked.report.usable()) {
    std::string why;
    for (const auto& p : checked.report.problems) why += (why.empty() ? "" : "; ") + p;
    throw InputError(::graspq::internal::Concat("mesh '", src, "': the alpha-wrap proxy is not a valid solid (", why,
                                                "); this is a bug, please report the mesh"));
  }
  return checked;
}

/// The pipeline of each RepairMode (see validation.h).
CheckedMesh RepairByMode(TriangleMesh input, const RepairOptions& options, MeshReport report) {
  auto finish = [](CheckedMesh c) {
    if (c.report.repair.surface != SurfaceSource::kProxy) {
      bool changed = false;
      for (const auto& r : c.report.repairs) changed = changed || r.count > 0;
      c.report.repair.surface = changed ? SurfaceSource::kRepaired : SurfaceSource::kInput;
    }
    c.report.repair.volume = SignedVolume(c.mesh);
    return c;
  };
  Stage stage;
  switch (options.mode) {
    case RepairMode::kNone:
      stage.repair = false;
      stage.split_non_manifold = false;
      return finish(CheckTriangles(std::move(input), options, stage, std::move(report)));
    case RepairMode::kTopology:
      return finish(CheckTriangles(std::move(input), options, stage, std::move(report)));
    case RepairMode::kWrap:
      return finish(Wrap(input, options, std::move(report)));
    case RepairMode::kAuto: break;
  }
  // kAuto: the exact steps first; a mesh that is valid after them is used as it is.
  CheckedMesh first = CheckTriangles(input, options, stage, report);
  if (first.report.usable()) return finish(std::move(first));
  stage.weld_distance = options.merge_tolerance * UsedDiagonal(input);
  stage.max_hole_edges = options.max_hole_edges;
  CheckedMesh second = CheckTriangles(input, options, stage, report);
  if (second.report.usable()) {
    second.report.repair.input_problems = first.report.problems;
    return finish(std::move(second));
  }
  report.repair.input_problems = second.report.problems;
  std::string why;
  for (const auto& p : second.report.problems) why += (why.empty() ? "" : "; ") + p;
  CheckedMesh wrapped = Wrap(input, options, std::move(report));
  wrapped.report.warnings.push_back("not a valid solid after repair (" + why +
                                    "): using its alpha-wrap proxy instead");
  return finish(std::move(wrapped));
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
  report.repair.mode = options.mode;
  report.repair.input_volume = SignedVolume(mesh);
  return RepairByMode(std::move(mesh), options, std::move(report));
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
