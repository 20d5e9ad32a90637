#include "graspq/planner/planner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>

#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/kinematics/backend.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/objects/backend.h"
#include "graspq/planner/backend.h"
#include "graspq/planner/opposition.h"
#include "graspq/planner/parallel.h"
#include "graspq/planner/selection.h"
#include "graspq/quality/backend.h"

namespace graspq::planner {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Seed streams of DeriveSeed.
constexpr std::uint64_t kStreamSample = 0;
constexpr std::uint64_t kStreamApproach = 2;
constexpr std::uint64_t kStreamRedraw = 100;  // + attempt: redraws of the clearance placement
constexpr std::uint64_t kStreamMargin = 200;  // + attempt: its margins
constexpr std::uint64_t kStreamLocal = 3;      // local search: near an elite or not
constexpr std::uint64_t kStreamElite = 4;      // local search: which elite
constexpr std::uint64_t kStreamNear = 400;     // + attempt: the perturbation near the elite
// + (attempt·kApertureRedraws + redraw)·1024 + coordinate: pre-shapes wide enough for an opposition sample's section
constexpr std::uint64_t kStreamAperture = 1 << 20;

/// Pre-shape redraws of an opposition sample whose fingertips do not span its section.
constexpr int kApertureRedraws = 8;
/// Deepest section centre of a placed opposition sample below the palm centre, in units of the hand's reach.
constexpr double kOppositionDepth = 1.2;

/// A uniform number in (0, 1) from a 32-bit seed.
double Uniform01(std::uint32_t seed) { return (static_cast<double>(seed) + 0.5) / 4294967296.0; }

double MeshSupportOf(const CollisionScene* collision, int link, int shape, const Eigen::Vector3d& a_L) {
  return collision != nullptr ? collision->MeshSupport(link, shape, a_L) : std::numeric_limits<double>::quiet_NaN();
}

Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& d) {
  const Eigen::Vector3d other = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(other).normalized();
}

}  // namespace

void PlanningScene::Validate() const {
  GRASPQ_THROW_UNLESS(X_WO.matrix().allFinite() &&
                          (X_WO.linear().transpose() * X_WO.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-6,
                      "object pose X_WO must be a finite rigid transform");
  for (std::size_t i = 0; i < obstacles.size(); ++i) obstacles[i].Validate(static_cast<int>(i));
}

PlanningScene ObjectOnTable(const objects::ObjectModel& object, double table_height) {
  GRASPQ_THROW_UNLESS(std::isfinite(table_height), "table height must be finite, got ", table_height);
  const Eigen::AlignedBox3d& box = object.bounding_box();
  PlanningScene scene;
  scene.X_WO = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d c = box.center();
  scene.X_WO.translation() = Eigen::Vector3d(-c.x(), -c.y(), table_height - box.min().z());
  scene.obstacles.push_back(Obstacle::Table(table_height));
  return scene;
}

namespace {

/// The neighbourhood of a candidate that the refinement and the local search search in: wrist position and
/// rotation radii > 0, activation fraction in [0, 1]; `name` prefixes the field in the message.
void ValidateNeighbourhood(const char* name, double position_radius, double angle_radius, double activation_fraction) {
  GRASPQ_THROW_UNLESS(std::isfinite(position_radius) && position_radius > 0, name,
                      ".position_radius must be > 0 [m], got ", position_radius);
  GRASPQ_THROW_UNLESS(std::isfinite(angle_radius) && angle_radius > 0, name, ".angle_radius must be > 0 [rad], got ",
                      angle_radius);
  GRASPQ_THROW_UNLESS(activation_fraction >= 0 && activation_fraction <= 1, name,
                      ".activation_fraction must be in [0, 1], got ", activation_fraction);
}

}  // namespace

void RefinementOptions::Validate() const {
  GRASPQ_THROW_UNLESS(candidates >= 0, "refinement.candidates must be >= 0, got ", candidates);
  ValidateNeighbourhood("refinement", position_radius, angle_radius, activation_fraction);
  nlopt.Validate();
}

void LocalSearchOptions::Validate() const {
  GRASPQ_THROW_UNLESS(ratio >= 0 && ratio < 1, "local_search.ratio must be in [0, 1), got ", ratio);
  GRASPQ_THROW_UNLESS(elites >= 1, "local_search.elites must be >= 1, got ", elites);
  ValidateNeighbourhood("local_search", position_radius, angle_radius, activation_fraction);
}

void PlannerOptions::Validate() const {
  GRASPQ_THROW_UNLESS(grasps >= 1, "grasps must be >= 1, got ", grasps);
  GRASPQ_THROW_UNLESS(std::isfinite(time_limit) && time_limit > 0, "time limit must be > 0 [s], got ", time_limit);
  GRASPQ_THROW_UNLESS(max_samples >= 1, "samples must be >= 1, got ", max_samples);
  GRASPQ_THROW_UNLESS(threads >= 0, "threads must be >= 0 (0 = all cores), got ", threads);
  GRASPQ_THROW_UNLESS(std::isfinite(retreat_step) && retreat_step >= 0, "retreat_step must be >= 0 [m], got ",
                      retreat_step);
  GRASPQ_THROW_UNLESS(batch_size >= 1, "batch_size must be >= 1, got ", batch_size);
  placement_options.Validate();
  GRASPQ_THROW_UNLESS(std::isfinite(distinct_distance) && distinct_distance >= 0,
                      "distinct_distance must be >= 0 [m], got ", distinct_distance);
  GRASPQ_THROW_UNLESS(std::isfinite(distinct_angle_scale) && distinct_angle_scale >= 0,
                      "distinct_angle_scale must be >= 0 [m/rad], got ", distinct_angle_scale);
  sampler.Validate();
  preshape.Validate();
  closing.Validate();
  scoring.Validate();
  refinement.Validate();
  local_search.Validate();
  approach.Validate();
}

const char* PlanStatusName(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kPartial: return "partial";
    case PlanStatus::kNoGraspFound: return "no_grasp_found";
  }
  return "no_grasp_found";
}

ApproachFrame HandApproachFrame(const kinematics::HandModel& hand, double* reach, const CollisionScene* collision) {
  GRASPQ_THROW_UNLESS(hand.approach_H.allFinite() && hand.approach_H.norm() > 0, "hand ", hand.name,
                      ": approach direction is zero");
  const Eigen::Vector3d a = hand.approach_H.normalized();
  Eigen::VectorXd q = hand.open_posture.size() == hand.nq() ? hand.open_posture : Eigen::VectorXd::Zero(hand.nq());
  q = kinematics::ClampToLimits(hand, q);
  const kinematics::LinkPoses X = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), q);
  ApproachFrame frame;
  frame.a_H = a;
  frame.b_H = AnyOrthogonal(a);
  const int palm = hand.palm_link >= 0 && hand.palm_link < static_cast<int>(hand.links.size()) ? hand.palm_link : 0;
  const auto& palm_link = hand.links[static_cast<std::size_t>(palm)];
  const Eigen::Isometry3d& X_HP = X[static_cast<std::size_t>(palm)];
  if (!palm_link.collisions.empty()) {
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    double top = -std::numeric_limits<double>::infinity();
    const Eigen::Vector3d a_L = X_HP.linear().transpose() * a;
    for (std::size_t k = 0; k < palm_link.collisions.size(); ++k) {
      const auto& s = palm_link.collisions[k];
      centroid += X_HP * s.X_LG.translation();
      top = std::max(top, ShapeSupport(s, a_L, MeshSupportOf(collision, palm, static_cast<int>(k), a_L)) +
                              X_HP.translation().dot(a));
    }
    centroid /= static_cast<double>(palm_link.collisions.size());
    frame.p_HP = centroid + (top - centroid.dot(a)) * a;
  } else {
    frame.p_HP = X_HP.translation();
  }
  const OppositionAxis opposition = HandOppositionAxis(hand, a);
  if (opposition.valid) {
    frame.o_H = opposition.o_H;
    frame.aperture = opposition.aperture;
  }
  if (reach != nullptr) {
    double r = 0;
    for (std::size_t l = 0; l < hand.links.size(); ++l) {
      if (static_cast<int>(l) == palm) continue;
      const Eigen::Vector3d a_L = X[l].linear().transpose() * a;
      for (std::size_t k = 0; k < hand.links[l].collisions.size(); ++k) {
        const double mesh = MeshSupportOf(collision, static_cast<int>(l), static_cast<int>(k), a_L);
        r = std::max(r, ShapeSupport(hand.links[l].collisions[k], a_L, mesh) + X[l].translation().dot(a) -
                            frame.p_HP.dot(a));
      }
    }
    *reach = r;
  }
  return frame;
}

// ---------------------------------------------------------------------------------------------------------
struct PlanningContext::Impl {
  const kinematics::HandModel* hand = nullptr;
  const objects::ObjectModel* object = nullptr;
  PlanningScene scene;
  PlannerOptions options;
  std::unique_ptr<CollisionScene> collision;
  std::unique_ptr<PreshapeModel> preshape;
  std::unique_ptr<GraspSearchSpace> space;
  std::unique_ptr<HandClearance> clearance;
  ApproachFrame frame;
  double reach = 0;
  double max_backoff = 0;  // resolved placement_options.max_backoff
};

PlanningContext::PlanningContext(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                 const PlanningScene& scene, const PlannerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  options.Validate();
  scene.Validate();
  impl_->hand = &hand;
  impl_->object = &object;
  impl_->scene = scene;
  impl_->options = options;
  impl_->collision = std::make_unique<CollisionScene>(hand, object, scene.X_WO, scene.obstacles);
  impl_->preshape = std::make_unique<PreshapeModel>(hand, options.preshape);
  impl_->frame = HandApproachFrame(hand, &impl_->reach, impl_->collision.get());
  impl_->clearance = std::make_unique<HandClearance>(hand, object, *impl_->collision);
  impl_->max_backoff = options.placement_options.max_backoff >= 0 ? options.placement_options.max_backoff
                                                                  : std::max(impl_->reach, 1e-3);
  SamplerOptions sampler = SamplerOptionsFor(options);
  if (options.auto_standoff) {
    sampler.standoff_min = 0.0;
    sampler.standoff_max = std::max(impl_->reach, 1e-3);
  }
  sampler.opposition_max_depth = kOppositionDepth * impl_->reach;
  impl_->options.sampler = sampler;
  SearchBounds bounds;
  Eigen::AlignedBox3d box;
  for (const auto& v : object.mesh().vertices) box.extend(scene.X_WO * v);
  const double margin = sampler.standoff_max + impl_->frame.p_HP.norm() + impl_->reach + 0.01;
  bounds.position = Eigen::AlignedBox3d(box.min().array() - margin, box.max().array() + margin);
  bounds.activation_lower = impl_->preshape->lower();
  bounds.activation_upper = impl_->preshape->upper();
  for (const Obstacle& ob : scene.obstacles) {
    if (ob.type == Obstacle::Type::kHalfspace) {
      bounds.palm_exclusions.emplace_back(ob.normal_W.x(), ob.normal_W.y(), ob.normal_W.z(), ob.offset);
    }
  }
  impl_->space = std::make_unique<GraspSearchSpace>(object, scene.X_WO, impl_->frame, bounds, sampler);
}

PlanningContext::~PlanningContext() = default;
PlanningContext::PlanningContext(PlanningContext&&) noexcept = default;

void PlanningContext::WidenPreshape(std::uint64_t index, int attempt, GraspSample* s) const {
  const Impl& c = *impl_;
  if (!s->opposition) return;
  const double needed = s->width + c.options.sampler.opposition_margin;
  kinematics::LinkPoses X_H;
  const SearchBounds& b = c.space->bounds();
  for (int redraw = 0; redraw <= kApertureRedraws; ++redraw) {
    if (redraw > 0) {
      const std::uint64_t stream =
          kStreamAperture + static_cast<std::uint64_t>(attempt * kApertureRedraws + redraw) * 1024;
      for (Eigen::Index k = 0; k < s->activation.size(); ++k) {
        const double u = Uniform01(DeriveSeed(c.options.seed, index, stream + static_cast<std::uint64_t>(k)));
        s->activation[k] = b.activation_lower[k] + u * (b.activation_upper[k] - b.activation_lower[k]);
      }
    }
    kinematics::ForwardKinematics(*c.hand, Eigen::Isometry3d::Identity(), c.preshape->JointValues(s->activation), &X_H);
    if (FingertipSpan(*c.hand, X_H, c.frame.o_H) >= needed) return;
  }
}

bool PlanningContext::PlaceSample(std::uint64_t index, int attempt, GraspSample* s) const {
  const Impl& c = *impl_;
  const PlacementOptions& po = c.options.placement_options;
  const double u = Uniform01(DeriveSeed(c.options.seed, index, kStreamMargin + static_cast<std::uint64_t>(attempt)));
  const double margin = po.margin_min + u * (po.margin_max - po.margin_min);
  kinematics::LinkPoses X_H;
  kinematics::ForwardKinematics(*c.hand, Eigen::Isometry3d::Identity(), c.preshape->JointValues(s->activation), &X_H);
  const Placement p = c.clearance->Place(s->X_WH, X_H, s->X_WH.linear() * c.frame.a_H, margin, c.max_backoff, po);
  if (p.status != PlacementStatus::kPlaced) return false;
  // An opposition sample whose section stays deeper below the palm than the fingers reach (something
  // around it stopped the hand first) cannot be closed on by opposing fingers: redraw it.
  if (s->opposition && (p.X_WH.linear() * c.frame.a_H).dot(s->section_center_W - p.X_WH * c.frame.p_HP) >
                           kOppositionDepth * c.reach) {
    return false;
  }
  s->X_WH = p.X_WH;
  s->clear = true;
  return true;
}

GraspSample PlanningContext::Sample(std::uint64_t index) const {
  const Impl& c = *impl_;
  GraspSample s = c.space->Sample(DeriveSeed(c.options.seed, index, kStreamSample));
  WidenPreshape(index, 0, &s);
  if (c.options.placement != PlacementMode::kClearance) return s;
  for (int attempt = 0; attempt < c.options.placement_options.attempts; ++attempt) {
    if (attempt > 0) {
      s = c.space->Sample(DeriveSeed(c.options.seed, index, kStreamRedraw + static_cast<std::uint64_t>(attempt)));
      WidenPreshape(index, attempt, &s);
    }
    if (PlaceSample(index, attempt, &s)) return s;
  }
  s.placement_failed = true;
  return s;
}

GraspSample PlanningContext::SampleNear(std::uint64_t index, const GraspSample& center) const {
  const Impl& c = *impl_;
  const LocalSearchOptions& l = c.options.local_search;
  const SearchBounds& b = c.space->bounds();
  const double activation_radius =
      l.activation_fraction * (b.activation_upper - b.activation_lower).maxCoeff();
  GraspSample s;
  const int attempts = c.options.placement == PlacementMode::kClearance ? c.options.placement_options.attempts : 1;
  for (int attempt = 0; attempt < attempts; ++attempt) {
    s = c.space->SampleNear(center, l.position_radius, l.angle_radius, activation_radius,
                            DeriveSeed(c.options.seed, index, kStreamNear + static_cast<std::uint64_t>(attempt)));
    s.opposition = false;  // the perturbed hand no longer straddles the drawn section
    s.local = true;
    if (c.options.placement != PlacementMode::kClearance || PlaceSample(index, attempt, &s)) return s;
  }
  s.placement_failed = true;
  return s;
}
const GraspSearchSpace& PlanningContext::space() const { return *impl_->space; }
const CollisionScene& PlanningContext::collision() const { return *impl_->collision; }
const PreshapeModel& PlanningContext::preshape() const { return *impl_->preshape; }
const ApproachFrame& PlanningContext::approach_frame() const { return impl_->frame; }
double PlanningContext::reach() const { return impl_->reach; }
const HandClearance& PlanningContext::clearance() const { return *impl_->clearance; }
double PlanningContext::placement_max_backoff() const { return impl_->max_backoff; }

CandidateEvaluation PlanningContext::Evaluate(const GraspSample& sample, double threshold) const {
  CandidateEvaluation e;
  e.sample = sample;
  try {
    EvaluateInto(threshold, &e);
  } catch (const std::exception& ex) {  // a numerical failure stays local to this candidate
    e.value = ObjectiveValue{};
    e.rejection = kRejectNumericalFailure;
    e.error = ex.what();
  }
  return e;
}

void PlanningContext::EvaluateInto(double threshold, CandidateEvaluation* out) const {
  const Impl& c = *impl_;
  CandidateEvaluation& e = *out;
  const GraspSample sample = e.sample;
  const Eigen::VectorXd q_pre = c.preshape->JointValues(sample.activation);
  if (sample.placement_failed) {
    e.closing.q_preshape = q_pre;
    e.closing.q = q_pre;
    e.closing.X_WH = sample.X_WH;
    e.rejection = kRejectNoClearPlacement;
    return;
  }
  if (c.options.retreat_step > 0 && !sample.clear) {
    // Move back along the approach axis until the hand is free of the object (obstacles: CloseHand rejects).
    auto t0 = Clock::now();
    kinematics::LinkPoses Xh;
    kinematics::ForwardKinematics(*c.hand, Eigen::Isometry3d::Identity(), q_pre, &Xh);
    e.times.kinematics += Since(t0);
    t0 = Clock::now();
    const Eigen::Vector3d a_W = sample.X_WH.linear() * c.frame.a_H;
    auto hits = [&](const Eigen::Isometry3d& X_WH) {
      for (int l = 0; l < static_cast<int>(Xh.size()); ++l) {
        if (c.collision->HasGeometry(l) && c.collision->CollidesWithObject(l, X_WH * Xh[static_cast<std::size_t>(l)])) {
          return true;
        }
      }
      return false;
    };
    if (hits(sample.X_WH)) {
      bool free = false;
      for (double t = c.options.retreat_step; t <= c.reach + 1e-12; t += c.options.retreat_step) {
        Eigen::Isometry3d X = sample.X_WH;
        X.translation() -= t * a_W;
        if (!hits(X)) {
          e.sample.X_WH = X;
          e.retreat = t;
          free = true;
          break;
        }
      }
      if (!free) {
        e.times.preshape += Since(t0);
        e.closing.status = ClosingStatus::kPreshapeHitsObject;
        e.closing.q_preshape = q_pre;
        e.closing.q = q_pre;
        e.closing.X_WH = sample.X_WH;
        e.rejection = ClosingStatusName(e.closing.status);
        return;
      }
    }
    e.times.preshape += Since(t0);
  }
  e.closing = CloseHand(*c.hand, *c.object, *c.collision, e.sample.X_WH, q_pre, ClosingOptionsFor(c.options));
  e.times.closing += e.closing.stats.collision_seconds;
  e.times.kinematics += e.closing.stats.kinematics_seconds;
  if (e.closing.status == ClosingStatus::kPreshapeHitsObject ||
      e.closing.status == ClosingStatus::kPreshapeHitsObstacle) {
    e.rejection = ClosingStatusName(e.closing.status);
    return;
  }
  if (e.closing.contacts.empty()) {
    e.rejection = "no_contact";
    return;
  }
  auto t0 = Clock::now();
  std::vector<int> blocked = e.closing.obstacle_links;  // joint stops under force_limits statics
  blocked.insert(blocked.end(), e.closing.self_blocked_links.begin(), e.closing.self_blocked_links.end());
  e.model = BuildGraspModel(*c.hand, *c.object, c.scene.X_WO, e.closing.X_WH, e.closing.q, e.closing.contacts,
                            *c.preshape, c.options.scoring, blocked);
  e.times.kinematics += Since(t0);
  t0 = Clock::now();
  if (c.options.before_objective) c.options.before_objective(*e.model);
  e.value = EvaluateObjective(*e.model, c.options.objective, c.options.scoring, threshold);
  e.times.quality += Since(t0);
  e.rejection = e.value.rejection;
}

// ---------------------------------------------------------------------------------------------------------
namespace {

struct Entry {
  std::uint64_t index = 0;
  GraspSample sample;
  CandidateEvaluation eval;
  double score = 0;
  bool refined = false;
};

/// The failure record of an evaluation that ended in kRejectNumericalFailure.
CandidateFailure FailureOf(std::uint64_t candidate, const char* phase, const CandidateEvaluation& e) {
  CandidateFailure f;
  f.candidate = candidate;
  f.phase = phase;
  f.message = e.error;
  f.sample = e.sample;
  f.model = e.model;
  return f;
}

/// Ranks entries (score desc, index asc) and returns the distinct top-k positions.
std::vector<std::size_t> DistinctTop(const std::vector<Entry>& pool, std::size_t k, const PlannerOptions& o) {
  std::vector<double> scores;
  scores.reserve(pool.size());
  for (const auto& e : pool) scores.push_back(e.score);
  // Ties by candidate index, not pool position: pool order is deterministic but keep it explicit.
  std::vector<std::size_t> order(pool.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (pool[a].score != pool[b].score) return pool[a].score > pool[b].score;
    return pool[a].index < pool[b].index;
  });
  std::vector<double> sorted_scores;
  for (std::size_t i : order) sorted_scores.push_back(scores[i]);
  const auto kept = SelectDistinctTopK(
      sorted_scores,
      [&](std::size_t a, std::size_t b) {
        return PoseDistance(pool[order[a]].sample.X_WH, pool[order[b]].sample.X_WH, o.distinct_angle_scale);
      },
      k, o.distinct_distance);
  std::vector<std::size_t> out;
  for (std::size_t i : kept) out.push_back(order[i]);
  return out;
}

/// Counts a certified force-closure sample, and as distinct when it is ≥ distinct_distance from every
/// distinct one so far (in candidate order: deterministic whatever the thread count).
void CountForceClosure(const Eigen::Isometry3d& X_WH, const PlannerOptions& o, std::vector<Eigen::Isometry3d>* distinct,
                       PlanSummary* sum) {
  ++sum->force_closure;
  for (const auto& X : *distinct) {
    if (PoseDistance(X, X_WH, o.distinct_angle_scale) < o.distinct_distance) return;
  }
  distinct->push_back(X_WH);
  ++sum->distinct_force_closure;
}

/// Candidate `index`: near one of the elites with probability local_search.ratio (both choices from the
/// candidate's seed), else a global draw.
GraspSample LocalDraw(const PlanningContext& ctx, const PlannerOptions& o, const std::vector<GraspSample>& elites,
                      std::uint64_t index) {
  if (elites.empty()) return ctx.Sample(index);
  if (Uniform01(DeriveSeed(o.seed, index, kStreamLocal)) >= o.local_search.ratio) return ctx.Sample(index);
  const double u = Uniform01(DeriveSeed(o.seed, index, kStreamElite));
  const std::size_t which = std::min(elites.size() - 1, static_cast<std::size_t>(u * static_cast<double>(elites.size())));
  return ctx.SampleNear(index, elites[which]);
}

GraspSample Perturb(const GraspSample& s, const Eigen::VectorXd& x) {
  GraspSample p = s;
  p.clear = false;  // the perturbed hand may intersect the object: the retreat applies
  p.placement_failed = false;
  p.X_WH.translation() += x.head<3>();
  const Eigen::Vector3d w = x.segment<3>(3);
  const double angle = w.norm();
  if (angle > 0) p.X_WH.linear() = Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * s.X_WH.linear();
  p.activation = s.activation + x.tail(s.activation.size());
  return p;
}

}  // namespace

PlanResult PlanGrasps(const kinematics::HandModel& hand, const objects::ObjectModel& object,
                      const PlanningScene& scene, const PlannerOptions& options, const ProgressCallback& progress) {
  const auto t_start = Clock::now();
  PlanningContext ctx(hand, object, scene, options);
  const PlannerOptions& o = ctx.impl_->options;  // with the resolved stand-off
  const int threads = ResolveThreads(o.threads);
  const std::size_t K = static_cast<std::size_t>(o.grasps);
  PlanResult result;
  PlanSummary& sum = result.summary;
  sum.seed = o.seed;
  sum.threads = threads;
  sum.reach = ctx.reach();
  result.approach_frame = ctx.approach_frame();
  result.preshape_kind = ctx.preshape().kind_name();
  result.preshape_basis = ctx.preshape().basis();
  result.activation_labels = ctx.preshape().labels();
  sum.versions = {{"graspq", kVersion}};
  for (const auto& m : {quality::BackendVersions(), kinematics::BackendVersions(), objects::BackendVersions(),
                        BackendVersions()}) {
    sum.versions.insert(m.begin(), m.end());
  }

  // ---- Sampling in batches ----
  const double refine_share = o.refinement.enabled ? 0.2 : 0.0;
  const double sampling_deadline = o.time_limit * (1 - refine_share);
  const std::size_t pool_cap = std::max<std::size_t>(256, 16 * K);
  std::vector<Entry> pool;
  std::vector<Eigen::Isometry3d> distinct_fc;  // wrist poses of the distinct certified force-closure samples
  const auto t_sampling = Clock::now();
  const std::uint64_t total = static_cast<std::uint64_t>(o.max_samples);
  const std::uint64_t batch = static_cast<std::uint64_t>(o.batch_size);
  double best = 0;
  sum.stop_reason = "sample_budget";
  for (std::uint64_t start = 0; start < total; start += batch) {
    const std::size_t count = static_cast<std::size_t>(std::min(batch, total - start));
    // Threshold of this batch: the K-th best distinct score so far (frozen for the whole batch).
    double threshold = 0;
    if (!pool.empty()) {
      const auto top = DistinctTop(pool, K, o);
      if (top.size() == K) threshold = pool[top.back()].score;
    }
    // Centres of the local search: the best distinct accepted candidates at the batch's start.
    std::vector<GraspSample> elites;
    if (o.local_search.ratio > 0 && !pool.empty()) {
      for (std::size_t i : DistinctTop(pool, static_cast<std::size_t>(o.local_search.elites), o)) {
        elites.push_back(pool[i].sample);
      }
    }
    std::vector<Entry> results(count);
    ParallelFor(count, threads, [&](std::size_t i, int) {
      Entry& e = results[i];
      e.index = start + i;
      const auto t_draw = Clock::now();
      const GraspSample drawn = LocalDraw(ctx, o, elites, e.index);
      const double draw_seconds = Since(t_draw);
      e.eval = ctx.Evaluate(drawn, threshold);
      e.eval.times.sampling += draw_seconds;
      e.sample = e.eval.sample;
      e.score = e.eval.rejection.empty() ? e.eval.value.score : 0.0;
    });
    for (Entry& e : results) {
      ++sum.samples;
      if (e.sample.approach) ++sum.approach_samples;
      if (e.sample.opposition) ++sum.opposition_samples;
      if (e.sample.local) ++sum.local_samples;
      sum.times += e.eval.times;
      sum.collision_checks += static_cast<std::uint64_t>(e.eval.closing.stats.collision_checks);
      if (e.eval.value.force_closure) CountForceClosure(e.sample.X_WH, o, &distinct_fc, &sum);
      if (!e.eval.rejection.empty()) {
        ++sum.rejections[e.eval.rejection];
        if (e.eval.rejection == kRejectNumericalFailure) result.failures.push_back(FailureOf(e.index, "sampling", e.eval));
        continue;
      }
      ++sum.accepted;
      best = std::max(best, e.score);
      pool.push_back(std::move(e));
    }
    ++sum.batches;
    if (pool.size() > pool_cap) {
      // Keep the distinct top-K wherever they rank, then the best of the rest (score desc, index asc).
      const auto keep_top = DistinctTop(pool, K, o);
      std::vector<bool> keep(pool.size(), false);
      for (std::size_t i : keep_top) keep[i] = true;
      std::vector<std::size_t> order(pool.size());
      std::iota(order.begin(), order.end(), std::size_t{0});
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        if (pool[a].score != pool[b].score) return pool[a].score > pool[b].score;
        return pool[a].index < pool[b].index;
      });
      std::size_t room = pool_cap - keep_top.size();
      for (std::size_t i : order) {
        if (room == 0) break;
        if (!keep[i]) {
          keep[i] = true;
          --room;
        }
      }
      std::vector<Entry> kept;
      kept.reserve(pool_cap);
      for (std::size_t i : order) {
        if (keep[i]) kept.push_back(std::move(pool[i]));
      }
      pool = std::move(kept);
    }
    const double elapsed = Since(t_sampling);
    if (progress) {
      PlanProgress p;
      p.samples = sum.samples;
      p.accepted = sum.accepted;
      p.best_score = best;
      p.phase = "sampling";
      p.fraction = std::min(1.0, std::max(static_cast<double>(sum.samples) / static_cast<double>(total),
                                          elapsed / sampling_deadline));
      progress(p);
    }
    if (start + count < total && elapsed >= sampling_deadline) {
      sum.stop_reason = "time_limit";
      break;
    }
  }
  sum.sampling_seconds = Since(t_sampling);
  sum.evaluations_per_second =
      sum.sampling_seconds > 0 ? static_cast<double>(sum.samples) / sum.sampling_seconds : 0.0;
  sum.distinct_force_closure_per_second =
      sum.sampling_seconds > 0 ? static_cast<double>(sum.distinct_force_closure) / sum.sampling_seconds : 0.0;

  // ---- Refinement of the best distinct candidates ----
  const auto t_refine = Clock::now();
  if (o.refinement.enabled && !pool.empty()) {
    const std::size_t R = o.refinement.candidates > 0 ? static_cast<std::size_t>(o.refinement.candidates) : 2 * K;
    const auto chosen = DistinctTop(pool, R, o);
    const int nz = ctx.preshape().dimension();
    const Eigen::VectorXd z_lo = ctx.preshape().lower(), z_hi = ctx.preshape().upper();
    std::vector<std::optional<Entry>> refined(chosen.size());
    std::vector<RefineResult> runs(chosen.size());
    std::vector<PhaseTimes> refine_times(chosen.size());
    std::vector<std::vector<CandidateFailure>> refine_failures(chosen.size());
    std::atomic<bool> refine_cut{false};
    ParallelFor(chosen.size(), threads, [&](std::size_t i, int) {
      const Entry& base = pool[chosen[i]];
      const int n = 6 + nz;
      Eigen::VectorXd lower(n), upper(n), step(n);
      for (int k = 0; k < 3; ++k) {
        lower[k] = -o.refinement.position_radius;
        upper[k] = o.refinement.position_radius;
        lower[3 + k] = -o.refinement.angle_radius;
        upper[3 + k] = o.refinement.angle_radius;
      }
      for (int k = 0; k < nz; ++k) {
        const double half = o.refinement.activation_fraction * (z_hi[k] - z_lo[k]);
        lower[6 + k] = std::max(-half, z_lo[k] - base.sample.activation[k]);
        upper[6 + k] = std::min(half, z_hi[k] - base.sample.activation[k]);
        if (lower[6 + k] > 0) lower[6 + k] = 0;
        if (upper[6 + k] < 0) upper[6 + k] = 0;
      }
      for (int k = 0; k < n; ++k) step[k] = std::max(1e-6, (upper[k] - lower[k]) / 4);
      PhaseTimes& times = refine_times[i];
      Entry best_entry;
      double best_score = base.score;
      auto f = [&](const Eigen::VectorXd& x) {
        // Past the time limit the remaining evaluations are skipped (the run is then not reproducible).
        if (Since(t_start) > o.time_limit) {
          refine_cut = true;
          return 0.0;
        }
        CandidateEvaluation e = ctx.Evaluate(Perturb(base.sample, x), 0.0);
        const GraspSample s = e.sample;
        times += e.times;
        if (e.rejection == kRejectNumericalFailure) refine_failures[i].push_back(FailureOf(base.index, "refinement", e));
        const double v = e.rejection.empty() ? e.value.score : 0.0;
        if (v > best_score) {
          best_score = v;
          best_entry.index = base.index;
          best_entry.sample = s;
          best_entry.eval = std::move(e);
          best_entry.score = v;
          best_entry.refined = true;
        }
        return v;
      };
      runs[i] = MaximizeInBox(f, Eigen::VectorXd::Zero(n), lower, upper, step, o.refinement.nlopt);
      if (best_entry.refined) refined[i] = std::move(best_entry);
    });
    sum.refine_time_limited = refine_cut.load();
    for (std::size_t i = 0; i < chosen.size(); ++i) {
      ++sum.refined;
      sum.refine_evaluations += static_cast<std::uint64_t>(runs[i].evaluations);
      sum.times += refine_times[i];
      for (auto& f : refine_failures[i]) result.failures.push_back(std::move(f));
      if (refined[i]) {
        ++sum.refine_improved;
        pool[chosen[i]] = std::move(*refined[i]);
      }
    }
  }
  sum.refine_seconds = Since(t_refine);

  // ---- Final selection, measures, approach ----
  const auto top = DistinctTop(pool, K, o);
  result.grasps.resize(top.size());
  const bool robust = NeedsRobustness(o.objective);
  const auto t_measures = Clock::now();
  std::vector<std::optional<CandidateFailure>> final_failures(top.size());
  ParallelFor(top.size(), threads, [&](std::size_t i, int) {
    Entry& e = pool[top[i]];
    PlannedGrasp& g = result.grasps[i];
    g.rank = static_cast<int>(i) + 1;
    g.candidate = e.index;
    g.refined = e.refined;
    g.sample = e.sample;
    g.X_WH = e.eval.closing.X_WH;
    g.q_preshape = e.eval.closing.q_preshape;
    g.q = e.eval.closing.q;
    g.contacts = e.eval.closing.contacts;
    g.model = *e.eval.model;
    g.score = e.score;
    const auto t0 = Clock::now();
    try {
      ScoringOptions measures_options = o.scoring;
      measures_options.report_uncertainty |= o.objective == Objective::kRobustQU;
      g.measures = ComputeMeasures(g.model, measures_options, robust);
    } catch (const std::exception& ex) {  // the grasp is dropped below, the failure kept
      final_failures[i] = FailureOf(e.index, "measures", e.eval);
      final_failures[i]->message = ex.what();
    }
    g.times.quality = Since(t0);
    g.force_closure = g.measures.q_u.status == quality::EpsilonStatus::kForceClosure;
  });
  sum.measures_seconds = Since(t_measures);
  const auto t_approach = Clock::now();
  if (o.approach.enabled) {
    ParallelFor(result.grasps.size(), threads, [&](std::size_t i, int) {
      if (final_failures[i]) return;
      PlannedGrasp& g = result.grasps[i];
      try {
        g.approach = CheckApproach(hand, ctx.collision(), g.sample.X_WH, g.q_preshape, ctx.approach_frame().a_H,
                                   DeriveSeed(o.seed, g.candidate, kStreamApproach), o.approach);
      } catch (const std::exception& ex) {
        final_failures[i] = FailureOf(g.candidate, "approach", pool[top[i]].eval);
        final_failures[i]->message = ex.what();
      }
    });
  }
  sum.approach_seconds = Since(t_approach);
  // Grasps whose measures or approach check threw leave the result (ranks close up); failures are kept.
  std::vector<PlannedGrasp> kept;
  for (std::size_t i = 0; i < result.grasps.size(); ++i) {
    if (final_failures[i]) {
      result.failures.push_back(std::move(*final_failures[i]));
      continue;
    }
    kept.push_back(std::move(result.grasps[i]));
    kept.back().rank = static_cast<int>(kept.size());
  }
  result.grasps = std::move(kept);
  sum.numerical_failures = result.failures.size();
  if (result.grasps.empty()) {
    result.status = PlanStatus::kNoGraspFound;
  } else {
    result.status = result.grasps.size() == K ? PlanStatus::kSuccess : PlanStatus::kPartial;
  }
  sum.total_seconds = Since(t_start);
  return result;
}

SamplerOptions SamplerOptionsFor(const PlannerOptions& o) {
  SamplerOptions sampler = o.sampler;
  sampler.opposition_cone = std::min(std::atan(ClosingOptionsFor(o).friction), M_PI / 2 - 1e-6);
  return sampler;
}

ClosingOptions ClosingOptionsFor(const PlannerOptions& o) {
  ClosingOptions closing = o.closing;
  closing.friction = o.scoring.friction;
  if (o.scoring.cone.model == quality::ConeModel::kLinear) closing.friction *= std::cos(M_PI / o.scoring.cone.edges);
  return closing;
}

}  // namespace graspq::planner
