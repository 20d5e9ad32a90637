#pragma once
/// \file
/// The explicit (reference) Q_ε: enumerate every point of the wrench space's vertex combinations
/// (S: the union of the contact cone vertices, F: all (m+1)^nc Minkowski sums, U: the products over
/// actuators), convex-hull them with qhull and take the smallest facet offset. This is what
/// GraspIt! does. It is exponential in the number of contacts, so it is guarded by a point limit
/// that fails with a clear InputError instead of exhausting memory. Use it for tests and
/// benchmarks; use ComputeEpsilon (epsilon.h) otherwise.

#include <cstdint>

#include "graspq/quality/epsilon.h"
#include "graspq/quality/grasp.h"
#include "graspq/quality/types.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::quality {

/// Options of ComputeEpsilonExplicit.
struct ExplicitEpsilonOptions {
  /// Refuse (InputError) when the point count exceeds this. 2·10⁶ points are 96 MB of coordinates
  /// before qhull's own data; the default allows nc = 6, m = 8 for F (531441 points). ≥ 1.
  std::int64_t max_points = 2'000'000;
  /// Throws graspq::InputError if max_points < 1.
  void Validate() const;
};

/// Result of the explicit method.
struct ExplicitEpsilonResult {
  WrenchSpace space = WrenchSpace::kF;
  /// kForceClosure, kNotForceClosure (origin not strictly inside the hull) or kDegenerate (rank <
  /// 6).
  EpsilonStatus status = EpsilonStatus::kDegenerate;
  double value = 0.0;  ///< Smallest facet offset [N]; exactly 0 unless force closure.
  /// Outward unit normal of the nearest facet (a separating direction when not force closure; the
  /// null direction when degenerate).
  Vector6d weakest_direction = Vector6d::Zero();
  std::int64_t num_points = 0;  ///< Points enumerated.
  int hull_vertices = 0;
  int hull_facets = 0;
  int rank = 0;
  double seconds = 0.0;  ///< Wall time including enumeration.
  WrenchConventions conventions;
};

/// Explicit Q_ε of GWS_space. Linear cones only. Throws InputError for invalid input, an exact cone
/// or a point count above options.max_points (naming the count and the limit); InternalError if
/// qhull fails.
ExplicitEpsilonResult ComputeEpsilonExplicit(const Grasp& grasp, WrenchSpace space,
                                             const ExplicitEpsilonOptions& options = {});

/// Same, on a prebuilt wrench-space model.
ExplicitEpsilonResult ComputeEpsilonExplicit(const WrenchSpaceModel& model,
                                             const ExplicitEpsilonOptions& options = {});

}  // namespace graspq::quality
