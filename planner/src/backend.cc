#include "graspq/planner/backend.h"

#include <nlopt.h>
#include <ompl/config.h>

#include <string>

namespace graspq::planner {
std::map<std::string, std::string> BackendVersions() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  const std::string ompl = std::to_string(OMPL_MAJOR_VERSION) + "." +
                           std::to_string(OMPL_MINOR_VERSION) + "." +
                           std::to_string(OMPL_PATCH_VERSION);
  return {{"ompl", ompl},
          {"nlopt", std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix)}};
}
}  // namespace graspq::planner
