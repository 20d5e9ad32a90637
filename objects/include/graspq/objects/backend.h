#pragma once
/// \file
/// Versions of the third-party libraries graspq::objects was built with.
#include <map>
#include <string>

namespace graspq::objects {
/// {"cgal": "...", "fcl": "..."}.
std::map<std::string, std::string> BackendVersions();
}  // namespace graspq::objects
