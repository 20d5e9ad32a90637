#include "graspq/planner/search_space.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <ompl/base/StateSampler.h>
#include <ompl/base/StateSpace.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include "graspq/common/error.h"
#include "graspq/objects/ray_exit.h"

namespace graspq::planner {
namespace ob = ompl::base;

void ApproachFrame::Validate() const {
  GRASPQ_THROW_UNLESS(p_HP.allFinite() && a_H.allFinite() && b_H.allFinite(),
                      "approach frame: non-finite value (p_HP ", p_HP.transpose(), ", a_H ", a_H.transpose(),
                      ", b_H ", b_H.transpose(), ")");
  GRASPQ_THROW_UNLESS(std::abs(a_H.norm() - 1) < 1e-6, "approach frame: a_H must be unit, norm ", a_H.norm());
  GRASPQ_THROW_UNLESS(std::abs(b_H.norm() - 1) < 1e-6, "approach frame: b_H must be unit, norm ", b_H.norm());
  GRASPQ_THROW_UNLESS(std::abs(a_H.dot(b_H)) < 1e-6, "approach frame: a_H and b_H must be orthogonal, a·b = ",
                      a_H.dot(b_H));
  GRASPQ_THROW_UNLESS(std::isfinite(aperture) && aperture >= 0, "approach frame: aperture must be >= 0 [m], got ",
                      aperture);
  if (aperture > 0) {
    GRASPQ_THROW_UNLESS(o_H.allFinite() && std::abs(o_H.norm() - 1) < 1e-6 && std::abs(a_H.dot(o_H)) < 1e-6,
                        "approach frame: the opposition axis o_H must be unit and orthogonal to a_H, got ",
                        o_H.transpose());
  }
}

void SearchBounds::Validate() const {
  GRASPQ_THROW_UNLESS(!position.isEmpty() && position.min().allFinite() && position.max().allFinite(),
                      "search bounds: position box must be finite and non-empty, got min ",
                      position.min().transpose(), " max ", position.max().transpose());
  GRASPQ_THROW_UNLESS(activation_lower.size() >= 1, "search bounds: activation dimension must be >= 1");
  GRASPQ_THROW_UNLESS(activation_lower.size() == activation_upper.size(), "search bounds: activation_lower has ",
                      activation_lower.size(), " entries, activation_upper ", activation_upper.size());
  for (std::size_t i = 0; i < palm_exclusions.size(); ++i) {
    GRASPQ_THROW_UNLESS(palm_exclusions[i].allFinite() && std::abs(palm_exclusions[i].head<3>().norm() - 1) < 1e-6,
                        "search bounds: palm exclusion ", i, " needs a unit normal and a finite offset, got ",
                        palm_exclusions[i].transpose());
  }
  for (Eigen::Index i = 0; i < activation_lower.size(); ++i) {
    GRASPQ_THROW_UNLESS(std::isfinite(activation_lower[i]) && std::isfinite(activation_upper[i]) &&
                            activation_lower[i] <= activation_upper[i],
                        "search bounds: activation ", i, " has bounds [", activation_lower[i], ", ",
                        activation_upper[i], "]");
  }
}

void SamplerOptions::Validate() const {
  GRASPQ_THROW_UNLESS(approach_ratio >= 0 && approach_ratio <= 1, "sampler.approach_ratio must be in [0, 1], got ",
                      approach_ratio);
  GRASPQ_THROW_UNLESS(std::isfinite(standoff_min) && standoff_min >= 0, "sampler.standoff_min must be >= 0, got ",
                      standoff_min);
  GRASPQ_THROW_UNLESS(std::isfinite(standoff_max) && standoff_max >= standoff_min,
                      "sampler.standoff_max must be >= standoff_min (", standoff_min, "), got ", standoff_max);
  GRASPQ_THROW_UNLESS(approach_cone >= 0 && approach_cone <= M_PI / 2,
                      "sampler.approach_cone must be in [0, pi/2] rad, got ", approach_cone);
  GRASPQ_THROW_UNLESS(opposition_ratio >= 0 && opposition_ratio <= 1,
                      "sampler.opposition_ratio must be in [0, 1], got ", opposition_ratio);
  GRASPQ_THROW_UNLESS(opposition_cone >= 0 && opposition_cone < M_PI / 2,
                      "sampler.opposition_cone must be in [0, pi/2) rad, got ", opposition_cone);
  GRASPQ_THROW_UNLESS(std::isfinite(opposition_margin) && opposition_margin >= 0,
                      "sampler.opposition_margin must be >= 0 [m], got ", opposition_margin);
  GRASPQ_THROW_UNLESS(std::isfinite(opposition_max_depth) && opposition_max_depth >= 0,
                      "sampler.opposition_max_depth must be >= 0 [m], got ", opposition_max_depth);
}

namespace {

/// The object's surface in world, for area-uniform sampling, and its signed distance for the
/// opposition proposal's ray exits (in the object frame O).
struct Surface {
  std::vector<Eigen::Vector3d> a, b, c, n;  // triangle corners and outward unit normals, world
  std::vector<double> cumulative;           // prefix sums of areas
  objects::SurfaceBvh bvh;                  // object frame
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  double diameter = 0;                      // bounding-box diagonal [m]
  /// Where the ray p_W + t·d_W (p_W on the surface or inside) leaves the object, in world.
  objects::RayExit Exit(const Eigen::Vector3d& p_W, const Eigen::Vector3d& d_W) const {
    objects::RayExit e = objects::TraceExit(bvh, X_WO.inverse() * p_W, X_WO.linear().transpose() * d_W, diameter,
                                            1e-6 * diameter, 64);
    e.p = X_WO * e.p;
    e.n = X_WO.linear() * e.n;
    return e;
  }
};

/// Draws per opposition proposal before it falls back to an approach sample.
constexpr int kOppositionDraws = 8;

Eigen::Vector3d AnyOrthogonal(const Eigen::Vector3d& d) {
  const Eigen::Vector3d other = std::abs(d.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  return d.cross(other).normalized();
}

/// OMPL state sampler for SE3 × R^nz mixing approach and uniform proposals; uses only its own rng_.
class MixedSampler final : public ob::StateSampler {
 public:
  MixedSampler(const ob::StateSpace* space, const Surface* surface, const ApproachFrame* frame,
               const SamplerOptions* options)
      : ob::StateSampler(space), surface_(surface), frame_(frame), options_(options) {}

  void Seed(std::uint32_t seed) { rng_.setLocalSeed(seed); }
  bool last_was_approach() const { return last_approach_; }
  bool last_was_opposition() const { return last_opposition_; }
  double last_width() const { return last_width_; }
  const Eigen::Vector3d& last_center() const { return last_center_; }

  void sampleUniform(ob::State* state) override {
    for (int attempt = 0; attempt < 32; ++attempt) {
      last_opposition_ = false;
      if (surface_ != nullptr && !surface_->cumulative.empty() && rng_.uniform01() < options_->approach_ratio) {
        // (No draw without the proposal: the approach samples stay those of earlier versions.)
        if (frame_->aperture > 0 && options_->opposition_ratio > 0 && rng_.uniform01() < options_->opposition_ratio) {
          for (int draw = 0; draw < kOppositionDraws && !last_opposition_; ++draw) {
            last_opposition_ = SampleOpposition(state);
          }
        }
        if (!last_opposition_) SampleApproach(state);
        last_approach_ = true;
      } else {
        SampleUniformState(state);
        last_approach_ = false;
      }
      space_->enforceBounds(state);
      if (PalmAllowed(state)) break;
    }
  }

  void SetExclusions(const std::vector<Eigen::Vector4d>* exclusions) { exclusions_ = exclusions; }

  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    Near(state, near, distance, distance, distance);
  }

  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    space_->copyState(state, mean);
    auto* se3 = Se3(state);
    se3->setXYZ(se3->getX() + stdDev * rng_.gaussian01(), se3->getY() + stdDev * rng_.gaussian01(),
                se3->getZ() + stdDev * rng_.gaussian01());
    const Eigen::Vector3d w(stdDev * rng_.gaussian01(), stdDev * rng_.gaussian01(), stdDev * rng_.gaussian01());
    Rotate(se3, w);
    auto* z = Activation(state);
    for (unsigned i = 0; i < Dim(); ++i) z->values[i] += stdDev * rng_.gaussian01();
    space_->enforceBounds(state);
  }

  void Near(ob::State* state, const ob::State* near, double radius, double angle, double activation_radius) {
    space_->copyState(state, near);
    auto* se3 = Se3(state);
    se3->setXYZ(se3->getX() + rng_.uniformReal(-radius, radius), se3->getY() + rng_.uniformReal(-radius, radius),
                se3->getZ() + rng_.uniformReal(-radius, radius));
    // Axis uniform on the sphere, angle uniform in [0, angle].
    const double u = rng_.uniformReal(-1, 1), phi = rng_.uniformReal(0, 2 * M_PI);
    const double s = std::sqrt(std::max(0.0, 1 - u * u));
    const Eigen::Vector3d axis(s * std::cos(phi), s * std::sin(phi), u);
    Rotate(se3, axis * rng_.uniformReal(0, angle));
    auto* z = Activation(state);
    for (unsigned i = 0; i < Dim(); ++i) z->values[i] += rng_.uniformReal(-activation_radius, activation_radius);
    space_->enforceBounds(state);
  }

 private:
  static ob::SE3StateSpace::StateType* Se3(ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::SE3StateSpace::StateType>(0);
  }
  static ob::RealVectorStateSpace::StateType* Activation(ob::State* s) {
    return s->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1);
  }
  unsigned Dim() const { return space_->as<ob::CompoundStateSpace>()->getSubspace(1)->getDimension(); }
  const ob::RealVectorBounds& ActivationBounds() const {
    return space_->as<ob::CompoundStateSpace>()->getSubspace(1)->as<ob::RealVectorStateSpace>()->getBounds();
  }
  const ob::RealVectorBounds& PositionBounds() const {
    return space_->as<ob::CompoundStateSpace>()->getSubspace(0)->as<ob::SE3StateSpace>()->getBounds();
  }

  static void Rotate(ob::SE3StateSpace::StateType* se3, const Eigen::Vector3d& rotation_vector) {
    auto& r = se3->rotation();
    Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
    const double angle = rotation_vector.norm();
    if (angle > 0) q = Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle)) * q;
    q.normalize();
    r.x = q.x();
    r.y = q.y();
    r.z = q.z();
    r.w = q.w();
  }

  void SampleActivation(ob::State* state) {
    auto* z = Activation(state);
    const auto& b = ActivationBounds();
    for (unsigned i = 0; i < Dim(); ++i) z->values[i] = rng_.uniformReal(b.low[i], b.high[i]);
  }

  void SampleUniformState(ob::State* state) {
    auto* se3 = Se3(state);
    const auto& b = PositionBounds();
    se3->setXYZ(rng_.uniformReal(b.low[0], b.high[0]), rng_.uniformReal(b.low[1], b.high[1]),
                rng_.uniformReal(b.low[2], b.high[2]));
    double q[4];
    rng_.quaternion(q);  // (x, y, z, w)
    auto& r = se3->rotation();
    r.x = q[0];
    r.y = q[1];
    r.z = q[2];
    r.w = q[3];
    SampleActivation(state);
  }

  /// An area-uniform surface point (world) and the outward normal of its triangle.
  void SampleSurfacePoint(Eigen::Vector3d* p_WS, Eigen::Vector3d* n) {
    const Surface& S = *surface_;
    const double total = S.cumulative.back();
    const double pick = rng_.uniform01() * total;
    std::size_t i = static_cast<std::size_t>(
        std::upper_bound(S.cumulative.begin(), S.cumulative.end(), pick) - S.cumulative.begin());
    if (i >= S.cumulative.size()) i = S.cumulative.size() - 1;
    const double r1 = std::sqrt(rng_.uniform01()), r2 = rng_.uniform01();
    *p_WS = (1 - r1) * S.a[i] + r1 * (1 - r2) * S.b[i] + r1 * r2 * S.c[i];
    *n = S.n[i];
  }

  /// −n tilted by θ ≤ cone (uniform over the cone's solid angle), uniform azimuth.
  Eigen::Vector3d InwardInCone(const Eigen::Vector3d& n, double cone) {
    const double cos_max = std::cos(cone);
    const double cos_t = 1 - rng_.uniform01() * (1 - cos_max);
    const double sin_t = std::sqrt(std::max(0.0, 1 - cos_t * cos_t));
    const double phi = rng_.uniformReal(0, 2 * M_PI);
    const Eigen::Vector3d u = AnyOrthogonal(n), v = n.cross(u);
    return (-cos_t * n + sin_t * (std::cos(phi) * u + std::sin(phi) * v)).normalized();
  }

  /// Writes the wrist pose that maps the hand axes (a_H, b_H) onto the world axes (d, e) and puts the
  /// palm centre at p_WP.
  void SetPose(const Eigen::Vector3d& d, const Eigen::Vector3d& e, const Eigen::Vector3d& hand_b,
               const Eigen::Vector3d& p_WP, ob::State* state) const {
    Eigen::Matrix3d world, hand;
    world << d, e, d.cross(e);
    hand << frame_->a_H, hand_b, frame_->a_H.cross(hand_b);
    const Eigen::Matrix3d R_WH = world * hand.transpose();
    const Eigen::Vector3d p_WH = p_WP - R_WH * frame_->p_HP;
    auto* se3 = Se3(state);
    se3->setXYZ(p_WH.x(), p_WH.y(), p_WH.z());
    const Eigen::Quaterniond q(R_WH);
    auto& r = se3->rotation();
    r.x = q.x();
    r.y = q.y();
    r.z = q.z();
    r.w = q.w();
  }

  /// The opposition proposal (header): false if this draw found no antipodal pair the hand can span.
  bool SampleOpposition(ob::State* state) {
    Eigen::Vector3d p1, n1;
    SampleSurfacePoint(&p1, &n1);
    const Eigen::Vector3d g = InwardInCone(n1, options_->opposition_cone);
    const objects::RayExit far = surface_->Exit(p1, g);
    if (!far.found || far.t > frame_->aperture - options_->opposition_margin) return false;
    if (far.n.dot(g) < std::cos(options_->opposition_cone)) return false;
    // Approach orthogonal to the grasp axis, uniform about it; the palm a stand-off outside the surface
    // on the line through the section's midpoint (which lies inside: the chord is inside up to its exit).
    const Eigen::Vector3d mid = p1 + 0.5 * far.t * g;
    const double psi = rng_.uniformReal(0, 2 * M_PI);
    const Eigen::Vector3d e1 = AnyOrthogonal(g), e2 = g.cross(e1);
    const Eigen::Vector3d d = std::cos(psi) * e1 + std::sin(psi) * e2;
    const objects::RayExit top = surface_->Exit(mid, -d);
    if (!top.found || (options_->opposition_max_depth > 0 && top.t > options_->opposition_max_depth)) return false;
    const double standoff = rng_.uniformReal(options_->standoff_min, options_->standoff_max);
    const Eigen::Vector3d o = rng_.uniform01() < 0.5 ? g : Eigen::Vector3d(-g);
    // SetPose maps (a_H, b_H) → (d, e); with b_H := o_H the opposition axis goes onto ±g.
    SetPose(d, o, frame_->o_H, mid - (top.t + standoff) * d, state);
    SampleActivation(state);
    last_width_ = far.t;
    last_center_ = mid;
    return true;
  }

  void SampleApproach(ob::State* state) {
    Eigen::Vector3d p_WS, n;
    SampleSurfacePoint(&p_WS, &n);
    // Approach direction d: −n tilted by θ (uniform over the cone's solid angle), azimuth φ.
    const Eigen::Vector3d d = InwardInCone(n, options_->approach_cone);
    const double standoff = rng_.uniformReal(options_->standoff_min, options_->standoff_max);
    const Eigen::Vector3d p_WP = p_WS - standoff * d;
    // Roll ψ about d: the hand's b axis goes to e = cos ψ·e1 + sin ψ·e2.
    const double psi = rng_.uniformReal(0, 2 * M_PI);
    const Eigen::Vector3d e1 = AnyOrthogonal(d), e2 = d.cross(e1);
    const Eigen::Vector3d e = std::cos(psi) * e1 + std::sin(psi) * e2;
    SetPose(d, e, frame_->b_H, p_WP, state);
    SampleActivation(state);
  }

  bool PalmAllowed(ob::State* state) const {
    if (exclusions_ == nullptr || exclusions_->empty()) return true;
    const auto* se3 = Se3(state);
    const auto& r = se3->rotation();
    const Eigen::Quaterniond q = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized();
    const Eigen::Vector3d p = Eigen::Vector3d(se3->getX(), se3->getY(), se3->getZ()) + q * frame_->p_HP;
    for (const auto& h : *exclusions_) {
      if (h.head<3>().dot(p) <= h[3]) return false;
    }
    return true;
  }

  const std::vector<Eigen::Vector4d>* exclusions_ = nullptr;
  const Surface* surface_;
  const ApproachFrame* frame_;
  const SamplerOptions* options_;
  bool last_approach_ = false;
  bool last_opposition_ = false;
  double last_width_ = 0;
  Eigen::Vector3d last_center_ = Eigen::Vector3d::Zero();
};

}  // namespace

struct GraspSearchSpace::Impl {
  ApproachFrame frame;
  SearchBounds bounds;
  SamplerOptions options;
  Surface surface;
  std::shared_ptr<ob::CompoundStateSpace> space;
  int nz = 0;

  void ToState(const GraspSample& s, ob::State* state) const {
    auto* se3 = state->as<ob::CompoundState>()->as<ob::SE3StateSpace::StateType>(0);
    se3->setXYZ(s.X_WH.translation().x(), s.X_WH.translation().y(), s.X_WH.translation().z());
    const Eigen::Quaterniond q(s.X_WH.linear());
    se3->rotation().x = q.x();
    se3->rotation().y = q.y();
    se3->rotation().z = q.z();
    se3->rotation().w = q.w();
    auto* z = state->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1);
    GRASPQ_THROW_UNLESS(s.activation.size() == nz, "grasp sample: activation has ", s.activation.size(),
                        " entries, the search space ", nz);
    for (int i = 0; i < nz; ++i) z->values[i] = s.activation[i];
  }
  GraspSample FromState(const ob::State* state) const {
    const auto* se3 = state->as<ob::CompoundState>()->as<ob::SE3StateSpace::StateType>(0);
    GraspSample s;
    const auto& r = se3->rotation();
    const Eigen::Quaterniond q = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized();
    s.X_WH.setIdentity();
    s.X_WH.linear() = q.toRotationMatrix();
    s.X_WH.translation() = Eigen::Vector3d(se3->getX(), se3->getY(), se3->getZ());
    const auto* z = state->as<ob::CompoundState>()->as<ob::RealVectorStateSpace::StateType>(1);
    s.activation.resize(nz);
    for (int i = 0; i < nz; ++i) s.activation[i] = z->values[i];
    return s;
  }
  /// A sampler whose RNG is seeded with `seed`.
  std::unique_ptr<MixedSampler> MakeSampler(std::uint32_t seed) const {
    auto sampler = std::make_unique<MixedSampler>(space.get(), &surface, &frame, &options);
    sampler->Seed(seed);
    sampler->SetExclusions(&bounds.palm_exclusions);
    return sampler;
  }
};

GraspSearchSpace::GraspSearchSpace(const objects::ObjectModel& object, const Eigen::Isometry3d& X_WO,
                                   const ApproachFrame& frame, const SearchBounds& bounds,
                                   const SamplerOptions& options)
    : impl_(std::make_unique<Impl>()) {
  frame.Validate();
  bounds.Validate();
  options.Validate();
  impl_->frame = frame;
  impl_->bounds = bounds;
  impl_->options = options;
  impl_->nz = static_cast<int>(bounds.activation_lower.size());
  const auto& mesh = object.mesh();
  impl_->surface.bvh = object.surface_bvh();
  impl_->surface.X_WO = X_WO;
  impl_->surface.diameter = object.bounding_box().diagonal().norm();
  double sum = 0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = X_WO * mesh.vertices[t[0]], b = X_WO * mesh.vertices[t[1]],
                          c = X_WO * mesh.vertices[t[2]];
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double area = 0.5 * cross.norm();
    if (!(area > 0)) continue;
    sum += area;
    impl_->surface.a.push_back(a);
    impl_->surface.b.push_back(b);
    impl_->surface.c.push_back(c);
    impl_->surface.n.push_back(cross.normalized());
    impl_->surface.cumulative.push_back(sum);
  }
  auto se3 = std::make_shared<ob::SE3StateSpace>();
  ob::RealVectorBounds pb(3);
  for (int k = 0; k < 3; ++k) {
    pb.setLow(k, bounds.position.min()[k]);
    pb.setHigh(k, bounds.position.max()[k]);
  }
  se3->setBounds(pb);
  auto act = std::make_shared<ob::RealVectorStateSpace>(impl_->nz);
  ob::RealVectorBounds ab(impl_->nz);
  for (int k = 0; k < impl_->nz; ++k) {
    ab.setLow(k, bounds.activation_lower[k]);
    ab.setHigh(k, bounds.activation_upper[k]);
  }
  act->setBounds(ab);
  impl_->space = std::make_shared<ob::CompoundStateSpace>();
  impl_->space->addSubspace(se3, 1.0);
  impl_->space->addSubspace(act, 1.0);
  impl_->space->lock();
  impl_->space->setup();
}

GraspSearchSpace::~GraspSearchSpace() = default;
GraspSearchSpace::GraspSearchSpace(GraspSearchSpace&&) noexcept = default;
GraspSearchSpace& GraspSearchSpace::operator=(GraspSearchSpace&&) noexcept = default;

GraspSample GraspSearchSpace::Sample(std::uint32_t seed) const {
  auto sampler = impl_->MakeSampler(seed);
  ob::State* state = impl_->space->allocState();
  sampler->sampleUniform(state);
  GraspSample s = impl_->FromState(state);
  s.approach = sampler->last_was_approach();
  s.opposition = sampler->last_was_opposition();
  if (s.opposition) {
    s.width = sampler->last_width();
    s.section_center_W = sampler->last_center();
  }
  impl_->space->freeState(state);
  return s;
}

GraspSample GraspSearchSpace::SampleNear(const GraspSample& center, double radius, double angle,
                                         double activation_radius, std::uint32_t seed) const {
  GRASPQ_THROW_UNLESS(radius >= 0 && angle >= 0 && activation_radius >= 0,
                      "SampleNear: radii must be >= 0, got ", radius, ", ", angle, ", ", activation_radius);
  auto sampler = impl_->MakeSampler(seed);
  ob::State* near = impl_->space->allocState();
  ob::State* state = impl_->space->allocState();
  impl_->ToState(center, near);
  sampler->Near(state, near, radius, angle, activation_radius);
  GraspSample s = impl_->FromState(state);
  s.approach = center.approach;
  s.opposition = center.opposition;
  s.width = center.width;
  s.section_center_W = center.section_center_W;
  impl_->space->freeState(near);
  impl_->space->freeState(state);
  return s;
}

double GraspSearchSpace::Distance(const GraspSample& a, const GraspSample& b) const {
  ob::State* sa = impl_->space->allocState();
  ob::State* sb = impl_->space->allocState();
  impl_->ToState(a, sa);
  impl_->ToState(b, sb);
  const double d = impl_->space->distance(sa, sb);
  impl_->space->freeState(sa);
  impl_->space->freeState(sb);
  return d;
}

bool GraspSearchSpace::SatisfiesBounds(const GraspSample& s) const {
  ob::State* st = impl_->space->allocState();
  impl_->ToState(s, st);
  const bool ok = impl_->space->satisfiesBounds(st);
  impl_->space->freeState(st);
  return ok;
}

void GraspSearchSpace::EnforceBounds(GraspSample* s) const {
  ob::State* st = impl_->space->allocState();
  impl_->ToState(*s, st);
  impl_->space->enforceBounds(st);
  const GraspSample before = *s;
  *s = impl_->FromState(st);
  s->approach = before.approach;
  s->opposition = before.opposition;
  s->width = before.width;
  s->section_center_W = before.section_center_W;
  s->local = before.local;
  impl_->space->freeState(st);
}

int GraspSearchSpace::activation_dimension() const { return impl_->nz; }
const SearchBounds& GraspSearchSpace::bounds() const { return impl_->bounds; }
const ApproachFrame& GraspSearchSpace::approach_frame() const { return impl_->frame; }

}  // namespace graspq::planner
