#include "graspq/objects/backend.h"

#include <CGAL/version.h>
#include <fcl/config.h>

namespace graspq::objects {
std::map<std::string, std::string> BackendVersions() {
  return {{"cgal", CGAL_VERSION_STR}, {"fcl", FCL_VERSION}};
}
}  // namespace graspq::objects
