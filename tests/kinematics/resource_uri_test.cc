// package://, file:// and relative URIs (resource_uri.h): every place of the search order, errors.
#include "graspq/kinematics/resource_uri.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <optional>

#include "graspq/common/error.h"
#include "test_util.h"

namespace graspq::kinematics {
namespace {

using testing::FreshDir;
using testing::WriteFile;
namespace fs = std::filesystem;

std::string Norm(const fs::path& p) { return p.lexically_normal().string(); }

std::string Package(const fs::path& dir, const std::string& name) {
  return WriteFile(dir / "package.xml", "<?xml version=\"1.0\"?>\n<package format=\"3\"><name>" + name +
                                            "</name><version>1.0.0</version></package>\n");
}

// Expects ResolveResourceUri to throw an InputError containing every fragment.
void ExpectUriError(const std::string& uri, const std::string& dir, const std::vector<PackageRoot>& roots,
                    const std::vector<std::string>& fragments, bool check = true) {
  try {
    ResolveResourceUri(uri, dir, roots, "hand.urdf:7: link 'palm' <collision> <mesh>", check);
    ADD_FAILURE() << "no error for " << uri;
  } catch (const InputError& e) {
    for (const auto& f : fragments) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << "'" << f << "' not in: " << e.what();
    }
  }
}

TEST(ResolveResourceUri, PackageInAnExplicitRootAsChildDirectory) {
  const auto dir = FreshDir("uri_child");
  const std::string mesh = WriteFile(dir / "ws" / "my_hand" / "meshes" / "a.stl", "solid a\nendsolid a\n");
  const ResolvedUri r =
      ResolveResourceUri("package://my_hand/meshes/a.stl", (dir / "elsewhere").string(),
                         {{(dir / "ws").string(), "--package-path"}}, "x", true);
  EXPECT_EQ(r.path, Norm(mesh));
  ASSERT_EQ(r.tried.size(), 1u);
  EXPECT_NE(r.tried[0].find("--package-path"), std::string::npos);
}

TEST(ResolveResourceUri, PackageNamedByPackageXmlWhateverItsDirectory) {
  const auto dir = FreshDir("uri_xml");
  // The root is the package itself (a ROS_PACKAGE_PATH entry may be a package) ...
  Package(dir / "checkout", "robot_hand_description");
  const std::string mesh = WriteFile(dir / "checkout" / "m.dae", "x");
  EXPECT_EQ(ResolveResourceUri("package://robot_hand_description/m.dae", "/", {{(dir / "checkout").string(), "R"}},
                               "x", true)
                .path,
            Norm(mesh));
  // ... or lies up to three levels below it (rospack's crawl), in a directory of another name.
  Package(dir / "ws" / "src" / "group" / "hand_git", "deep_hand");
  const std::string deep = WriteFile(dir / "ws" / "src" / "group" / "hand_git" / "meshes" / "b.stl", "x");
  EXPECT_EQ(ResolveResourceUri("package://deep_hand/meshes/b.stl", "/", {{(dir / "ws").string(), "R"}}, "x", true).path,
            Norm(deep));
}

TEST(ResolveResourceUri, ExplicitRootsComeBeforeTheUrdfsOwnPackage) {
  const auto dir = FreshDir("uri_order");
  // The URDF sits in .../own/hand_pkg/urdf; another copy of hand_pkg is in the explicit root.
  const fs::path urdf_dir = dir / "own" / "hand_pkg" / "urdf";
  WriteFile(urdf_dir / "h.urdf", "<robot/>");
  const std::string own = WriteFile(dir / "own" / "hand_pkg" / "m.stl", "x");
  const std::string other = WriteFile(dir / "other" / "hand_pkg" / "m.stl", "x");
  EXPECT_EQ(ResolveResourceUri("package://hand_pkg/m.stl", urdf_dir.string(), {}, "x", true).path, Norm(own));
  EXPECT_EQ(ResolveResourceUri("package://hand_pkg/m.stl", urdf_dir.string(), {{(dir / "other").string(), "R"}}, "x",
                               true)
                .path,
            Norm(other));
  // A root that does not hold the package is passed over.
  EXPECT_EQ(ResolveResourceUri("package://hand_pkg/m.stl", urdf_dir.string(), {{(dir / "nothing").string(), "R"}},
                               "x", true)
                .path,
            Norm(own));
}

TEST(ResolveResourceUri, FileAndRelativeUris) {
  const auto dir = FreshDir("uri_file");
  const std::string mesh = WriteFile(dir / "meshes" / "c.stl", "x");
  EXPECT_EQ(ResolveResourceUri("file://" + mesh, "/", {}, "x", true).path, Norm(mesh));
  EXPECT_EQ(ResolveResourceUri("file://meshes/c.stl", dir.string(), {}, "x", true).path, Norm(mesh));
  EXPECT_EQ(ResolveResourceUri("meshes/c.stl", dir.string(), {}, "x", true).path, Norm(mesh));
  EXPECT_EQ(ResolveResourceUri("./meshes/../meshes/c.stl", dir.string(), {}, "x", true).path, Norm(mesh));
  EXPECT_EQ(ResolveResourceUri(mesh, "/nowhere", {}, "x", true).path, Norm(mesh));
  // Not checked: resolved even if absent.
  EXPECT_EQ(ResolveResourceUri("gone.stl", dir.string(), {}, "x", false).path, Norm(dir / "gone.stl"));
}

TEST(ResolveResourceUri, ErrorsNameTheElementTheUriAndEveryPlaceTried) {
  const auto dir = FreshDir("uri_errors");
  ExpectUriError("package://nopkg/m.stl", dir.string(), {{"/opt/ws", "ROS_PACKAGE_PATH"}},
                 {"hand.urdf:7: link 'palm' <collision> <mesh>", "unknown package 'nopkg'", "package://nopkg/m.stl",
                  "ROS_PACKAGE_PATH /opt/ws", "the URDF's own package at or above " + dir.string(),
                  "--package-path"});
  ExpectUriError("package://pkg_without_path", dir.string(), {}, {"malformed package URI", "package://pkg_without_path"});
  ExpectUriError("package:///m.stl", dir.string(), {}, {"malformed package URI"});
  ExpectUriError("http://example.org/m.stl", dir.string(), {}, {"unsupported URI scheme", "http://example.org/m.stl"});
  ExpectUriError("file://", dir.string(), {}, {"malformed file URI"});
  ExpectUriError("", dir.string(), {}, {"empty filename"});
  ExpectUriError("meshes/absent.stl", dir.string(), {},
                 {"hand.urdf:7", "'meshes/absent.stl' not found", Norm(dir / "meshes" / "absent.stl")});
  // A package that exists but lacks the file: the resolved path and the search are both named.
  WriteFile(dir / "ws" / "p" / "x.stl", "x");
  ExpectUriError("package://p/y.stl", "/", {{(dir / "ws").string(), "--package-path"}},
                 {"'package://p/y.stl' not found", Norm(dir / "ws" / "p" / "y.stl"), "--package-path"});
}

// Sets an environment variable for the scope of the object (the test binary runs one test per process).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) {
      ::setenv(name, value, 1);
    } else {
      ::unsetenv(name);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

TEST(PackageRootsFromEnvironment, RosPackagePathThenAmentShare) {
  const ScopedEnv ros("ROS_PACKAGE_PATH", "/a/src::/b");
  const ScopedEnv ament("AMENT_PREFIX_PATH", "/opt/ros/humble:/ws/install/hand");
  const std::vector<PackageRoot> roots = PackageRootsFromEnvironment();
  ASSERT_EQ(roots.size(), 4u);
  EXPECT_EQ(roots[0].dir, "/a/src");
  EXPECT_EQ(roots[1].dir, "/b");
  EXPECT_EQ(roots[0].origin, "ROS_PACKAGE_PATH");
  EXPECT_EQ(roots[2].dir, "/opt/ros/humble/share");
  EXPECT_EQ(roots[3].dir, "/ws/install/hand/share");
  EXPECT_EQ(roots[3].origin, "AMENT_PREFIX_PATH");
  const ScopedEnv no_ros("ROS_PACKAGE_PATH", nullptr);
  const ScopedEnv no_ament("AMENT_PREFIX_PATH", nullptr);
  EXPECT_TRUE(PackageRootsFromEnvironment().empty());
}

TEST(PackageRootsFromEnvironment, AmentInstallSpaceResolvesThroughLoadHand) {
  const auto dir = FreshDir("uri_ament");
  const std::string mesh = WriteFile(dir / "install" / "share" / "ament_hand" / "meshes" / "l.stl", "solid l\nendsolid l\n");
  const std::string urdf = WriteFile(dir / "elsewhere" / "h.urdf", R"(<robot name="h">
  <link name="palm"><collision><geometry><mesh filename="package://ament_hand/meshes/l.stl"/></geometry></collision></link>
</robot>
)");
  const ScopedEnv ros("ROS_PACKAGE_PATH", nullptr);
  {
    const ScopedEnv ament("AMENT_PREFIX_PATH", (dir / "install").string().c_str());
    const HandModel m = LoadHand(urdf);
    EXPECT_EQ(m.links[0].collisions.at(0).mesh_file, Norm(mesh));
    EXPECT_EQ(m.links[0].collisions.at(0).mesh_uri, "package://ament_hand/meshes/l.stl");
    // Without the environment the package is unknown.
    LoadOptions no_env;
    no_env.use_ros_environment = false;
    EXPECT_THROW(LoadHand(urdf, no_env), InputError);
  }
  LoadOptions explicit_root;
  explicit_root.package_path = {(dir / "install" / "share").string()};
  EXPECT_EQ(LoadHand(urdf, explicit_root).links[0].collisions.at(0).mesh_file, Norm(mesh));
}

}  // namespace
}  // namespace graspq::kinematics
