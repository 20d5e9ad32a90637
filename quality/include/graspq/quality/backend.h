#pragma once
/// \file
/// Versions of the third-party libraries graspq::quality was built with (recorded in result files).
#include <map>
#include <string>

namespace graspq::quality {
/// {"eigen": "3.4.0", "qhull": "..."}.
std::map<std::string, std::string> BackendVersions();
}  // namespace graspq::quality
