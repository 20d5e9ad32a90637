#pragma once
/// \file
/// Versions of the third-party libraries graspq::planner was built with.
#include <map>
#include <string>

namespace graspq::planner {
/// {"ompl": "...", "nlopt": "..."}.
std::map<std::string, std::string> BackendVersions();
}  // namespace graspq::planner
