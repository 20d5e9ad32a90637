// Closest point on a triangle mesh with an AABB tree; sign from angle-weighted pseudo-normals.
#include "graspq/objects/surface_bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <unordered_map>

#include "graspq/common/error.h"

namespace graspq::objects {
namespace {

// Regions of a triangle (a, b, c) for the closest point.
enum Region { kVa = 0, kVb = 1, kVc = 2, kEab = 3, kEbc = 4, kEca = 5, kFace = 6 };

/// Closest point on segment [a, b] to p; t in [0, 1].
Eigen::Vector3d ClosestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, double* t) {
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  *t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return a + *t * ab;
}

/// Ericson, Real-Time Collision Detection, 5.1.5, with the Voronoi region reported.
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c, int* region) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return *region = kVa, a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return *region = kVb, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return *region = kEab, a + v * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return *region = kVc, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return *region = kEca, a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return *region = kEbc, b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  *region = kFace;
  return a + ab * v + ac * w;
}

/// Degenerate (zero-area) triangle: closest point over its three edges.
Eigen::Vector3d ClosestOnDegenerate(const Eigen::Vector3d& p, const Eigen::Vector3d* v, int* region) {
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d out = v[0];
  for (int k = 0; k < 3; ++k) {
    double t;
    const Eigen::Vector3d q = ClosestOnSegment(p, v[k], v[(k + 1) % 3], &t);
    const double d = (q - p).squaredNorm();
    if (d < best) {
      best = d;
      out = q;
      *region = t <= 0 ? k : (t >= 1 ? (k + 1) % 3 : kEab + k);
    }
  }
  return out;
}

double BoxDistance2(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  return (p - p.cwiseMax(box.min()).cwiseMin(box.max())).squaredNorm();
}

std::uint64_t Key(int a, int b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}

}  // namespace

SurfaceBvh::SurfaceBvh(const TriangleMesh& mesh) : mesh_(mesh) {
  const int nf = static_cast<int>(mesh_.triangles.size());
  const int nv = static_cast<int>(mesh_.vertices.size());
  GRASPQ_THROW_UNLESS(nf > 0, "SurfaceBvh: mesh has no triangles");
  for (int f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) {
      GRASPQ_THROW_UNLESS(mesh_.triangles[f][k] >= 0 && mesh_.triangles[f][k] < nv, "SurfaceBvh: triangle ",
                          f, " has vertex index ", mesh_.triangles[f][k], " (vertices: ", nv, ")");
    }
  }
  face_normals_.resize(nf);
  vertex_pseudo_.assign(nv, Eigen::Vector3d::Zero());
  std::unordered_map<std::uint64_t, Eigen::Vector3d> edge_sum;
  edge_sum.reserve(nf * 2);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh_.triangles[f];
    const Eigen::Vector3d v[3] = {mesh_.vertices[t[0]], mesh_.vertices[t[1]], mesh_.vertices[t[2]]};
    const Eigen::Vector3d n = (v[1] - v[0]).cross(v[2] - v[0]);
    const double len = n.norm();
    const double l2 = std::max({(v[1] - v[0]).squaredNorm(), (v[2] - v[1]).squaredNorm(), (v[0] - v[2]).squaredNorm()});
    face_normals_[f] = len > 1e-14 * l2 && len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = v[(k + 1) % 3] - v[k], e2 = v[(k + 2) % 3] - v[k];
      const double denom = e1.norm() * e2.norm();
      const double angle = denom > 0 ? std::acos(std::clamp(e1.dot(e2) / denom, -1.0, 1.0)) : 0.0;
      vertex_pseudo_[t[k]] += angle * face_normals_[f];
      // (operator[] would value-initialise an Eigen vector, which leaves it uninitialised.)
      auto it = edge_sum.emplace(Key(t[k], t[(k + 1) % 3]), Eigen::Vector3d::Zero()).first;
      it->second += face_normals_[f];
    }
  }
  edge_pseudo_.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh_.triangles[f];
    for (int k = 0; k < 3; ++k) edge_pseudo_[f].col(k) = edge_sum.at(Key(t[k], t[(k + 1) % 3]));
  }
  std::vector<Eigen::AlignedBox3d> boxes(nf);
  std::vector<Eigen::Vector3d> centroids(nf);
  for (int f = 0; f < nf; ++f) {
    const auto& t = mesh_.triangles[f];
    boxes[f].setEmpty();
    for (int k = 0; k < 3; ++k) boxes[f].extend(mesh_.vertices[t[k]]);
    centroids[f] = boxes[f].center();
  }
  order_.resize(nf);
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * nf / 2 + 1);
  Build(0, nf, boxes, centroids);
}

int SurfaceBvh::Build(int begin, int end, std::vector<Eigen::AlignedBox3d>& boxes,
                      std::vector<Eigen::Vector3d>& centroids) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Eigen::AlignedBox3d box;
  box.setEmpty();
  Eigen::AlignedBox3d cbox;
  cbox.setEmpty();
  for (int i = begin; i < end; ++i) {
    box.extend(boxes[order_[i]]);
    cbox.extend(centroids[order_[i]]);
  }
  nodes_[id].box = box;
  if (end - begin <= 4) {
    nodes_[id].begin = begin;
    nodes_[id].end = end;
    return id;
  }
  int axis;
  (cbox.max() - cbox.min()).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return centroids[a][axis] < centroids[b][axis]; });
  const int left = Build(begin, mid, boxes, centroids);
  const int right = Build(mid, end, boxes, centroids);
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

double SurfaceBvh::TriangleDistance(const Eigen::Vector3d& p, int face, Eigen::Vector3d* closest,
                                    int* region) const {
  const auto& t = mesh_.triangles[face];
  const Eigen::Vector3d v[3] = {mesh_.vertices[t[0]], mesh_.vertices[t[1]], mesh_.vertices[t[2]]};
  if (face_normals_[face].squaredNorm() == 0) {
    *closest = ClosestOnDegenerate(p, v, region);
  } else {
    *closest = ClosestOnTriangle(p, v[0], v[1], v[2], region);
  }
  return (*closest - p).squaredNorm();
}

void SurfaceBvh::Finish(const Eigen::Vector3d& p, int face, const Eigen::Vector3d& closest, int region,
                        SurfacePoint* out) const {
  out->p_OS = closest;
  out->face = face;
  out->n_O = face_normals_[face];
  const Eigen::Vector3d d = p - closest;
  out->distance = d.norm();
  Eigen::Vector3d pseudo;
  if (region == kFace) {
    out->feature = SurfaceFeature::kFace;
    pseudo = face_normals_[face];
  } else if (region >= kEab) {
    out->feature = SurfaceFeature::kEdge;
    pseudo = edge_pseudo_[face].col(region - kEab);
  } else {
    out->feature = SurfaceFeature::kVertex;
    pseudo = vertex_pseudo_[mesh_.triangles[face][region]];
  }
  out->signed_distance = d.dot(pseudo) < 0 ? -out->distance : out->distance;
}

SurfacePoint SurfaceBvh::ClosestPoint(const Eigen::Vector3d& p) const {
  SurfacePoint out;
  GRASPQ_THROW_UNLESS(p.allFinite(), "ClosestPoint: query point (", p.transpose(), ") is not finite");
  GRASPQ_THROW_UNLESS(!nodes_.empty(), "ClosestPoint: empty SurfaceBvh");
  double best = std::numeric_limits<double>::infinity();
  int best_face = -1, best_region = kFace;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (BoxDistance2(node.box, p) >= best) continue;
    if (node.left < 0) {
      for (int i = node.begin; i < node.end; ++i) {
        Eigen::Vector3d q;
        int region;
        const double d = TriangleDistance(p, order_[i], &q, &region);
        if (d < best) {
          best = d;
          best_face = order_[i];
          best_region = region;
          best_point = q;
        }
      }
      continue;
    }
    const double dl = BoxDistance2(nodes_[node.left].box, p);
    const double dr = BoxDistance2(nodes_[node.right].box, p);
    // Push the farther child first so the nearer one is searched first.
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.left;
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  Finish(p, best_face, best_point, best_region, &out);
  return out;
}

SurfacePoint SurfaceBvh::ClosestPointBruteForce(const Eigen::Vector3d& p) const {
  SurfacePoint out;
  GRASPQ_THROW_UNLESS(p.allFinite(), "ClosestPoint: query point (", p.transpose(), ") is not finite");
  double best = std::numeric_limits<double>::infinity();
  int best_face = -1, best_region = kFace;
  Eigen::Vector3d best_point = Eigen::Vector3d::Zero();
  for (int f = 0; f < static_cast<int>(mesh_.triangles.size()); ++f) {
    Eigen::Vector3d q;
    int region;
    const double d = TriangleDistance(p, f, &q, &region);
    if (d < best) {
      best = d;
      best_face = f;
      best_region = region;
      best_point = q;
    }
  }
  if (best_face >= 0) Finish(p, best_face, best_point, best_region, &out);
  return out;
}

}  // namespace graspq::objects
