#include "graspq/objects/ray_exit.h"

#include <algorithm>
#include <cmath>

#include "graspq/common/error.h"

namespace graspq::objects {

RayExit TraceExit(const SurfaceBvh& bvh, const Eigen::Vector3d& p, const Eigen::Vector3d& dir, double max_length,
                  double tolerance, int max_steps) {
  GRASPQ_THROW_UNLESS(p.allFinite() && dir.allFinite() && dir.norm() > 0, "TraceExit: needs a finite point and a "
                      "non-zero direction, got p ", p.transpose(), ", dir ", dir.transpose());
  GRASPQ_THROW_UNLESS(std::isfinite(tolerance) && tolerance > 0, "TraceExit: tolerance must be > 0, got ", tolerance);
  const Eigen::Vector3d d = dir.normalized();
  RayExit out;
  double t = tolerance;  // off the start point, which may lie on the surface
  while (t <= max_length && out.steps < max_steps) {
    const Eigen::Vector3d q = p + t * d;
    const SurfacePoint s = bvh.ClosestPoint(q);
    ++out.steps;
    if (out.steps == 1 && s.signed_distance > 0) return out;  // heading out of (or starting outside) the solid
    // At the exit (or just past it, by rounding) the nearest surface is ahead with its normal along d;
    // near the entry it is behind, facing against d, and the trace keeps going.
    if (s.signed_distance > -tolerance && s.n_O.dot(d) > 0) {
      out.found = true;
      out.t = t;
      out.p = s.p_OS;
      out.n = s.n_O;
      return out;
    }
    if (s.signed_distance > 0) return out;  // outside, behind a surface facing backwards: p was not inside
    t += std::max(-s.signed_distance, tolerance);
  }
  return out;
}

}  // namespace graspq::objects
