// package://, file:// and relative URIs of URDF resources (see resource_uri.h for the search order).
#include "graspq/kinematics/resource_uri.h"

#include <tinyxml.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <system_error>

#include "graspq/common/error.h"

namespace graspq::kinematics {
namespace {

namespace fs = std::filesystem;

constexpr int kCrawlDepth = 3;  // levels below a root searched for a package.xml naming the package

std::vector<std::string> SplitPath(const char* value) {
  std::vector<std::string> out;
  if (value == nullptr) return out;
  std::string item;
  std::istringstream in{std::string(value)};
  while (std::getline(in, item, ':')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

bool IsDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

/// The <name> of `dir`/package.xml, "" if there is none or it cannot be parsed.
std::string PackageXmlName(const fs::path& dir) {
  const fs::path xml = dir / "package.xml";
  std::error_code ec;
  if (!fs::is_regular_file(xml, ec)) return "";
  TiXmlDocument doc;
  if (!doc.LoadFile(xml.string().c_str())) return "";
  const TiXmlElement* root = doc.RootElement();
  if (root == nullptr) return "";
  const TiXmlElement* name = root->FirstChildElement("name");
  return name != nullptr && name->GetText() != nullptr ? name->GetText() : "";
}

bool IsPackage(const fs::path& dir, const std::string& pkg) {
  return IsDir(dir) && (dir.filename() == pkg || PackageXmlName(dir) == pkg);
}

/// rospack-like crawl: a directory below `dir` (at most `depth` levels) whose package.xml names `pkg`.
fs::path Crawl(const fs::path& dir, const std::string& pkg, int depth) {
  if (depth == 0) return {};
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_directory(ec) || it->path().filename().string().rfind('.', 0) == 0) continue;
    if (PackageXmlName(it->path()) == pkg) return it->path();
    // A package does not contain packages (catkin/colcon rule): do not descend into one.
    if (!PackageXmlName(it->path()).empty()) continue;
    const fs::path found = Crawl(it->path(), pkg, depth - 1);
    if (!found.empty()) return found;
  }
  return {};
}

fs::path FindInRoot(const fs::path& root, const std::string& pkg) {
  if (IsPackage(root, pkg)) return root;
  if (IsDir(root / pkg)) return root / pkg;
  return IsDir(root) ? Crawl(root, pkg, kCrawlDepth) : fs::path();
}

/// The URDF's own package: a directory that is PKG (by name or package.xml) at or above `dir`, or a
/// child PKG of one of those.
fs::path FindAboveUrdf(const fs::path& dir, const std::string& pkg) {
  for (fs::path d = dir; !d.empty(); d = d.parent_path()) {
    if (IsPackage(d, pkg)) return d;
    if (IsDir(d / pkg)) return d / pkg;
    if (d == d.root_path()) break;
  }
  return {};
}

std::string Join(const std::vector<std::string>& items) {
  std::string text;
  for (const auto& s : items) text += (text.empty() ? "" : "; ") + s;
  return text;
}

}  // namespace

std::vector<PackageRoot> PackageRootsFromEnvironment() {
  std::vector<PackageRoot> roots;
  for (const std::string& d : SplitPath(std::getenv("ROS_PACKAGE_PATH"))) roots.push_back({d, "ROS_PACKAGE_PATH"});
  for (const std::string& d : SplitPath(std::getenv("AMENT_PREFIX_PATH"))) {
    roots.push_back({(fs::path(d) / "share").string(), "AMENT_PREFIX_PATH"});
  }
  return roots;
}

ResolvedUri ResolveResourceUri(const std::string& uri, const std::string& urdf_dir,
                               const std::vector<PackageRoot>& roots, const std::string& where,
                               bool check_exists) {
  const fs::path dir = fs::absolute(fs::path(urdf_dir));
  const std::string pkg_prefix = "package://", file_prefix = "file://";
  ResolvedUri r;
  fs::path resolved;
  GRASPQ_THROW_UNLESS(!uri.empty(), where, ": empty filename");
  if (uri.rfind(pkg_prefix, 0) == 0) {
    const std::string rest = uri.substr(pkg_prefix.size());
    const std::size_t slash = rest.find('/');
    GRASPQ_THROW_UNLESS(slash != std::string::npos && slash > 0 && slash + 1 < rest.size(), where,
                        ": malformed package URI '", uri, "' (expected package://PACKAGE/path/to/file)");
    const std::string pkg = rest.substr(0, slash), sub = rest.substr(slash + 1);
    fs::path package_dir;
    for (const PackageRoot& root : roots) {
      r.tried.push_back(root.origin + " " + root.dir);
      package_dir = FindInRoot(root.dir, pkg);
      if (!package_dir.empty()) break;
    }
    if (package_dir.empty()) {
      r.tried.push_back("the URDF's own package at or above " + dir.string());
      package_dir = FindAboveUrdf(dir, pkg);
    }
    GRASPQ_THROW_UNLESS(!package_dir.empty(), where, ": unknown package '", pkg, "' in '", uri,
                        "' (searched: ", Join(r.tried),
                        "; add its parent directory with --package-path DIR or ROS_PACKAGE_PATH)");
    resolved = package_dir / sub;
  } else if (uri.rfind(file_prefix, 0) == 0) {
    const fs::path p = uri.substr(file_prefix.size());
    GRASPQ_THROW_UNLESS(!p.empty(), where, ": malformed file URI '", uri, "'");
    resolved = p.is_absolute() ? p : dir / p;
  } else {
    GRASPQ_THROW_UNLESS(uri.find("://") == std::string::npos, where, ": unsupported URI scheme in '", uri,
                        "' (package://, file:// or a path)");
    resolved = fs::path(uri).is_absolute() ? fs::path(uri) : dir / uri;
  }
  r.path = resolved.lexically_normal().string();
  if (check_exists) {
    std::error_code ec;
    GRASPQ_THROW_UNLESS(fs::is_regular_file(r.path, ec), where, ": file '", uri, "' not found (resolved to ",
                        r.path, r.tried.empty() ? "" : "; package searched in: " + Join(r.tried), ")");
  }
  return r;
}

}  // namespace graspq::kinematics
