#pragma once
/// \file
/// Versions of the third-party libraries graspq::kinematics was built with.
#include <map>
#include <string>

namespace graspq::kinematics {
/// {"urdfdom": "...", "yaml-cpp": "..."}.
std::map<std::string, std::string> BackendVersions();
}  // namespace graspq::kinematics
