#include "graspq/quality/explicit_epsilon.h"

#include <chrono>

#include "graspq/common/error.h"
#include "graspq/quality/convex_hull.h"

namespace graspq::quality {

void ExplicitEpsilonOptions::Validate() const {
  GRASPQ_THROW_UNLESS(max_points >= 1, "explicit epsilon options: max_points must be >= 1, got ",
                      max_points);
}

ExplicitEpsilonResult ComputeEpsilonExplicit(const Grasp& grasp, WrenchSpace space,
                                             const ExplicitEpsilonOptions& options) {
  options.Validate();
  return ComputeEpsilonExplicit(BuildWrenchSpace(grasp, space), options);
}

ExplicitEpsilonResult ComputeEpsilonExplicit(const WrenchSpaceModel& model,
                                             const ExplicitEpsilonOptions& options) {
  options.Validate();
  const auto start = std::chrono::steady_clock::now();
  ExplicitEpsilonResult result;
  result.space = model.space;
  result.conventions = model.conventions;
  const std::int64_t full_count = ExplicitPointCount(model);  // throws for an exact cone
  const WrenchSpaceRank rank = ComputeWrenchSpaceRank(model);
  result.rank = rank.rank;
  if (rank.rank < 6) {
    result.status = EpsilonStatus::kDegenerate;
    result.weakest_direction = rank.null_direction;
    result.num_points = full_count;
  } else {
    const Matrix6Xd points =
        ExplicitWrenchPoints(model, options.max_points);  // throws above the limit
    result.num_points = full_count;
    const HullSummary hull = ComputeHull(points);
    result.hull_vertices = hull.num_vertices;
    result.hull_facets = hull.num_facets;
    result.weakest_direction = hull.nearest_facet.normal;
    // Same numerical zero as ComputeEpsilon: an offset within rounding of 0 is 0.
    if (hull.nearest_facet.offset > kZeroSupportTolerance * model.scale) {
      result.status = EpsilonStatus::kForceClosure;
      result.value = hull.nearest_facet.offset;
    } else {
      result.status = EpsilonStatus::kNotForceClosure;
      result.value = 0.0;
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace graspq::quality
