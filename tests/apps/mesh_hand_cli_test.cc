// The bundled mesh hand (a ROS-like package with package:// STL and COLLADA links, a <transmission> and a
// mimic joint) end to end: hand init -> hand info -> plan; URI options; errors naming file, element, URI.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "scratch_dir.h"

namespace graspq {
namespace {

namespace fs = std::filesystem;
using graspq::testing::RunCli;
using json = nlohmann::json;

const std::string kPackage = std::string(GRASPQ_DATA_DIR) + "/hands/graspq_gripper_2f_description";
const std::string kUrdf = kPackage + "/urdf/gripper_2f.urdf";
const std::string kCylinder = std::string(GRASPQ_DATA_DIR) + "/objects/cylinder_r30mm_h100mm.obj";
const std::string kBox = std::string(GRASPQ_DATA_DIR) + "/objects/box_60x40x80mm.obj";

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(MeshHandCli, InfoResolvesPackageUrisAndReadsStlAndDae) {
  const auto r = RunCli("hand info '" + kUrdf + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["hand"], "gripper_2f");
  EXPECT_TRUE(doc["validation"]["ok"].get<bool>()) << doc["validation"].dump(2);
  std::map<std::string, json> links;
  for (const json& l : doc["links"]) links[l["name"]] = l;
  ASSERT_EQ(links["palm"]["collisions"].size(), 2u);  // the STL body and the flange cylinder
  EXPECT_EQ(links["palm"]["collisions"][0]["type"], "mesh");
  EXPECT_EQ(links["palm"]["collisions"][0]["uri"], "package://graspq_gripper_2f_description/meshes/collision/palm.stl");
  EXPECT_EQ(links["palm"]["collisions"][0]["file"],
            fs::path(kPackage + "/meshes/collision/palm.stl").lexically_normal().string());
  EXPECT_EQ(links["palm"]["collisions"][0]["scale"], json({0.001, 0.001, 0.001}));
  EXPECT_EQ(links["palm"]["collisions"][1]["type"], "cylinder");
  EXPECT_EQ(links["left_distal"]["collisions"][0]["uri"], "package://graspq_gripper_2f_description/meshes/collision/distal.dae");
  EXPECT_EQ(links["left_distal"]["visuals"].size(), 1u);
}

TEST(MeshHandCli, PlanFindsForceClosureWithTheBundledSidecar) {
  const auto r = RunCli("plan --hand '" + kUrdf + "' --object '" + kCylinder + "' --samples 200 --grasps 1 --tcp 'palm:0,0,0.1'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["status"], "success") << r.out.substr(0, 3000);
  ASSERT_FALSE(doc["grasps"].empty());
  EXPECT_TRUE(doc["grasps"][0]["force_closure"].get<bool>());
  // The palm is a mesh: the hand's reach (fingers beyond the palm top along the approach) is 90 mm.
  EXPECT_NEAR(doc["summary"]["hand_reach_m"].get<double>(), 0.09, 1e-6);
  // Contacts on mesh links.
  bool mesh_contact = false;
  for (const json& c : doc["grasps"][0]["hand_contacts"]) {
    const std::string link = c["link"];
    mesh_contact = mesh_contact || link.find("proximal") != std::string::npos || link.find("distal") != std::string::npos;
  }
  EXPECT_TRUE(mesh_contact);
  // Tool frame: the palm moved 0.1 m along its z; both quaternion orders of the same rotation.
  const json& g = doc["grasps"][0];
  const json& w = g["wrist_pose"];
  const json& t = g["tcp_pose"];
  EXPECT_EQ(w["quaternion_wxyz"][0], w["quaternion_xyzw"][3]);
  EXPECT_EQ(w["quaternion_wxyz"][1], w["quaternion_xyzw"][0]);
  EXPECT_EQ(t["quaternion_wxyz"], w["quaternion_wxyz"]);
  for (int k = 0; k < 3; ++k) {
    const double expected = w["position"][k].get<double>() + 0.1 * w["matrix"][k][2].get<double>();
    EXPECT_NEAR(t["position"][k].get<double>(), expected, 1e-12);
  }
  EXPECT_TRUE(Contains(doc["conventions"]["quaternion"].get<std::string>(), "quaternion_xyzw = [x, y, z, w]"));
  EXPECT_EQ(doc["conventions"]["tool_frame"]["link"], "palm");
}

TEST(MeshHandCli, InitThenInfoThenPlanFindsForceClosure) {
  const std::string dir = test_support::ScratchDir() + "init/";
  fs::create_directories(dir);
  const std::string sidecar = dir + "gripper_2f.actuation.yaml";
  const auto init = RunCli("hand init '" + kUrdf + "' --out '" + sidecar + "'");
  ASSERT_EQ(init.exit_code, 0) << init.err;
  const json summary = json::parse(init.out);
  EXPECT_EQ(summary["fingers"], json({"left_proximal", "right_proximal"}));
  // The <transmission> gives gripper_motor (left proximal, and the right one through the mimic); the
  // distal joints have no transmission and get their own actuators.
  EXPECT_EQ(summary["actuators"], json({"gripper_motor", "left_distal_joint", "right_distal_joint"}));
  EXPECT_TRUE(summary["unresolved"].empty()) << summary.dump(2);
  const std::string yaml = Slurp(sidecar);
  EXPECT_TRUE(Contains(yaml, "# guess:")) << yaml;
  EXPECT_TRUE(Contains(yaml, "right_proximal_joint = 1 * left_proximal_joint + 0")) << yaml;
  EXPECT_TRUE(Contains(yaml, "palm: {link: \"palm\", approach: [0, 0, 1]}")) << yaml;
  EXPECT_TRUE(Contains(yaml, "tip_point: [0, 0, 0.04]")) << yaml;  // the far end of the DAE distal box
  // Without --out the same sidecar goes to stdout.
  const auto to_stdout = RunCli("hand init '" + kUrdf + "'");
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  EXPECT_EQ(to_stdout.out, yaml);

  const auto info = RunCli("hand info '" + kUrdf + "' --sidecar '" + sidecar + "'");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const json hand = json::parse(info.out);
  EXPECT_EQ(hand["conventions"]["palm_link"], "palm");
  std::map<std::string, int> signs;
  for (const json& a : hand["actuators"]) signs[a["name"]] = a["closing_sign"].get<int>();
  EXPECT_EQ(signs["gripper_motor"], 1);
  EXPECT_EQ(signs["left_distal_joint"], 1);
  EXPECT_EQ(signs["right_distal_joint"], 1);
  EXPECT_EQ(hand["open_posture"]["left_proximal_joint"], -0.3);
  EXPECT_EQ(hand["open_posture"]["left_distal_joint"], -0.2);  // the lower limit is nearer than 0.3 rad

  const auto plan = RunCli("plan --hand '" + kUrdf + "' --sidecar '" + sidecar + "' --object '" + kBox +
                           "' --samples 300 --grasps 1");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const json p = json::parse(plan.out);
  EXPECT_EQ(p["status"], "success") << plan.out.substr(0, 3000);
  ASSERT_FALSE(p["grasps"].empty());
  EXPECT_TRUE(p["grasps"][0]["force_closure"].get<bool>());
}

TEST(MeshHandCli, InfoListsWhatInitCouldNotGuess) {
  const std::string dir = test_support::ScratchDir() + "todo/";
  // A one-link finger whose tip coincides with the palm origin: the approach cannot be guessed.
  Write(dir + "h.urdf", R"(<robot name="flat">
  <link name="palm"><collision><geometry><box size="0.1 0.1 0.01"/></geometry></collision></link>
  <link name="a"/>
  <joint name="ja" type="revolute"><parent link="palm"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
)");
  const auto init = RunCli("hand init '" + dir + "h.urdf' --out '" + dir + "h.actuation.yaml'");
  ASSERT_EQ(init.exit_code, 0) << init.err;
  EXPECT_FALSE(json::parse(init.out)["unresolved"].empty());
  const auto info = RunCli("hand info '" + dir + "h.urdf'");
  ASSERT_EQ(info.exit_code, 0) << info.err;
  const json doc = json::parse(info.out);
  EXPECT_FALSE(doc["validation"]["ok"].get<bool>());
  bool todo = false;
  for (const json& i : doc["validation"]["issues"]) {
    todo = todo || Contains(i["message"].get<std::string>(), "TODO(hand init): palm.approach");
  }
  EXPECT_TRUE(todo) << doc["validation"].dump(2);
}

TEST(MeshHandCli, PackagePathOptionAndEnvironment) {
  // A copy of the package elsewhere, and a URDF outside it: only --package-path / ROS_PACKAGE_PATH find it.
  const std::string dir = test_support::ScratchDir() + "pkgpath/";
  fs::remove_all(dir);
  fs::create_directories(dir + "ws/src");
  fs::copy(kPackage, dir + "ws/src/hand_checkout", fs::copy_options::recursive);  // dir name != package name
  fs::copy_file(kUrdf, dir + "gripper_2f.urdf");
  const std::string urdf = "'" + dir + "gripper_2f.urdf'";
  auto r = RunCli("hand info " + urdf);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "unknown package 'graspq_gripper_2f_description'")) << r.err;
  EXPECT_TRUE(Contains(r.err, "gripper_2f.urdf:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "link 'palm' <collision #1> <mesh>")) << r.err;
  r = RunCli("hand info " + urdf + " --package-path '" + dir + "ws'");
  EXPECT_EQ(r.exit_code, 0) << r.err;  // found by its package.xml below ws/src
  r = RunCli("hand info " + urdf + " --package-path /nonexistent_dir");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--package-path: '/nonexistent_dir' is not a directory")) << r.err;
  // Repeatable; the first directory is an empty one of this test's own (a shared one such as /tmp can hold
  // another test's broken copy of the package at the same moment under ctest -j).
  fs::create_directories(dir + "empty");
  r = graspq::testing::RunCli("hand info " + urdf + " --package-path '" + dir + "empty' --package-path '" + dir + "ws'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  // The environment: RunCli runs through /bin/sh, so an assignment prefix sets it for the child only.
  const std::string env = "ROS_PACKAGE_PATH='" + dir + "ws/src' ";
  const std::string cmd = env + "'" + GRASPQ_CLI + "' hand info " + urdf + " >/dev/null 2>&1";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST(MeshHandCli, BrokenMeshesAndTransmissionsAreErrorsNamingFileElementAndUri) {
  const std::string dir = test_support::ScratchDir() + "broken/";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy(kPackage, dir + "graspq_gripper_2f_description", fs::copy_options::recursive);
  const std::string pkg = dir + "graspq_gripper_2f_description/";
  const std::string urdf = pkg + "urdf/gripper_2f.urdf";
  // An unreadable DAE: hand info, hand init and plan all name the URDF element and the URI.
  Write(pkg + "meshes/collision/distal.dae", "<COLLADA><library_geometries>");
  for (const std::string& cmd : {"hand info '" + urdf + "'", "hand init '" + urdf + "'",
                                 "plan --hand '" + urdf + "' --object '" + kCylinder + "' --samples 8"}) {
    const auto r = RunCli(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd;
    EXPECT_TRUE(Contains(r.err, "gripper_2f.urdf:")) << cmd << ": " << r.err;
    EXPECT_TRUE(Contains(r.err, "link 'left_distal' <collision>")) << cmd << ": " << r.err;
    EXPECT_TRUE(Contains(r.err, "package://graspq_gripper_2f_description/meshes/collision/distal.dae")) << r.err;
    EXPECT_TRUE(r.out.empty()) << cmd;
  }
  // A missing mesh.
  fs::remove(pkg + "meshes/collision/distal.dae");
  auto r = RunCli("hand info '" + urdf + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "distal.dae' not found")) << r.err;
  EXPECT_TRUE(Contains(r.err, pkg + "meshes/collision/distal.dae")) << r.err;
  fs::copy_file(kPackage + "/meshes/collision/distal.dae", pkg + "meshes/collision/distal.dae");
  // An unsupported transmission type.
  std::string text = Slurp(urdf);
  const std::string simple = "transmission_interface/SimpleTransmission";
  text.replace(text.find(simple), simple.size(), "transmission_interface/FourBarLinkageTransmission");
  Write(pkg + "urdf/four_bar.urdf", text);
  r = RunCli("hand init '" + pkg + "urdf/four_bar.urdf'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "four_bar.urdf:")) << r.err;
  EXPECT_TRUE(Contains(r.err, "<transmission name='gripper_transmission'>")) << r.err;
  EXPECT_TRUE(Contains(r.err, "unsupported transmission type 'transmission_interface/FourBarLinkageTransmission'"))
      << r.err;
  // A palm that is not a link; a zero approach.
  r = RunCli("hand init '" + urdf + "' --palm wrist");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "gripper_2f.urdf: --palm 'wrist' is not a <link> of the URDF (links: palm,")) << r.err;
  r = RunCli("hand init '" + urdf + "' --approach 0,0,0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--approach")) << r.err;
  r = RunCli("hand init '" + urdf + "' --approach 1,2");
  EXPECT_EQ(r.exit_code, 2);
  // An unknown --tcp link.
  r = RunCli("plan --hand '" + kUrdf + "' --object '" + kCylinder + "' --samples 8 --tcp tool0");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(Contains(r.err, "--tcp 'tool0': 'tool0' is not a link of hand gripper_2f")) << r.err;
  r = RunCli("plan --hand '" + kUrdf + "' --object '" + kCylinder + "' --samples 8 --tcp palm:1,x,2");
  EXPECT_EQ(r.exit_code, 2);
}

}  // namespace
}  // namespace graspq
