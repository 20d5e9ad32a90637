#include "graspq/quality/backend.h"

#include <Eigen/Core>

extern "C" {
#include <libqhull_r/libqhull_r.h>
}

namespace graspq::quality {
std::map<std::string, std::string> BackendVersions() {
  return {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                        "." + std::to_string(EIGEN_MINOR_VERSION)},
          {"qhull", qh_version2}};
}
}  // namespace graspq::quality
