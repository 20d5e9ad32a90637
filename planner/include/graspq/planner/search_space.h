#pragma once
/// \file
/// The planner's search space: wrist pose X_WH in SE(3) × pre-shape activation z in R^nz (synergy or
/// actuator coordinates), built on OMPL's SE3StateSpace and RealVectorStateSpace, with a seeded OMPL
/// state sampler that mixes two proposals:
///  - approach samples: a point S on the object surface (area-uniform) with outward normal n; the palm
///    centre P is put at S + d·n with a stand-off d ∈ [standoff_min, standoff_max], the approach axis a
///    points along −n tilted by at most `approach_cone`, and the roll about a is uniform in [0, 2π);
///  - opposition samples (a share `opposition_ratio` of the approach samples, for a hand with an opposition
///    axis): a point S1 on the surface with normal n1, a grasp axis g within `opposition_cone` of −n1, and
///    the point S2 where the ray S1 + t·g leaves the object (sphere tracing on the object's signed
///    distance, objects/surface_bvh.h); the pair is kept if the section |S2 − S1| is narrower than the
///    hand's aperture minus `opposition_margin` and g is within the cone of the exit normal n2 (an
///    antipodal pair, as Dex-Net's and GPD's samplers draw them). The hand's opposition axis o_H is turned
///    onto ±g, its approach axis onto a uniform direction orthogonal to g, and the palm centre is put on
///    the line through the midpoint, a stand-off outside the surface (a midpoint deeper than
///    `opposition_max_depth` below the surface is refused). Without such a pair in 8 draws
///    the draw is an approach sample;
///  - uniform samples: position uniform in the position bounds, orientation uniform on SO(3).
/// The activation is uniform in its bounds in every case. OMPL types stay in the .cc file.
///
/// Frames: W world, O object, H hand (wrist / URDF root link) frame, P palm centre.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/objects/object_model.h"

namespace graspq::planner {

/// Where the palm centre is and which way the hand approaches, in the hand frame H.
struct ApproachFrame {
  Eigen::Vector3d p_HP = Eigen::Vector3d::Zero();  ///< Palm centre in H [m].
  Eigen::Vector3d a_H = Eigen::Vector3d::UnitZ();  ///< Approach axis in H (unit): from the palm towards the object.
  Eigen::Vector3d b_H = Eigen::Vector3d::UnitX();  ///< Roll reference axis in H, orthogonal to a_H (unit).
  /// Opposition axis in H (unit, orthogonal to a_H): the line along which the hand's opposing fingers
  /// close on an object between them. Used only if aperture > 0.
  Eigen::Vector3d o_H = Eigen::Vector3d::UnitX();
  /// Span of the open hand's fingertips along o_H [m]: the widest section its opposing fingers can take;
  /// 0 if the hand has no opposing fingers (then no opposition samples are drawn).
  double aperture = 0.0;
  /// Throws InputError if an axis is not unit length (±1e-6), the axes are not orthogonal, or a value is not finite.
  void Validate() const;
};

/// Bounds of the search space.
struct SearchBounds {
  Eigen::AlignedBox3d position;     ///< Bounds on the wrist position p_WH [m] (world).
  Eigen::VectorXd activation_lower;  ///< Lower bounds of z (size nz ≥ 1).
  Eigen::VectorXd activation_upper;  ///< Upper bounds of z (size nz), ≥ lower.
  /// Half-spaces {p : n·p ≤ d} (stored as (n, d), n unit, world) where the palm centre must not be, e.g.
  /// below a table. A draw that puts it there is redrawn (up to 32 times, from the same seeded RNG).
  std::vector<Eigen::Vector4d> palm_exclusions;
  /// Throws InputError naming the field if sizes differ, nz = 0, a bound is not finite, or lower > upper.
  void Validate() const;
};

/// Options of the mixed sampler.
struct SamplerOptions {
  double approach_ratio = 0.8;  ///< Probability of an approach sample (else uniform), in [0, 1].
  double standoff_min = 0.0;    ///< Smallest palm stand-off from the surface along the normal [m], ≥ 0.
  double standoff_max = 0.04;   ///< Largest stand-off [m], ≥ standoff_min.
  double approach_cone = 0.35;  ///< Largest tilt of the approach axis away from −n [rad], in [0, π/2].
  /// Share of the approach samples drawn as opposition samples when the frame has an aperture, in [0, 1].
  /// Default 0.5: with the planner's local search it gave the best Q_U at a fixed time budget in the cases
  /// measured (docs/planner.md, "Search at a fixed time budget").
  double opposition_ratio = 0.5;
  /// Largest angle between the grasp axis and each surface normal of an opposition pair [rad], in [0, π/2)
  /// (the planner sets the friction cone's half-angle, atan μ).
  double opposition_cone = 0.35;
  /// An opposition pair's section must be narrower than the aperture minus this [m], ≥ 0.
  double opposition_margin = 0.01;
  /// Deepest section centre below the object's surface along the approach [m] (the palm cannot get
  /// closer to it); 0: no limit. The planner sets it from the hand's reach.
  double opposition_max_depth = 0.0;
  /// Throws InputError naming the field if a value is out of range.
  void Validate() const;
};

/// One point of the search space.
struct GraspSample {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< Wrist pose in world.
  Eigen::VectorXd activation;                              ///< Pre-shape activation z (size nz).
  bool approach = false;  ///< True if drawn by the approach proposal (false: uniform or given).
  bool opposition = false;  ///< True if drawn by the opposition proposal (then approach is true too).
  bool local = false;       ///< True if drawn near an earlier candidate (the planner's local search).
  double width = 0.0;       ///< Opposition samples: the object's section |S2 − S1| along the grasp axis [m].
  Eigen::Vector3d section_center_W = Eigen::Vector3d::Zero();  ///< Opposition samples: (S1 + S2)/2, world.
  /// True if the clearance placement put it there (planner/clearance.h): the open hand at the pre-shape
  /// intersects neither the object nor an obstacle, so the planner's retreat is skipped.
  bool clear = false;
  /// True if the clearance placement gave up on this candidate (every draw missed the object or hit an
  /// obstacle): the planner rejects it as no_clear_placement without closing.
  bool placement_failed = false;
};

/// The search space and its sampler. Immutable after construction; const members are thread-safe.
class GraspSearchSpace {
 public:
  /// Copies the object's surface (placed in world by X_WO) for the approach proposal.
  /// Throws InputError if frame, bounds or options are invalid.
  GraspSearchSpace(const objects::ObjectModel& object, const Eigen::Isometry3d& X_WO, const ApproachFrame& frame,
                   const SearchBounds& bounds, const SamplerOptions& options);
  ~GraspSearchSpace();
  GraspSearchSpace(GraspSearchSpace&&) noexcept;
  GraspSearchSpace& operator=(GraspSearchSpace&&) noexcept;

  /// Draws one sample from a fresh OMPL sampler whose RNG is seeded with `seed`: the same seed gives
  /// the same sample on any thread. Approach samples whose wrist position falls outside the position
  /// bounds are clamped into them (OMPL enforceBounds).
  GraspSample Sample(std::uint32_t seed) const;

  /// A sample near `center`: position within ±`radius` [m] per axis, orientation rotated by an angle
  /// ≤ `angle` [rad] about a uniform axis, activation within ±`activation_radius` per coordinate;
  /// then clamped into the bounds. Seeded like Sample.
  GraspSample SampleNear(const GraspSample& center, double radius, double angle, double activation_radius,
                         std::uint32_t seed) const;

  /// OMPL's distance between two samples (SE3 position + orientation distance + activation distance).
  double Distance(const GraspSample& a, const GraspSample& b) const;
  /// True if `s` is inside the bounds (OMPL satisfiesBounds).
  bool SatisfiesBounds(const GraspSample& s) const;
  /// Clamps `s` into the bounds (OMPL enforceBounds).
  void EnforceBounds(GraspSample* s) const;

  /// nz.
  int activation_dimension() const;
  /// The bounds given at construction.
  const SearchBounds& bounds() const;
  /// The approach frame given at construction.
  const ApproachFrame& approach_frame() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspq::planner
