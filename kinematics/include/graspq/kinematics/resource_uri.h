#pragma once
/// \file
/// Resolving the resource URIs of a URDF (<mesh filename>) to files, the way ROS tools do:
///  - `package://PKG/sub/path`: PKG is looked up, in this order, in the explicit package roots
///    (`--package-path DIR`, repeatable), the entries of ROS_PACKAGE_PATH, `share/` of every entry of
///    AMENT_PREFIX_PATH, and finally the URDF's own package (a directory called PKG, or holding a
///    package.xml that names PKG, at or above the URDF's directory, or a child of one of those).
///    Within a root R the package is R itself (R's name or R/package.xml names PKG), R/PKG, or a
///    directory up to three levels below R whose package.xml names PKG (rospack's crawl).
///  - `file:///abs/path` (and `file://rel/path`, relative to the URDF's directory);
///  - a plain path: absolute, or relative to the URDF's directory.
/// Nothing here caches or mutates global state; the environment is read only by
/// PackageRootsFromEnvironment().

#include <string>
#include <vector>

namespace graspq::kinematics {

/// One directory searched for packages, with where it came from (for error messages).
struct PackageRoot {
  std::string dir;     ///< Directory to search.
  std::string origin;  ///< "--package-path", "ROS_PACKAGE_PATH", "AMENT_PREFIX_PATH" ...
};

/// ROS_PACKAGE_PATH entries (':'-separated), then `<entry>/share` for every AMENT_PREFIX_PATH entry.
/// Empty entries are skipped. Reads the process environment (std::getenv) and nothing else.
std::vector<PackageRoot> PackageRootsFromEnvironment();

/// Where a URI was resolved to, and what was tried on the way.
struct ResolvedUri {
  std::string path;                ///< Lexically normal path of the file (it may not exist).
  std::vector<std::string> tried;  ///< Candidate package directories / files tried, in order.
};

/// Resolves `uri` (see the file comment) for a URDF in directory `urdf_dir`.
/// \param where prefix of error messages, e.g. "hand.urdf:12: link 'palm' <collision> <mesh>".
/// \throws InputError naming `where`, the URI and every place tried if the URI is malformed, the package
///         is unknown, or (check_exists) the file does not exist or is not a regular file.
ResolvedUri ResolveResourceUri(const std::string& uri, const std::string& urdf_dir,
                               const std::vector<PackageRoot>& roots, const std::string& where,
                               bool check_exists);

}  // namespace graspq::kinematics
