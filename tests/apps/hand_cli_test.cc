// End-to-end tests of `graspq hand info` and `graspq hand fk`.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq::testing {
namespace {

std::string Hand(const std::string& name) {
  return std::string("'") + GRASPQ_DATA_DIR + "/hands/" + name + "/" + name + ".urdf'";
}

std::filesystem::path TempDir(const std::string& tag) {
  const auto dir = std::filesystem::path(::testing::TempDir()) /
                   ("graspq_hand_cli_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void Write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

TEST(HandCli, InfoJsonListsJointsActuatorsSynergiesAndValidation) {
  const CliResult r = RunCli("hand info " + Hand("anthropomorphic20"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["hand"], "anthropomorphic20");
  EXPECT_EQ(j["nq"], 20);
  EXPECT_EQ(j["coordinates"][0], "thumb_j1");
  EXPECT_EQ(j["coordinates"][19], "little_j4");
  EXPECT_EQ(j["actuators"].size(), 20u);
  EXPECT_EQ(j["synergies"][0]["name"], "pca");
  EXPECT_EQ(j["synergies"][0]["columns"], 15);
  EXPECT_EQ(j["postures"].size(), 24u);
  EXPECT_TRUE(j["validation"]["ok"].get<bool>());
  EXPECT_EQ(j["conventions"]["units"]["length"], "m");
  EXPECT_EQ(j["conventions"]["approach_H"], nlohmann::json({0.0, 0.0, -1.0}));
}

TEST(HandCli, InfoShowsMimicJointsAndTable) {
  const CliResult r = RunCli("hand info " + Hand("parallel_jaw"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool found = false;
  for (const auto& jt : j["joints"]) {
    if (jt["name"] == "right_jaw_joint") {
      found = true;
      EXPECT_EQ(jt["mimic"]["joint"], "left_jaw_joint");
      EXPECT_EQ(jt["mimic"]["multiplier"], 1.0);
    }
  }
  EXPECT_TRUE(found);
  const CliResult t = RunCli("hand info " + Hand("softhand_like") + " --format table");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("synergy"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("[warning] joint middle_j1"), std::string::npos) << t.out;
}

TEST(HandCli, FkPrintsLinkPosesFingertipsAndPointJacobians) {
  // Index fingertip at q = 0 is (-0.024, 0.155, 0) (paradigmatic-hand.md).
  std::string zeros = "0";
  for (int i = 1; i < 20; ++i) zeros += ",0";
  const CliResult r = RunCli("hand fk " + Hand("anthropomorphic20") + " --q " + zeros +
                             " --points index_link4:0.015,0,0 --points thumb_tip:0,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["fingertips"].size(), 5u);
  EXPECT_EQ(j["fingertips"][1]["finger"], "index");
  const auto& p = j["fingertips"][1]["position"];
  EXPECT_NEAR(p[0].get<double>(), -0.024, 1e-15);
  EXPECT_NEAR(p[1].get<double>(), 0.155, 1e-15);
  ASSERT_EQ(j["points"].size(), 2u);
  EXPECT_NEAR(j["points"][0]["p_W"][1].get<double>(), 0.155, 1e-15);
  ASSERT_EQ(j["points"][0]["jacobian"].size(), 3u);
  ASSERT_EQ(j["points"][0]["jacobian"][0].size(), 20u);
  // d tip / d index_j1 (ab/adduction about +z): z × (p - o) = z × (0, 0.082, 0) = (-0.082, 0, 0).
  EXPECT_NEAR(j["points"][0]["jacobian"][0][4].get<double>(), -0.082, 1e-15);
  EXPECT_EQ(j["actuator_point_incidence"].size(), 20u);
  // Fully actuated: the two points are moved by different joint sets, so they are two groups (A = I).
  EXPECT_EQ(j["actuation_matrix"], nlohmann::json::parse("[[1.0, 0.0], [0.0, 1.0]]"));
  ASSERT_EQ(j["actuation_groups"].size(), 2u);
  EXPECT_EQ(j["actuation_groups"][0].size(), 4u);  // index j1..j4 move index_link4
  EXPECT_TRUE(j["within_limits"].get<bool>());
  // Every link pose gives both quaternion orders: x-y-z-w (ROS) is w-x-y-z reordered.
  for (const auto& link : j["links"]) {
    const auto& wxyz = link["quaternion_wxyz"];
    const auto& xyzw = link["quaternion_xyzw"];
    ASSERT_EQ(xyzw.size(), 4u) << link["name"];
    for (int k = 0; k < 4; ++k) EXPECT_EQ(xyzw[k], wxyz[(k + 1) % 4]) << link["name"];
  }
}

TEST(HandCli, FkWithSynergyAndPose) {
  const CliResult r = RunCli("hand fk " + Hand("softhand_like") + " --synergy 0.5 --pose 0,0,1,0,0,0 --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["input"]["synergy_basis"], "soft_synergy");
  EXPECT_NEAR(j["links"][0]["position"][2].get<double>(), 1.0, 1e-15);
  const CliResult t = RunCli("hand fk " + Hand("barrett_like") + " --q 0.5,0.1,0.5,0.1,0.5,0.1,0.3 --format table");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("finger_3"), std::string::npos);
}

TEST(HandCli, BadInputExitsTwoNamingTheElement) {
  struct Case {
    std::string args;
    std::vector<std::string> fragments;
  };
  const auto dir = TempDir("bad");
  Write(dir / "broken.urdf", "<robot name=\"x\">\n<link name=\"a\">\n</robot>\n");
  Write(dir / "mesh.urdf", "<robot name=\"m\"><link name=\"palm\"><collision><geometry><mesh filename=\"nope.stl\"/>"
                           "</geometry></collision></link></robot>\n");
  Write(dir / "cycle.urdf", R"(<robot name="c"><link name="palm"/><link name="a"/><link name="b"/>
<joint name="ja" type="revolute"><parent link="palm"/><child link="a"/><limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="jb"/></joint>
<joint name="jb" type="revolute"><parent link="palm"/><child link="b"/><limit lower="0" upper="1" effort="1" velocity="1"/><mimic joint="ja"/></joint>
</robot>
)");
  const std::string good = std::string(GRASPQ_DATA_DIR) + "/hands/parallel_jaw/parallel_jaw.urdf";
  std::filesystem::copy_file(good, dir / "jaw.urdf");
  Write(dir / "jaw.actuation.yaml", "actuators:\n  - name: a\n    ratios: {thumb_j1: 1}\n");
  const std::string d = "'" + dir.string() + "/";
  const std::vector<Case> cases{
      {"hand info " + d + "broken.urdf'", {"broken.urdf:", "malformed XML"}},
      {"hand info " + d + "mesh.urdf'", {"mesh.urdf", "link 'palm'", "nope.stl"}},
      {"hand info " + d + "cycle.urdf'", {"cycle.urdf", "mimic cycle"}},
      {"hand info " + d + "jaw.urdf'", {"jaw.actuation.yaml:3:", "unknown joint 'thumb_j1'"}},
      {"hand info " + d + "absent.urdf'", {"absent.urdf", "not found"}},
      {"hand fk " + Hand("parallel_jaw") + " --q 0.1,0.2", {"--q", "nq = 1", "got 2"}},
      {"hand fk " + Hand("parallel_jaw") + " --q abc", {"--q: entry 0 'abc'"}},
      {"hand fk " + Hand("parallel_jaw"), {"exactly one of --q or --synergy"}},
      {"hand fk " + Hand("parallel_jaw") + " --synergy 1", {"--synergy", "no synergy basis"}},
      {"hand fk " + Hand("parallel_jaw") + " --q 0 --points nolink:0,0,0", {"unknown link 'nolink'"}},
      {"hand fk " + Hand("parallel_jaw") + " --q 0 --points left_jaw:0,0", {"--points[0]", "3 coordinates"}},
      {"hand fk " + Hand("anthropomorphic20") + " --synergy 1,2 --basis santello", {"unknown synergy basis 'santello'"}},
      {"hand fk " + Hand("parallel_jaw") + " --q 0 --pose 1,2", {"--pose", "got 2"}},
  };
  for (const Case& c : cases) {
    const CliResult r = RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
    for (const auto& f : c.fragments) EXPECT_NE(r.err.find(f), std::string::npos) << c.args << "\n" << r.err;
  }
}

TEST(HandCli, OutWritesTheFile) {
  const auto dir = TempDir("out");
  const std::string out = (dir / "info.json").string();
  const CliResult r = RunCli("hand info " + Hand("barrett_like") + " --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["nq"], 7);
}

}  // namespace
}  // namespace graspq::testing
