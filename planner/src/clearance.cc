#include "graspq/planner/clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspq/common/error.h"

namespace graspq::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The hand translated by −t·a_W from X_WH0: link poses in world.
void PosesAt(const Eigen::Isometry3d& X_WH0, const kinematics::LinkPoses& X_H, const Eigen::Vector3d& a_W, double t,
             kinematics::LinkPoses* X_W) {
  Eigen::Isometry3d X_WH = X_WH0;
  X_WH.translation() -= t * a_W;
  X_W->resize(X_H.size());
  for (std::size_t l = 0; l < X_H.size(); ++l) (*X_W)[l] = X_WH * X_H[l];
}

}  // namespace

void PlacementOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(margin_min) && margin_min >= 0, "placement.margin_min must be >= 0 [m], got ",
                      margin_min);
  GRASPQ_THROW_UNLESS(std::isfinite(margin_max) && margin_max >= margin_min,
                      "placement.margin_max must be >= margin_min (", margin_min, ") [m], got ", margin_max);
  GRASPQ_THROW_UNLESS(std::isfinite(max_backoff), "placement.max_backoff must be finite [m], got ", max_backoff);
  GRASPQ_THROW_UNLESS(std::isfinite(obstacle_clearance) && obstacle_clearance >= 0,
                      "placement.obstacle_clearance must be >= 0 [m], got ", obstacle_clearance);
  GRASPQ_THROW_UNLESS(std::isfinite(tolerance) && tolerance > 0, "placement.tolerance must be > 0 [m], got ",
                      tolerance);
  GRASPQ_THROW_UNLESS(max_iterations >= 1 && max_iterations <= 1000,
                      "placement.max_iterations must be in [1, 1000], got ", max_iterations);
  GRASPQ_THROW_UNLESS(attempts >= 1 && attempts <= 64, "placement.attempts must be in [1, 64], got ", attempts);
}

const char* PlacementModeName(PlacementMode mode) {
  return mode == PlacementMode::kClearance ? "clearance" : "retreat";
}

PlacementMode ParsePlacementMode(const std::string& name) {
  if (name == "clearance") return PlacementMode::kClearance;
  if (name == "retreat") return PlacementMode::kRetreat;
  throw InputError(internal::Concat("placement: expected \"clearance\" or \"retreat\", got \"", name, "\""));
}

double ShapeSupport(const kinematics::CollisionShape& s, const Eigen::Vector3d& a_L, double mesh_support) {
  const Eigen::Vector3d a_G = s.X_LG.linear().transpose() * a_L;
  const double c = s.X_LG.translation().dot(a_L);
  switch (s.type) {
    case kinematics::ShapeType::kBox: return c + 0.5 * s.box_size.cwiseProduct(a_G.cwiseAbs()).sum();
    case kinematics::ShapeType::kSphere: return c + s.radius;
    case kinematics::ShapeType::kCylinder: {
      const double az = std::abs(a_G.z());
      return c + s.radius * std::sqrt(std::max(0.0, 1 - az * az)) + 0.5 * s.length * az;
    }
    case kinematics::ShapeType::kMesh: return std::isnan(mesh_support) ? c : mesh_support;
  }
  return c;
}

HandClearance::HandClearance(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                             const CollisionScene& scene)
    : hand_(&hand), scene_(&scene) {
  GRASPQ_DEMAND(scene.link_count() == static_cast<int>(hand.links.size()), "HandClearance: the collision scene has ",
                scene.link_count(), " links, the hand ", hand.links.size());
  for (const auto& v : object.mesh().vertices) object_box_W_.extend(scene.X_WO() * v);
}

double HandClearance::ObjectDistance(const kinematics::LinkPoses& X_W, int* queries) const {
  double best = kInf;
  for (int l = 0; l < scene_->link_count(); ++l) {
    if (!scene_->HasGeometry(l)) continue;
    const Eigen::Isometry3d& X_WL = X_W[static_cast<std::size_t>(l)];
    if (std::isfinite(best) && !scene_->MaybeWithin(l, X_WL, best)) continue;  // certainly farther than best
    best = std::min(best, scene_->ObjectProximity(l, X_WL).distance);
    if (queries != nullptr) ++*queries;
    if (best <= 0) break;
  }
  return best;
}

double HandClearance::HalfspaceClearance(const kinematics::LinkPoses& X_W, int obstacle) const {
  const Obstacle& ob = scene_->obstacles().at(static_cast<std::size_t>(obstacle));
  GRASPQ_DEMAND(ob.type == Obstacle::Type::kHalfspace, "HalfspaceClearance: obstacle ", obstacle, " (", ob.name,
                ") is not a half-space");
  double lowest = kInf;
  for (std::size_t l = 0; l < hand_->links.size(); ++l) {
    const auto& shapes = hand_->links[l].collisions;
    const Eigen::Vector3d down_L = -(X_W[l].linear().transpose() * ob.normal_W);
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const double mesh = shapes[k].type == kinematics::ShapeType::kMesh
                              ? scene_->MeshSupport(static_cast<int>(l), static_cast<int>(k), down_L)
                              : std::numeric_limits<double>::quiet_NaN();
      lowest = std::min(lowest, ob.normal_W.dot(X_W[l].translation()) - ShapeSupport(shapes[k], down_L, mesh));
    }
  }
  return lowest - ob.offset;
}

Eigen::Vector2d HandClearance::AxialExtent(const kinematics::LinkPoses& X_H, const Eigen::Vector3d& a_H) const {
  Eigen::Vector2d extent(kInf, -kInf);
  for (std::size_t l = 0; l < hand_->links.size(); ++l) {
    const auto& shapes = hand_->links[l].collisions;
    const Eigen::Vector3d a_L = X_H[l].linear().transpose() * a_H;
    const double origin = a_H.dot(X_H[l].translation());
    for (std::size_t k = 0; k < shapes.size(); ++k) {
      const bool mesh = shapes[k].type == kinematics::ShapeType::kMesh;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      const double up = ShapeSupport(shapes[k], a_L, mesh ? scene_->MeshSupport(static_cast<int>(l), static_cast<int>(k), a_L) : nan);
      const double down =
          ShapeSupport(shapes[k], -a_L, mesh ? scene_->MeshSupport(static_cast<int>(l), static_cast<int>(k), -a_L) : nan);
      extent[0] = std::min(extent[0], origin - down);
      extent[1] = std::max(extent[1], origin + up);
    }
  }
  return extent;
}

bool HandClearance::ObjectCollides(const kinematics::LinkPoses& X_W, int* queries) const {
  for (int l = 0; l < scene_->link_count(); ++l) {
    if (!scene_->HasGeometry(l)) continue;
    if (queries != nullptr) ++*queries;
    if (scene_->CollidesWithObject(l, X_W[static_cast<std::size_t>(l)])) return true;
  }
  return false;
}

Placement HandClearance::Place(const Eigen::Isometry3d& X_WH0, const kinematics::LinkPoses& X_H,
                               const Eigen::Vector3d& a_W, double margin, double max_backoff,
                               const PlacementOptions& options) const {
  GRASPQ_DEMAND(X_H.size() == hand_->links.size(), "HandClearance::Place: ", X_H.size(), " link poses for ",
                hand_->links.size(), " links");
  Placement p;
  if (object_box_W_.isEmpty()) return p;
  const Eigen::Vector3d a_H = X_WH0.linear().transpose() * a_W;
  const Eigen::Vector2d extent = AxialExtent(X_H, a_H);
  if (!(extent[0] <= extent[1])) return p;  // no geometry: nothing can touch
  kinematics::LinkPoses X_W;
  // 1. Half-spaces, exactly: h(t) = h(0) − t·(n·a). Backing off lifts the hand only when n·a < 0; the
  //    admissible offsets are an interval [t_lo, t_hi].
  double t_lo = -kInf, t_hi = kInf;
  const auto& obstacles = scene_->obstacles();
  PosesAt(X_WH0, X_H, a_W, 0.0, &X_W);
  for (std::size_t o = 0; o < obstacles.size(); ++o) {
    if (obstacles[o].type != Obstacle::Type::kHalfspace) continue;
    const double h0 = HalfspaceClearance(X_W, static_cast<int>(o)) - options.obstacle_clearance;
    const double na = obstacles[o].normal_W.dot(a_W);
    if (na < -1e-12) {
      t_lo = std::max(t_lo, h0 / na);  // h0 − t·na ≥ 0 ⇔ t ≥ h0 / na
    } else if (na > 1e-12) {
      t_hi = std::min(t_hi, h0 / na);
    } else if (h0 < 0) {
      t_hi = -kInf;
    }
  }
  double t = std::max(0.0, t_lo);
  if (t > t_hi || t > max_backoff) {
    p.status = PlacementStatus::kObstacle;
    return p;
  }
  // 2. The object. In collision: back off (bisection with FCL collision tests) to the free pose nearest the
  //    object along the line; free: come in by conservative advancement to the first touch.
  PosesAt(X_WH0, X_H, a_W, t, &X_W);
  if (ObjectCollides(X_W, &p.distance_queries)) {
    double lo = t, hi = t + max_backoff;  // lo collides; hi must be free, else the object is too wide here
    PosesAt(X_WH0, X_H, a_W, hi, &X_W);
    if (hi > t_hi || ObjectCollides(X_W, &p.distance_queries)) {
      p.status = PlacementStatus::kTooWide;
      return p;
    }
    while (hi - lo > options.tolerance) {
      const double mid = 0.5 * (lo + hi);
      PosesAt(X_WH0, X_H, a_W, mid, &X_W);
      (ObjectCollides(X_W, &p.distance_queries) ? lo : hi) = mid;
      ++p.iterations;
    }
    t = hi;
  } else {
    // Behind the object (every hand point past the box along a) nothing is left to touch.
    double box_hi = -kInf;
    for (int corner = 0; corner < 8; ++corner) {
      box_hi = std::max(box_hi, a_W.dot(object_box_W_.corner(static_cast<Eigen::AlignedBox3d::CornerType>(corner))));
    }
    const double t_past = a_W.dot(X_WH0.translation()) + extent[0] - box_hi;
    // Per-link lower bounds of the distance: a step of δ lowers every link's distance by at most δ.
    const int nl = scene_->link_count();
    std::vector<double> bound(static_cast<std::size_t>(nl), 0.0);
    for (;;) {
      PosesAt(X_WH0, X_H, a_W, t, &X_W);
      double d = kInf;
      std::vector<int> order;
      for (int l = 0; l < nl; ++l) {
        if (scene_->HasGeometry(l)) order.push_back(l);
      }
      std::sort(order.begin(), order.end(), [&](int a, int b) { return bound[static_cast<std::size_t>(a)] < bound[static_cast<std::size_t>(b)]; });
      for (int l : order) {
        double& b = bound[static_cast<std::size_t>(l)];
        if (b >= d) continue;  // cannot be nearer than the best so far
        const Eigen::Isometry3d& X_WL = X_W[static_cast<std::size_t>(l)];
        if (std::isfinite(d) && !scene_->MaybeWithin(l, X_WL, d)) {
          b = d;  // certainly farther than d
          continue;
        }
        b = scene_->ObjectProximity(l, X_WL).distance;
        ++p.distance_queries;
        d = std::min(d, b);
      }
      ++p.iterations;
      if (d <= options.tolerance) break;
      if (p.iterations >= options.max_iterations) {  // the pose is clear by d: take it as the touch
        p.converged = false;
        break;
      }
      t -= d;  // a translation by d moves every point by d: it cannot cross the surface
      for (double& b : bound) b -= d;
      if (t < t_past) {
        p.status = PlacementStatus::kMissed;
        return p;
      }
    }
    if (t < t_lo) {  // the touch is below the table's admissible band: the hand cannot get there
      p.status = PlacementStatus::kObstacle;
      return p;
    }
  }
  p.touch_offset = t;
  // 3. Back off by the margin where the table allows it and the hand stays free (else stay at the touch).
  double offset = std::min(t + margin, t_hi);
  if (offset > t) {
    PosesAt(X_WH0, X_H, a_W, offset, &X_W);
    if (ObjectCollides(X_W, &p.distance_queries)) offset = t;
  }
  PosesAt(X_WH0, X_H, a_W, offset, &X_W);
  for (int l = 0; l < scene_->link_count(); ++l) {  // box obstacles (and a final check of the rest) with FCL
    if (scene_->HasGeometry(l) && scene_->CollidingObstacle(l, X_W[static_cast<std::size_t>(l)]) >= 0) {
      p.status = PlacementStatus::kObstacle;
      return p;
    }
  }
  p.status = PlacementStatus::kPlaced;
  p.offset = offset;
  p.X_WH = X_WH0;
  p.X_WH.translation() -= offset * a_W;
  return p;
}

}  // namespace graspq::planner
