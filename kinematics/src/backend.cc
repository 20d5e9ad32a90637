#include "graspq/kinematics/backend.h"

namespace graspq::kinematics {
std::map<std::string, std::string> BackendVersions() {
  return {{"urdfdom", GRASPQ_URDFDOM_VERSION}, {"yaml-cpp", GRASPQ_YAMLCPP_VERSION}};
}
}  // namespace graspq::kinematics
