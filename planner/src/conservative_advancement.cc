#include "conservative_advancement.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspq::planner::internal {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

ConservativeAdvancement::ConservativeAdvancement(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                                 const CollisionScene& scene,
                                                 const ClosingOptions& options,
                                                 const std::vector<std::vector<int>>& partners,
                                                 const Eigen::Isometry3d& X_WH, ClosingStats* stats)
    : hand_(&hand),
      scene_(&scene),
      object_model_(&object),
      options_(&options),
      X_OW_(scene.X_WO().inverse()),
      stats_(stats),
      motion_(hand, scene),
      w0_(X_WH.translation()) {
  const std::size_t nl = hand.links.size();
  object_.assign(nl, Bound{});  // 0: unknown, refreshed at first use
  obstacle_.assign(nl, Bound{});
  link_pairs_.resize(nl);
  for (std::size_t a = 0; a < partners.size(); ++a) {
    for (int b : partners[a]) {
      if (static_cast<int>(a) >= b) continue;  // partners are symmetric: one Pair per unordered pair
      link_pairs_[a].push_back(static_cast<int>(pairs_.size()));
      link_pairs_[static_cast<std::size_t>(b)].push_back(static_cast<int>(pairs_.size()));
      pairs_.push_back({static_cast<int>(a), b, 0.0, false, {}});
    }
  }
  bound_.resize(nl);
  end_object_.assign(nl, Bound{});
  end_obstacle_.assign(nl, Bound{});
}

double ConservativeAdvancement::ObjectBound(int l, const Eigen::Isometry3d& X_WL, double enough) {
  if (options_->certify_near_contact) return scene_->ObjectDistanceBound(l, X_WL, enough, &stats_->fcl);
  double g = scene_->ObjectDistanceBound(l, X_WL, enough, &stats_->fcl, /*narrow_phase=*/false);
  if (g >= enough) return g;
  // Every point of the sphere (c, r) is at least SD(c) − r from the object (SD: signed distance).
  double sd = kInf;
  for (const ShapeSphere& s : scene_->Spheres(l)) {
    sd = std::min(sd, object_model_->SignedDistance(X_OW_ * (X_WL * s.p_L)) - s.radius);
  }
  return std::max(g, sd);
}

ConservativeAdvancement::Plan ConservativeAdvancement::PlanStep(const Eigen::VectorXd& q, const Eigen::VectorXd& lower,
                                                                const Eigen::VectorXd& upper, const Eigen::VectorXd& dq,
                                                                const kinematics::LinkPoses& X,
                                                                const std::vector<int>& checked, int anchor) {
  Plan plan;
  // The step ends at the first joint limit (where the closing velocity changes), at most kMaxAdvance.
  plan.target = kMaxAdvance;
  for (int k = 0; k < q.size(); ++k) {
    if (dq[k] > 0 && std::isfinite(upper[k])) plan.target = std::min(plan.target, (upper[k] - q[k]) / dq[k]);
    if (dq[k] < 0 && std::isfinite(lower[k])) plan.target = std::min(plan.target, (lower[k] - q[k]) / dq[k]);
  }
  if (!(plan.target > 0)) plan.target = 1.0;  // at a limit already: the fixed step (clamped)
  anchor_ = anchor;
  const int ref = anchor >= 0 ? anchor : 0;
  std::fill(bound_.begin(), bound_.end(), MotionBound{});
  for (int l : checked) bound_[static_cast<std::size_t>(l)] = motion_.Bound(ref, l, X, dq);
  const double t = plan.target;
  auto refresh = [&](double* g, bool* exact, const MotionBound& b, auto query) {
    if (!*exact && b.SafeStep(*g) < t) {
      ++stats_->collision_checks;
      const double enough = b(t);
      *g = query(enough);
      *exact = *g < enough;
    }
    return b.SafeStep(*g);
  };
  // Pairs: the sum of the two links' bounds, or, when that does not certify the target, the bound of
  // their relative motion (tighter for fingers that close side by side).
  for (Pair& pair : pairs_) {
    const MotionBound& ba = bound_[static_cast<std::size_t>(pair.a)];
    const MotionBound& bb = bound_[static_cast<std::size_t>(pair.b)];
    pair.bound = ba + bb;
    if (!pair.bound.moving() || pair.bound.SafeStep(pair.g) >= t) continue;
    const MotionBound rel = motion_.Bound(pair.b, pair.a, X, dq);
    if (rel(t) < pair.bound(t)) pair.bound = rel;
  }
  plan.certified = kInf;
  plan.body = kInf;
  std::vector<double> link_step(hand_->links.size(), kInf);
  std::vector<double> pair_step(pairs_.size(), -1.0);  // -1: not computed yet
  for (int l : checked) {
    const std::size_t li = static_cast<std::size_t>(l);
    const MotionBound& b = bound_[li];
    double body = refresh(&object_[li].g, &object_[li].exact, b, [&](double enough) {
      return ObjectBound(l, X[li], enough);
    });
    if (!scene_->obstacles().empty()) {
      body = std::min(body, refresh(&obstacle_[li].g, &obstacle_[li].exact, b, [&](double enough) {
        return scene_->ObstacleDistanceBound(l, X[li], enough, &stats_->fcl, options_->certify_near_contact);
      }));
    }
    double s = body;
    for (int p : link_pairs_[li]) {
      Pair& pair = pairs_[static_cast<std::size_t>(p)];
      if (pair_step[static_cast<std::size_t>(p)] < 0) {
        pair_step[static_cast<std::size_t>(p)] = refresh(&pair.g, &pair.exact, pair.bound, [&](double enough) {
          return scene_->LinksDistanceBound(pair.a, X[static_cast<std::size_t>(pair.a)], pair.b,
                                            X[static_cast<std::size_t>(pair.b)], enough, &stats_->fcl,
                                            options_->certify_near_contact);
        });
      }
      s = std::min(s, pair_step[static_cast<std::size_t>(p)]);
    }
    link_step[li] = s;
    plan.body = std::min(plan.body, body);
    plan.certified = std::min(plan.certified, s);
  }
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    if (pair_step[p] >= 0 && pair_step[p] < plan.target) plan.pairs.push_back({static_cast<int>(p), pair_step[p]});
  }
  wrist_bound_ = MotionBound{};
  if (anchor >= 0) {
    wrist_bound_ = motion_.Bound(anchor, 0, X, dq, /*origin_only=*/true);
    g_wrist_ = options_->max_wrist_shift - (X[0].translation() - w0_).norm();
    plan.body = std::min(plan.body, wrist_bound_.SafeStep(g_wrist_));
    plan.certified = std::min(plan.certified, plan.body);
  }
  const double s_end = std::min(1.0, plan.target);
  for (int l : checked) {
    if (link_step[static_cast<std::size_t>(l)] < s_end) plan.near.push_back(l);
  }
  near_ = plan.near;
  return plan;
}

bool ConservativeAdvancement::CertifyEnd(double s_end, const kinematics::LinkPoses& X_end) {
  // A channel with bound g at the start and g_end at the end, moving at most D(s_end) in between, cannot
  // have touched if D(s_end) ≤ g + g_end: before D(σ) reaches g the start certifies it, after it the end
  // (D(s_end) − D(σ) < g_end) does. Link pairs are not certified (see Plan::pairs).
  bool ok = true;
  auto check = [&](double g, const MotionBound& b, Bound* end, auto query) {
    const double need = b(s_end) - g;
    *end = Bound{};
    if (need <= 0) return;
    ++stats_->collision_checks;
    end->g = query(need);
    end->exact = end->g < need;
    if (end->exact) ok = false;
  };
  std::fill(end_object_.begin(), end_object_.end(), Bound{});
  std::fill(end_obstacle_.begin(), end_obstacle_.end(), Bound{});
  for (int l : near_) {
    const std::size_t li = static_cast<std::size_t>(l);
    const MotionBound& b = bound_[li];
    check(object_[li].g, b, &end_object_[li], [&](double enough) {
      return scene_->ObjectDistanceBound(l, X_end[li], enough, &stats_->fcl);
    });
    if (!scene_->obstacles().empty()) {
      check(obstacle_[li].g, b, &end_obstacle_[li], [&](double enough) {
        return scene_->ObstacleDistanceBound(l, X_end[li], enough, &stats_->fcl);
      });
    }
  }
  if (anchor_ >= 0) {
    const double g_end = options_->max_wrist_shift - (X_end[0].translation() - w0_).norm();
    if (wrist_bound_(s_end) > g_wrist_ + std::max(0.0, g_end)) ok = false;
  }
  return ok;
}

void ConservativeAdvancement::Advance(double s, bool use_end_bounds) {
  // Lowered by the displacement bound (no longer exact: the configuration moved), unless the end bound of
  // the certification (at this configuration) is better.
  auto lower = [&](Bound* bound, double d, const Bound& end) {
    *bound = Bound{std::max(0.0, bound->g - d), false};
    if (use_end_bounds && end.g >= bound->g) *bound = end;
  };
  for (std::size_t l = 0; l < bound_.size(); ++l) {
    if (!bound_[l].moving()) continue;
    const double d = bound_[l](s);
    lower(&object_[l], d, end_object_[l]);
    lower(&obstacle_[l], d, end_obstacle_[l]);
  }
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    Pair& pair = pairs_[p];
    const MotionBound& bb = pair.bound;
    if (!bb.moving()) continue;
    pair.g = std::max(0.0, pair.g - bb(s));
    pair.exact = false;
  }
}

}  // namespace graspq::planner::internal
