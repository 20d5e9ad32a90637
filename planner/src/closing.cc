#include "graspq/planner/closing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "graspq/common/error.h"
#include "graspq/kinematics/actuation.h"
#include "graspq/kinematics/forward_kinematics.h"

namespace graspq::planner {
namespace {

using Clock = std::chrono::steady_clock;

/// Adds the lifetime of the scope to *seconds.
class ScopedTimer {
 public:
  explicit ScopedTimer(double* seconds) : seconds_(seconds), start_(Clock::now()) {}
  ~ScopedTimer() { *seconds_ += std::chrono::duration<double>(Clock::now() - start_).count(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double* seconds_;
  Clock::time_point start_;
};

enum class HitKind { kObject, kObstacle, kSelf };
struct Hit {
  int link;
  HitKind kind;
};

void AddUnique(std::vector<int>* v, int x) {
  if (std::find(v->begin(), v->end(), x) == v->end()) v->push_back(x);
}

}  // namespace

void ClosingOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(step) && step > 0, "closing.step must be > 0, got ", step);
  GRASPQ_THROW_UNLESS(bisection_iterations >= 1 && bisection_iterations <= 40,
                      "closing.bisection_iterations must be in [1, 40], got ", bisection_iterations);
  GRASPQ_THROW_UNLESS(max_steps >= 1, "closing.max_steps must be >= 1, got ", max_steps);
  GRASPQ_THROW_UNLESS(std::isfinite(contact_tolerance) && contact_tolerance > 0,
                      "closing.contact_tolerance must be > 0 [m], got ", contact_tolerance);
  GRASPQ_THROW_UNLESS(std::isfinite(patch_tolerance) && patch_tolerance > 0,
                      "closing.patch_tolerance must be > 0 [m], got ", patch_tolerance);
  GRASPQ_THROW_UNLESS(max_contacts_per_link >= 1, "closing.max_contacts_per_link must be >= 1, got ",
                      max_contacts_per_link);
  GRASPQ_THROW_UNLESS(std::isfinite(min_contact_separation) && min_contact_separation >= 0,
                      "closing.min_contact_separation must be >= 0 [m], got ", min_contact_separation);
}

const char* ClosingStatusName(ClosingStatus status) {
  switch (status) {
    case ClosingStatus::kClosed: return "closed";
    case ClosingStatus::kPreshapeHitsObject: return "preshape_hits_object";
    case ClosingStatus::kPreshapeHitsObstacle: return "preshape_hits_obstacle";
    case ClosingStatus::kStepLimit: return "step_limit";
  }
  return "closed";
}

std::vector<HandContact> ExtractContacts(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                         const CollisionScene& scene, const Eigen::Isometry3d& X_WH,
                                         const Eigen::VectorXd& q, const ClosingOptions& options,
                                         ClosingStats* stats) {
  options.Validate();
  ClosingStats local;
  ClosingStats& st = stats != nullptr ? *stats : local;
  kinematics::LinkPoses X;
  {
    ScopedTimer t(&st.kinematics_seconds);
    kinematics::ForwardKinematics(hand, X_WH, q, &X);
    ++st.fk_evaluations;
  }
  ScopedTimer t(&st.collision_seconds);
  const Eigen::Isometry3d X_OW = scene.X_WO().inverse();
  const Eigen::Matrix3d R_WO = scene.X_WO().linear();
  std::vector<HandContact> contacts;
  struct Candidate {
    Eigen::Vector3d p_W, n_W;
    int face;
  };
  for (int l = 0; l < static_cast<int>(hand.links.size()); ++l) {
    if (!scene.HasGeometry(l)) continue;
    const LinkObjectProximity prox = scene.ObjectProximity(l, X[static_cast<std::size_t>(l)]);
    ++st.collision_checks;
    if (!(prox.distance <= options.contact_tolerance)) continue;
    auto project = [&](const Eigen::Vector3d& p_W) {
      const objects::SurfacePoint sp = object.ClosestPoint(X_OW * p_W);
      return std::make_pair(Candidate{scene.X_WO() * sp.p_OS, -(R_WO * sp.n_O).normalized(), sp.face},
                            sp.signed_distance);
    };
    const Candidate nearest = project(prox.p_W_object).first;
    std::vector<Candidate> candidates{nearest};
    // Probe points near the tangent plane at the nearest point (the others cannot be within the patch
    // tolerance of a locally convex surface), then exact surface distances.
    const Eigen::Vector3d m_W = -nearest.n_W;  // outward
    for (const Eigen::Vector3d& p_L : scene.Probes(l)) {
      const Eigen::Vector3d p_W = X[static_cast<std::size_t>(l)] * p_L;
      if ((p_W - nearest.p_W).dot(m_W) > options.patch_tolerance + options.contact_tolerance) continue;
      const auto [c, sd] = project(p_W);
      if (sd <= options.patch_tolerance) candidates.push_back(c);
    }
    // Farthest-point selection over the patch, starting from the point farthest from its centroid.
    std::vector<std::size_t> chosen;
    if (candidates.size() > 1 && options.max_contacts_per_link > 1) {
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const auto& c : candidates) centroid += c.p_W;
      centroid /= static_cast<double>(candidates.size());
      std::size_t start = 0;
      double far = -1;
      for (std::size_t i = 0; i < candidates.size(); ++i) {
        const double d = (candidates[i].p_W - centroid).norm();
        if (d > far) {
          far = d;
          start = i;
        }
      }
      std::vector<double> dmin(candidates.size(), std::numeric_limits<double>::infinity());
      chosen.push_back(start);
      while (static_cast<int>(chosen.size()) < options.max_contacts_per_link) {
        const Eigen::Vector3d& last = candidates[chosen.back()].p_W;
        std::size_t best = 0;
        double best_d = -1;
        for (std::size_t i = 0; i < candidates.size(); ++i) {
          dmin[i] = std::min(dmin[i], (candidates[i].p_W - last).norm());
          if (dmin[i] > best_d) {
            best_d = dmin[i];
            best = i;
          }
        }
        if (best_d < options.min_contact_separation || best_d <= 0) break;
        chosen.push_back(best);
      }
      if (chosen.size() == 1) chosen = {0};  // a point-like patch: keep the true nearest point
    } else {
      chosen = {0};
    }
    for (std::size_t i : chosen) {
      HandContact hc;
      hc.link = l;
      hc.finger = hand.links[static_cast<std::size_t>(l)].finger;
      hc.p_W = candidates[i].p_W;
      hc.n_W = candidates[i].n_W;
      hc.face = candidates[i].face;
      hc.gap = prox.distance;
      contacts.push_back(hc);
    }
  }
  return contacts;
}

ClosingResult CloseHand(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                        const CollisionScene& scene, const Eigen::Isometry3d& X_WH,
                        const Eigen::VectorXd& q_preshape, const ClosingOptions& options) {
  options.Validate();
  kinematics::CheckJointVector(hand, q_preshape, "pre-shape joint values");
  const int nq = hand.nq();
  const int nl = static_cast<int>(hand.links.size());
  GRASPQ_THROW_UNLESS(scene.link_count() == nl, "collision scene has ", scene.link_count(), " links, hand ",
                      hand.name, " has ", nl);
  ClosingResult result;
  ClosingStats& st = result.stats;
  result.q_preshape = kinematics::ClampToLimits(hand, q_preshape);
  Eigen::VectorXd q = result.q_preshape;
  kinematics::LinkPoses X, Xs;
  {
    ScopedTimer t(&st.kinematics_seconds);
    kinematics::ForwardKinematics(hand, X_WH, q, &X);
    ++st.fk_evaluations;
  }
  std::vector<int> geometry_links;
  for (int l = 0; l < nl; ++l) {
    if (scene.HasGeometry(l)) geometry_links.push_back(l);
  }
  // 1. Pre-shape check.
  std::vector<std::vector<int>> partners(static_cast<std::size_t>(nl));
  {
    ScopedTimer t(&st.collision_seconds);
    for (int l : geometry_links) {
      ++st.collision_checks;
      if (scene.CollidesWithObject(l, X[static_cast<std::size_t>(l)])) {
        result.status = ClosingStatus::kPreshapeHitsObject;
        result.q = q;
        return result;
      }
    }
    for (int l : geometry_links) {
      ++st.collision_checks;
      if (scene.CollidingObstacle(l, X[static_cast<std::size_t>(l)]) >= 0) {
        result.status = ClosingStatus::kPreshapeHitsObstacle;
        result.q = q;
        return result;
      }
    }
    if (options.self_collision) {
      for (const auto& [a, b] : hand.self_collision_pairs) {
        if (!scene.HasGeometry(a) || !scene.HasGeometry(b)) continue;
        ++st.collision_checks;
        if (scene.LinksCollide(a, X[static_cast<std::size_t>(a)], b, X[static_cast<std::size_t>(b)])) continue;
        partners[static_cast<std::size_t>(a)].push_back(b);
        partners[static_cast<std::size_t>(b)].push_back(a);
      }
    }
  }
  std::vector<std::vector<bool>> moves(static_cast<std::size_t>(nl));
  for (int l : geometry_links) moves[static_cast<std::size_t>(l)] = kinematics::CoordinatesMovingLink(hand, l);
  const Eigen::VectorXd lower = kinematics::LowerLimits(hand), upper = kinematics::UpperLimits(hand);

  std::vector<bool> blocked(static_cast<std::size_t>(nq), false);
  std::vector<int> moving;
  std::vector<Hit> hits, hits_hi;
  // Collision test of the moving links at q + s·dq; fills *out with what they hit.
  auto collides_at = [&](const Eigen::VectorXd& dq, double s, std::vector<Hit>* out) {
    out->clear();
    const Eigen::VectorXd qs = (q + s * dq).cwiseMax(lower).cwiseMin(upper);
    {
      ScopedTimer t(&st.kinematics_seconds);
      kinematics::ForwardKinematics(hand, X_WH, qs, &Xs);
      ++st.fk_evaluations;
    }
    ScopedTimer t(&st.collision_seconds);
    for (int l : moving) {
      const Eigen::Isometry3d& X_WL = Xs[static_cast<std::size_t>(l)];
      ++st.collision_checks;
      if (scene.CollidesWithObject(l, X_WL)) {
        out->push_back({l, HitKind::kObject});
        continue;
      }
      ++st.collision_checks;
      if (scene.CollidingObstacle(l, X_WL) >= 0) {
        out->push_back({l, HitKind::kObstacle});
        continue;
      }
      for (int m : partners[static_cast<std::size_t>(l)]) {
        ++st.collision_checks;
        if (scene.LinksCollide(l, X_WL, m, Xs[static_cast<std::size_t>(m)])) {
          out->push_back({l, HitKind::kSelf});
          break;
        }
      }
    }
    return !out->empty();
  };

  // 2. Closing.
  result.status = ClosingStatus::kClosed;
  while (true) {
    Eigen::VectorXd qd;
    {
      ScopedTimer t(&st.kinematics_seconds);
      qd = kinematics::ClosingVelocity(hand, q, blocked);
    }
    const double fastest = qd.size() > 0 ? qd.cwiseAbs().maxCoeff() : 0.0;
    if (!(fastest > 1e-12)) break;
    if (st.steps >= options.max_steps) {
      result.status = ClosingStatus::kStepLimit;
      break;
    }
    ++st.steps;
    const Eigen::VectorXd dq = qd * (options.step / fastest);
    moving.clear();
    for (int l : geometry_links) {
      const auto& mv = moves[static_cast<std::size_t>(l)];
      for (int k = 0; k < nq; ++k) {
        if (mv[static_cast<std::size_t>(k)] && qd[k] != 0) {
          moving.push_back(l);
          break;
        }
      }
    }
    if (!collides_at(dq, 1.0, &hits)) {
      q = (q + dq).cwiseMax(lower).cwiseMin(upper);
      continue;
    }
    double lo = 0, hi = 1;
    hits_hi = hits;
    for (int it = 0; it < options.bisection_iterations; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (collides_at(dq, mid, &hits)) {
        hi = mid;
        hits_hi = hits;
      } else {
        lo = mid;
      }
    }
    q = (q + lo * dq).cwiseMax(lower).cwiseMin(upper);
    for (const Hit& h : hits_hi) {
      const auto& mv = moves[static_cast<std::size_t>(h.link)];
      for (int k = 0; k < nq; ++k) {
        if (mv[static_cast<std::size_t>(k)]) blocked[static_cast<std::size_t>(k)] = true;
      }
      switch (h.kind) {
        case HitKind::kObject: AddUnique(&result.object_links, h.link); break;
        case HitKind::kObstacle: AddUnique(&result.obstacle_links, h.link); break;
        case HitKind::kSelf: AddUnique(&result.self_blocked_links, h.link); break;
      }
    }
  }
  result.q = q;
  // 3. Contacts.
  result.contacts = ExtractContacts(hand, object, scene, X_WH, q, options, &st);
  return result;
}

}  // namespace graspq::planner
