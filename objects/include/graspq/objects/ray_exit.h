#pragma once
/// \file
/// Where a ray that starts on (or inside) a closed object leaves it: sphere tracing on the signed distance
/// of a SurfaceBvh (Hart, "Sphere tracing: a geometric method for the antialiased ray tracing of implicit
/// surfaces", The Visual Computer 12(10), 1996). Each step advances by the distance to the nearest surface,
/// which no surface is closer than, so the trace cannot jump over a thin wall; it stops on the first
/// surface the ray meets whose outward normal faces along the ray. Used by the planner's opposition
/// sampler to find the far side of an object section. Const and thread-safe.

#include <Eigen/Core>

#include "graspq/objects/surface_bvh.h"

namespace graspq::objects {

/// Result of TraceExit, in the frame of the BVH's mesh.
struct RayExit {
  bool found = false;                             ///< The ray left the solid within max_length.
  double t = 0.0;                                 ///< Distance along the ray to the exit point [m].
  Eigen::Vector3d p = Eigen::Vector3d::Zero();    ///< Exit point on the surface (within `tolerance`).
  Eigen::Vector3d n = Eigen::Vector3d::Zero();    ///< Outward unit normal of the face hit.
  int steps = 0;                                  ///< Closest-point queries made.
};

/// The first point where the ray p + t·dir (t > 0; dir need not be unit) leaves the solid bounded by the
/// BVH's mesh, for p on the surface or inside. A ray that starts on the surface heading outwards, runs
/// out of `max_length`, or needs more than `max_steps` queries (grazing exits) is not found. The exit is
/// located within `tolerance` [m] (> 0). Throws InputError for a zero or non-finite direction or point.
RayExit TraceExit(const SurfaceBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double max_length,
                  double tolerance, int max_steps = 200);

}  // namespace graspq::objects
