// End-to-end runs of `graspq object info`.
#include <gtest/gtest.h>

#include "scratch_dir.h"

#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq::testing {
namespace {

std::string Data(const std::string& f) { return std::string("'") + GRASPQ_DATA_DIR + "/objects/" + f + "'"; }

TEST(ObjectCli, InfoPrintsJsonWithMassPropertiesAndReport) {
  const CliResult r = RunCli("object info " + Data("box_60x40x80mm.obj") + " --density 500");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["triangles"], 12);
  EXPECT_NEAR(j["volume"].get<double>(), 0.06 * 0.04 * 0.08, 1e-12);
  EXPECT_NEAR(j["mass"].get<double>(), 500 * 0.06 * 0.04 * 0.08, 1e-12);
  EXPECT_NEAR(j["inertia"][0][0].get<double>(), j["mass"].get<double>() * (0.04 * 0.04 + 0.08 * 0.08) / 12, 1e-12);
  EXPECT_NEAR(j["torque_radius"].get<double>(), 0.5 * std::sqrt(0.06 * 0.06 + 0.04 * 0.04 + 0.08 * 0.08), 1e-12);
  EXPECT_NEAR(j["bounding_box"]["max"][2].get<double>(), 0.04, 1e-12);
  EXPECT_TRUE(j["report"]["closed"].get<bool>());
  EXPECT_TRUE(j["report"]["outward"].get<bool>());
  EXPECT_TRUE(j["report"]["repairs"].empty());
  EXPECT_EQ(j["conventions"]["scale"], 1.0);
  EXPECT_EQ(j["conventions"]["mass_from"], "density");
}

TEST(ObjectCli, ScaleAndMassOptions) {
  const CliResult r = RunCli("object info " + Data("box_60x40x80mm_in_mm.stl") + " --scale 0.001 --mass 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["volume"].get<double>(), 0.06 * 0.04 * 0.08, 1e-12);
  EXPECT_DOUBLE_EQ(j["mass"].get<double>(), 2.0);
  EXPECT_EQ(j["conventions"]["mass_from"], "mass");
}

TEST(ObjectCli, RepairsAreReported) {
  const std::string path = test_support::ScratchDir() + "graspq_cli_flipped.off";
  std::ofstream(path) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const CliResult r = RunCli("object info '" + path + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["report"]["repairs"].size(), 1u);
  EXPECT_EQ(j["report"]["repairs"][0]["kind"], "reoriented_faces");
  EXPECT_NEAR(j["volume"].get<double>(), 1.0 / 6.0, 1e-15);
  const CliResult strict = RunCli("object info '" + path + "' --no-repair");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_NE(strict.err.find("repair is off"), std::string::npos) << strict.err;
  std::remove(path.c_str());
}

TEST(ObjectCli, TableFormatAndOutFile) {
  const CliResult t = RunCli("object info " + Data("mug.obj") + " --format table");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("torque radius rho"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("outward oriented   yes"), std::string::npos) << t.out;
  const std::string out = test_support::ScratchDir() + "graspq_cli_info.json";
  const CliResult f = RunCli("object info " + Data("sphere_r40mm.obj") + " --out '" + out + "'");
  ASSERT_EQ(f.exit_code, 0) << f.err;
  EXPECT_TRUE(f.out.empty());
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_NEAR(j["torque_radius"].get<double>(), 0.04, 1e-9);
  std::remove(out.c_str());
}

TEST(ObjectCli, BadInputExitsTwoWithAClearMessage) {
  struct Case {
    std::string args, expect;
  };
  const std::string nan_file = test_support::ScratchDir() + "graspq_cli_nan.obj";
  std::ofstream(nan_file) << "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n";
  const std::string empty_file = test_support::ScratchDir() + "graspq_cli_empty.stl";
  std::ofstream(empty_file) << "";
  const std::string broken = test_support::ScratchDir() + "graspq_cli_broken.off";
  std::ofstream(broken) << "OFF\n8 12 0\n0 0 0\n1 0 0\n";
  for (const Case& c : {Case{"object info /nonexistent/x.obj", "does not exist"},
                        Case{"object info /etc/hostname", "unknown extension"},
                        Case{"object info '" + nan_file + "'", "cannot be read"},
                        Case{"object info '" + empty_file + "'", "file is empty"},
                        Case{"object info '" + broken + "'", "truncated or corrupt"},
                        Case{"object info /usr/share/assimp/models/invalid/OutOfMemory.off", "OutOfMemory.off"},
                        Case{"object info /usr/share/assimp/models/STL/triangle.stl --repair topology", "open surface"},
                        Case{"object info /usr/share/assimp/models/STL/triangle.stl --repair fix", "--repair"},
                        Case{"object info " + Data("box_60x40x80mm.obj") + " --scale -2", "scale -2"},
                        Case{"object info " + Data("box_60x40x80mm.obj") + " --density 0", "density 0"},
                        Case{"object info", "mesh"}}) {
    const CliResult r = RunCli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\n" << r.err;
  }
  for (const auto& f : {nan_file, empty_file, broken}) std::remove(f.c_str());
}

}  // namespace
}  // namespace graspq::testing
