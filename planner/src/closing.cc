#include "graspq/planner/closing.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>

#include "graspq/common/error.h"
#include "graspq/kinematics/actuation.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "conservative_advancement.h"
#include "quasi_static_step.h"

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

Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& d) {
  const Eigen::Vector3d other = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(other).normalized();
}

void AddUnique(std::vector<int>* v, int x) {
  if (std::find(v->begin(), v->end(), x) == v->end()) v->push_back(x);
}

}  // namespace

void ClosingOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(step) && step > 0, "closing.step must be > 0, got ", step);
  GRASPQ_THROW_UNLESS(std::isfinite(linear_step) && linear_step > 0, "closing.linear_step must be > 0 [m], got ",
                      linear_step);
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
  GRASPQ_THROW_UNLESS(std::isfinite(max_wrist_shift) && max_wrist_shift >= 0,
                      "closing.max_wrist_shift must be >= 0 [m], got ", max_wrist_shift);
  GRASPQ_THROW_UNLESS(std::isfinite(settle_fraction) && settle_fraction > 0 && settle_fraction < 1,
                      "closing.settle_fraction must be in (0, 1), got ", settle_fraction);
  GRASPQ_THROW_UNLESS(std::isfinite(friction) && friction >= 0, "closing.friction must be >= 0, got ", friction);
}

const char* AdaptiveClosingName(AdaptiveClosing mode) {
  switch (mode) {
    case AdaptiveClosing::kBlockLink: return "block_link";
    case AdaptiveClosing::kQuasiStatic: return "quasi_static";
  }
  return "block_link";
}

AdaptiveClosing ParseAdaptiveClosing(const std::string& name) {
  for (AdaptiveClosing m : {AdaptiveClosing::kBlockLink, AdaptiveClosing::kQuasiStatic}) {
    if (name == AdaptiveClosingName(m)) return m;
  }
  throw InputError(graspq::internal::Concat("adaptive closing: expected \"block_link\" or \"quasi_static\", got \"",
                                            name, "\""));
}

const char* ClosingMethodName(ClosingMethod method) {
  switch (method) {
    case ClosingMethod::kFixedStep: return "fixed_step";
    case ClosingMethod::kConservativeAdvancement: return "conservative_advancement";
  }
  return "fixed_step";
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
    if (!scene.MaybeWithin(l, X[static_cast<std::size_t>(l)], options.contact_tolerance)) continue;
    const LinkObjectProximity prox = scene.ObjectProximity(l, X[static_cast<std::size_t>(l)], &st.fcl);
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
    // Extremes of the patch along M directions of its principal frame in the tangent plane.
    std::vector<std::size_t> chosen;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const auto& c : candidates) centroid += c.p_W;
    centroid /= static_cast<double>(candidates.size());
    double spread = 0;
    for (const auto& c : candidates) spread = std::max(spread, (c.p_W - centroid).norm());
    if (options.max_contacts_per_link > 1 && candidates.size() > 1 && 2 * spread >= options.min_contact_separation) {
      const Eigen::Vector3d u0 = AnyOrthogonal(nearest.n_W), v0 = nearest.n_W.cross(u0);
      Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
      std::vector<Eigen::Vector2d> xy;
      xy.reserve(candidates.size());
      for (const auto& c : candidates) {
        const Eigen::Vector3d d = c.p_W - centroid;
        xy.emplace_back(d.dot(u0), d.dot(v0));
        cov += xy.back() * xy.back().transpose();
      }
      cov /= static_cast<double>(candidates.size());
      const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
      const Eigen::Vector2d e1 = eig.eigenvectors().col(1), e2 = eig.eigenvectors().col(0);
      const double s1 = std::sqrt(std::max(eig.eigenvalues()[1], 0.0));
      const double s2 = std::max(std::sqrt(std::max(eig.eigenvalues()[0], 0.0)), 0.1 * s1);
      const int M = options.max_contacts_per_link;
      for (int j = 0; j < M; ++j) {
        const double theta = M_PI / 4 + 2 * M_PI * j / M;
        std::size_t best = 0;
        double best_score = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < candidates.size(); ++i) {
          const double score = std::cos(theta) * xy[i].dot(e1) / s1 + std::sin(theta) * xy[i].dot(e2) / s2;
          if (score > best_score + 1e-12) {
            best_score = score;
            best = i;
          }
        }
        bool separate = true;
        for (std::size_t c : chosen) {
          if ((candidates[c].p_W - candidates[best].p_W).norm() < options.min_contact_separation) separate = false;
        }
        if (separate) chosen.push_back(best);
      }
    }
    if (chosen.empty()) chosen = {0};  // a point-like patch: the true nearest point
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
  GRASPQ_THROW_UNLESS(X_WH.matrix().allFinite(), "wrist pose is not finite");
  const int nq = hand.nq();
  const int nl = static_cast<int>(hand.links.size());
  GRASPQ_THROW_UNLESS(scene.link_count() == nl, "collision scene has ", scene.link_count(), " links, hand ",
                      hand.name, " has ", nl);
  ClosingResult result;
  ClosingStats& st = result.stats;
  result.q_preshape = kinematics::ClampToLimits(hand, q_preshape);
  Eigen::VectorXd q = result.q_preshape;
  Eigen::Isometry3d X_wrist = X_WH;
  // Link poses in the hand frame (Xh) and in world (Xw = X_wrist · Xh).
  kinematics::LinkPoses Xh, Xw, Xh_s, Xw_s;
  auto to_world = [](const Eigen::Isometry3d& wrist, const kinematics::LinkPoses& in, kinematics::LinkPoses* out) {
    out->resize(in.size());
    for (std::size_t l = 0; l < in.size(); ++l) (*out)[l] = wrist * in[l];
  };
  {
    ScopedTimer t(&st.kinematics_seconds);
    kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), q, &Xh);
    to_world(X_wrist, Xh, &Xw);
    ++st.fk_evaluations;
  }
  std::vector<int> geometry_links;
  for (int l = 0; l < nl; ++l) {
    if (scene.HasGeometry(l)) geometry_links.push_back(l);
  }
  auto finish_rejected = [&](ClosingStatus status) {
    result.status = status;
    result.q = q;
    result.X_WH = X_wrist;
    return result;
  };
  // 1. Pre-shape check.
  std::vector<std::vector<int>> partners(static_cast<std::size_t>(nl));
  {
    ScopedTimer t(&st.collision_seconds);
    for (int l : geometry_links) {
      ++st.collision_checks;
      if (scene.CollidesWithObject(l, Xw[static_cast<std::size_t>(l)], &st.fcl)) {
        return finish_rejected(ClosingStatus::kPreshapeHitsObject);
      }
    }
    for (int l : geometry_links) {
      ++st.collision_checks;
      if (scene.CollidingObstacle(l, Xw[static_cast<std::size_t>(l)], &st.fcl) >= 0) {
        return finish_rejected(ClosingStatus::kPreshapeHitsObstacle);
      }
    }
    if (options.self_collision) {
      for (const auto& [a, b] : hand.self_collision_pairs) {
        if (!scene.HasGeometry(a) || !scene.HasGeometry(b)) continue;
        ++st.collision_checks;
        if (scene.LinksCollide(a, Xw[static_cast<std::size_t>(a)], b, Xw[static_cast<std::size_t>(b)], &st.fcl)) continue;
        partners[static_cast<std::size_t>(a)].push_back(b);
        partners[static_cast<std::size_t>(b)].push_back(a);
      }
    }
  }
  std::vector<std::vector<bool>> moves(static_cast<std::size_t>(nl));
  for (int l : geometry_links) moves[static_cast<std::size_t>(l)] = kinematics::CoordinatesMovingLink(hand, l);
  const Eigen::VectorXd lower = kinematics::LowerLimits(hand), upper = kinematics::UpperLimits(hand);
  Eigen::VectorXd unit_step(nq);
  std::vector<bool> rigid(static_cast<std::size_t>(nq), false);  // driven by a non-adaptive closing actuator
  for (int k = 0; k < nq; ++k) {
    const auto type = hand.joints[static_cast<std::size_t>(hand.q_joints[static_cast<std::size_t>(k)])].type;
    unit_step[k] = type == kinematics::JointType::kPrismatic ? options.linear_step : options.step;
    for (const auto& a : hand.actuators) {
      if (!a.adaptive && a.closing_sign != 0 && a.ratios.size() == nq && a.ratios[k] != 0) {
        rigid[static_cast<std::size_t>(k)] = true;
      }
    }
  }
  auto moved_by_rigid = [&](int link) {
    const auto& mv = moves[static_cast<std::size_t>(link)];
    for (int k = 0; k < nq; ++k) {
      if (mv[static_cast<std::size_t>(k)] && rigid[static_cast<std::size_t>(k)]) return true;
    }
    return false;
  };

  // Quasi-static adaptive closing (AdaptiveClosing::kQuasiStatic): the coordinates adaptive closing
  // actuators drive, their pull Σ closing_sign·ratios, and the links sliding on the object.
  const bool quasi_static = options.adaptive == AdaptiveClosing::kQuasiStatic;
  std::vector<bool> adaptive_driven(static_cast<std::size_t>(nq), false);
  Eigen::VectorXd pull = Eigen::VectorXd::Zero(nq);
  for (const auto& a : hand.actuators) {
    if (!a.adaptive || a.closing_sign == 0 || a.ratios.size() != nq) continue;
    for (int k = 0; k < nq; ++k) {
      if (a.ratios[k] == 0 || rigid[static_cast<std::size_t>(k)]) continue;
      adaptive_driven[static_cast<std::size_t>(k)] = true;
      pull[k] += a.closing_sign * a.ratios[k];
    }
  }
  auto slides = [&](int link) {
    if (!quasi_static || moved_by_rigid(link)) return false;
    const auto& mv = moves[static_cast<std::size_t>(link)];
    for (int k = 0; k < nq; ++k) {
      if (mv[static_cast<std::size_t>(k)] && adaptive_driven[static_cast<std::size_t>(k)]) return true;
    }
    return false;
  };
  std::vector<int> sliding;
  std::vector<int> stalls(static_cast<std::size_t>(nl), 0);  // consecutive stalled steps per sliding link
  // Touching links are kept at this gap (within contact_tolerance, and close enough that their
  // probe points still form the contact patch).
  const double hover = std::min(0.25 * options.contact_tolerance, 0.5 * options.patch_tolerance);

  std::vector<bool> blocked(static_cast<std::size_t>(nq), false);
  int anchor = -1;
  Eigen::Isometry3d X_W_anchor = Eigen::Isometry3d::Identity();
  std::vector<int> checked;
  std::vector<Hit> hits, hits_hi;
  auto block_link = [&](int link) {
    const auto& mv = moves[static_cast<std::size_t>(link)];
    for (int k = 0; k < nq; ++k) {
      if (mv[static_cast<std::size_t>(k)]) blocked[static_cast<std::size_t>(k)] = true;
    }
  };
  // Configuration at q + s·dq: joint values, hand-frame poses and the wrist (which follows the anchor).
  auto pose_at = [&](const Eigen::VectorXd& dq, double s, Eigen::VectorXd* qs, Eigen::Isometry3d* wrist) {
    *qs = (q + s * dq).cwiseMax(lower).cwiseMin(upper);
    ScopedTimer t(&st.kinematics_seconds);
    kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), *qs, &Xh_s);
    ++st.fk_evaluations;
    *wrist = anchor < 0 ? X_wrist : Eigen::Isometry3d(X_W_anchor * Xh_s[static_cast<std::size_t>(anchor)].inverse());
    to_world(*wrist, Xh_s, &Xw_s);
  };
  // Collision test of `links` at q + s·dq; fills *out with what they hit.
  auto collides_at = [&](const std::vector<int>& links, const Eigen::VectorXd& dq, double s, std::vector<Hit>* out) {
    out->clear();
    Eigen::VectorXd qs;
    Eigen::Isometry3d wrist;
    pose_at(dq, s, &qs, &wrist);
    ScopedTimer t(&st.collision_seconds);
    for (int l : links) {
      const Eigen::Isometry3d& X_WL = Xw_s[static_cast<std::size_t>(l)];
      ++st.collision_checks;
      if (scene.CollidesWithObject(l, X_WL, &st.fcl)) {
        out->push_back({l, HitKind::kObject});
        continue;
      }
      ++st.collision_checks;
      if (scene.CollidingObstacle(l, X_WL, &st.fcl) >= 0) {
        out->push_back({l, HitKind::kObstacle});
        continue;
      }
      for (int m : partners[static_cast<std::size_t>(l)]) {
        ++st.collision_checks;
        if (scene.LinksCollide(l, X_WL, m, Xw_s[static_cast<std::size_t>(m)], &st.fcl)) {
          out->push_back({l, HitKind::kSelf});
          break;
        }
      }
    }
    if (anchor >= 0 && (wrist.translation() - X_WH.translation()).norm() > options.max_wrist_shift) {
      out->push_back({anchor, HitKind::kObject});  // the self-centring range is used up
    }
    return !out->empty();
  };
  // Bisection of a step that collides at hi (hits in *hits_hi) and is free at lo: the last free fraction.
  auto bisect = [&](const std::vector<int>& links, const Eigen::VectorXd& dq, double lo, double hi) {
    for (int it = 0; it < options.bisection_iterations; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (collides_at(links, dq, mid, &hits)) {
        hi = mid;
        hits_hi = hits;
      } else {
        lo = mid;
      }
    }
    return lo;
  };
  // Fixed step: test the end of the step, bisect if it collides.
  auto fixed_step = [&](const Eigen::VectorXd& dq) {
    if (!collides_at(checked, dq, 1.0, &hits)) {
      hits_hi.clear();
      return 1.0;
    }
    hits_hi = hits;
    return bisect(checked, dq, 0.0, 1.0);
  };
  internal::ConservativeAdvancement ca(hand, object, scene, options, partners, X_WH, &st);
  auto conservative_step = [&](const Eigen::VectorXd& dq) {
    internal::ConservativeAdvancement::Plan plan;
    {
      ScopedTimer t(&st.collision_seconds);
      plan = ca.PlanStep(q, lower, upper, dq, Xw, checked, anchor);
    }
    if (plan.body >= std::min(plan.target, 1.0)) {
      // Free of the object and the obstacles for at least one fixed step (or to the limit): take all of it.
      // Link pairs not certified that far are tested at the end of every fixed step beyond their
      // certified part; a colliding one is bisected from the previous point.
      const double S = std::min(plan.body, plan.target);
      double prev = std::min(plan.certified, S);
      for (double sigma = std::floor(prev) + 1; prev < S; sigma += 1) {
        const double at = std::min(sigma, S);
        std::vector<int> links;
        {
          Eigen::VectorXd qs;
          Eigen::Isometry3d wrist;
          pose_at(dq, at, &qs, &wrist);
          ScopedTimer t(&st.collision_seconds);
          for (const auto& ps : plan.pairs) {
            if (ps.certified >= at) continue;
            const auto [a, b] = ca.PairLinks(ps.pair);
            ++st.collision_checks;
            if (scene.LinksCollide(a, Xw_s[static_cast<std::size_t>(a)], b, Xw_s[static_cast<std::size_t>(b)], &st.fcl)) {
              for (int l : {a, b}) {
                if (std::find(checked.begin(), checked.end(), l) != checked.end()) AddUnique(&links, l);
              }
            }
          }
        }
        if (!links.empty() && collides_at(links, dq, at, &hits)) {
          hits_hi = hits;
          const double s = bisect(links, dq, prev, at);
          ca.Advance(s);
          return s;
        }
        prev = at;
      }
      hits_hi.clear();
      ca.Advance(S);
      return S;
    }
    // Within one step of a contact: the fixed step from the certified fraction, tested at its end; a free
    // end must be certified by the distances there with certify_near_contact (no tunnelling), else the
    // step is halved.
    double s_end = std::min(1.0, plan.target), last_free = -1;
    for (int attempt = 0; attempt <= options.bisection_iterations; ++attempt) {
      if (collides_at(plan.near, dq, s_end, &hits)) {
        hits_hi = hits;
        const double s = bisect(plan.near, dq, plan.certified, s_end);
        ca.Advance(s);
        return s;
      }
      last_free = s_end;
      if (!options.certify_near_contact) break;  // the fixed step's semantics
      bool certified = false;
      {
        ScopedTimer t(&st.collision_seconds);
        certified = ca.CertifyEnd(s_end, Xw_s);
      }
      if (certified) {
        hits_hi.clear();
        ca.Advance(s_end, /*use_end_bounds=*/true);
        return s_end;
      }
      s_end = plan.certified + 0.5 * (s_end - plan.certified);
    }
    hits_hi.clear();
    ca.Advance(last_free);
    return last_free;
  };

  // 2. Closing.
  result.status = ClosingStatus::kClosed;
  while (true) {
    Eigen::VectorXd qd;
    {
      ScopedTimer t(&st.kinematics_seconds);
      qd = kinematics::ClosingVelocity(hand, q, blocked);
    }
    // kQuasiStatic with sliding links: the free adaptive coordinates get the full pull (their limits
    // and the sliding links become constraints of the projected step).
    std::vector<bool> free_k;
    if (quasi_static && !sliding.empty()) {
      free_k.assign(static_cast<std::size_t>(nq), false);
      for (int k = 0; k < nq; ++k) {
        if (adaptive_driven[static_cast<std::size_t>(k)] && !blocked[static_cast<std::size_t>(k)]) {
          free_k[static_cast<std::size_t>(k)] = true;
          qd[k] = pull[k];
        }
      }
    }
    // Scale: the coordinate that reaches its step first moves exactly its step.
    double scale = std::numeric_limits<double>::infinity();
    for (int k = 0; k < nq; ++k) {
      if (std::abs(qd[k]) > 1e-12) scale = std::min(scale, unit_step[k] / std::abs(qd[k]));
    }
    if (!std::isfinite(scale)) break;
    if (st.steps >= options.max_steps) {
      result.status = ClosingStatus::kStepLimit;
      break;
    }
    ++st.steps;
    Eigen::VectorXd dq = qd * scale;
    if (!free_k.empty()) {
      const internal::SlideOutcome outcome = internal::ProjectSlidingStep(
          {hand, object, scene, options, Xw, q, lower, upper, unit_step, hover}, free_k, &sliding, &dq, &st);
      if (outcome == internal::SlideOutcome::kSettled) break;  // equilibrium
      if (outcome == internal::SlideOutcome::kBlocked) {       // no admissible motion: stop the sliding links as kBlockLink does
        for (int l : sliding) block_link(l);
        st.sliding_fallbacks += static_cast<int>(sliding.size());
        sliding.clear();
        continue;
      }
      ++st.sliding_steps;
    }
    checked.clear();
    for (int l : geometry_links) {
      if (l == anchor) continue;
      if (anchor >= 0) {  // the wrist moves: every link moves
        checked.push_back(l);
        continue;
      }
      const auto& mv = moves[static_cast<std::size_t>(l)];
      for (int k = 0; k < nq; ++k) {
        if (mv[static_cast<std::size_t>(k)] && std::abs(dq[k]) > 1e-12) {
          checked.push_back(l);
          break;
        }
      }
    }
    const double accepted =
        options.method == ClosingMethod::kFixedStep ? fixed_step(dq) : conservative_step(dq);
    Eigen::VectorXd q_new;
    pose_at(dq, accepted, &q_new, &X_wrist);
    q = q_new;
    Xh = Xh_s;
    Xw = Xw_s;
    for (const Hit& h : hits_hi) {
      if (h.kind == HitKind::kObject && h.link != anchor && anchor < 0 && options.wrist_compliance &&
          moved_by_rigid(h.link)) {
        anchor = h.link;
        X_W_anchor = Xw[static_cast<std::size_t>(h.link)];
        AddUnique(&result.object_links, h.link);
        continue;
      }
      if (h.kind == HitKind::kObject && slides(h.link)) {
        AddUnique(&result.object_links, h.link);
        const auto it = std::find(sliding.begin(), sliding.end(), h.link);
        if (it == sliding.end()) {
          sliding.push_back(h.link);
          continue;
        }
        // Touched again while sliding: the next step restores the gap; three stalled steps in a row
        // (less than 5 % of a step taken each) and it cannot slide on: stop it as kBlockLink does.
        int& stalled = stalls[static_cast<std::size_t>(h.link)];
        stalled = accepted < 0.05 ? stalled + 1 : 0;
        if (stalled < 3) continue;
        sliding.erase(it);
        ++st.sliding_fallbacks;
      }
      block_link(h.link);
      switch (h.kind) {
        case HitKind::kObject: AddUnique(&result.object_links, h.link); break;
        case HitKind::kObstacle: AddUnique(&result.obstacle_links, h.link); break;
        case HitKind::kSelf: AddUnique(&result.self_blocked_links, h.link); break;
      }
    }
  }
  result.q = q;
  result.X_WH = X_wrist;
  result.anchor_link = anchor;
  // 3. Contacts.
  result.contacts = ExtractContacts(hand, object, scene, X_wrist, q, options, &st);
  return result;
}

}  // namespace graspq::planner
