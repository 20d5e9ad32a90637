// `graspq plan` with the 3-finger gripper on real meshes from CGAL's demo data that main refused (issue
// 12): with the default --repair auto they are repaired or wrapped, scaled with --object-size to a
// graspable 8 cm, and the planner finds force-closure grasps on the surface it uses within a modest
// budget; the output records the repair, the proxy's distances and the mass properties' source. Scale
// sanity warnings and the unrepairable-file error (exit 2) end to end. Not in the sanitizer build
// (the planner runs there in other tests; here it would be ~10x slower).
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "scratch_dir.h"

namespace graspq {
namespace {

using graspq::testing::RunCli;
using json = nlohmann::json;

const std::string kGripper = std::string(GRASPQ_DATA_DIR) + "/hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf";
std::string CgalMesh(const std::string& name) { return std::string(GRASPQ_CGAL_MESHES_DIR) + "/" + name; }

TEST(RealMeshPlan, GripperFindsForceClosureOnRepairedAndWrappedMeshes) {
  struct Case {
    const char* mesh;
    const char* surface;
  };
  // The object floats (--no-table): on the table most of the gripper's pre-shapes around an 8 cm animal
  // hit the table top within this sample budget (cow, man: none left).
  for (const Case& c : {Case{"cow.off", "alpha_wrap_proxy"}, Case{"pig.off", "alpha_wrap_proxy"},
                        Case{"man.off", "alpha_wrap_proxy"}, Case{"camel.off", "alpha_wrap_proxy"},
                        Case{"mushroom.off", "repaired"}}) {
    SCOPED_TRACE(c.mesh);
    const auto r = RunCli("plan --hand '" + kGripper + "' --object '" + CgalMesh(c.mesh) +
                          "' --object-size 0.08 --no-table --samples 2000 --grasps 2 --time 60 --threads 2 --seed 3 "
                          "--quiet");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const json doc = json::parse(r.out);
    const json& rep = doc["problem"]["object"]["repair"];
    EXPECT_EQ(rep["surface"], c.surface);
    EXPECT_EQ(rep["mode"], "auto");
    EXPECT_NE(rep["scale"].get<double>(), 1.0);
    if (std::string(c.surface) == "alpha_wrap_proxy") {
      EXPECT_GT(rep["proxy"]["hausdorff_proxy_to_input"].get<double>(), 0.0);
      EXPECT_LE(rep["proxy"]["hausdorff_proxy_to_input"].get<double>(),
                rep["proxy"]["alpha"].get<double>() + rep["proxy"]["offset"].get<double>());
      EXPECT_NE(rep["mass_properties_from"].get<std::string>().find("proxy"), std::string::npos);
    }
    EXPECT_TRUE(doc["problem"]["object"]["scale_warnings"].empty());
    int fc = 0;
    for (const auto& g : doc["grasps"]) fc += g["force_closure"].get<bool>() ? 1 : 0;
    EXPECT_GE(fc, 1) << r.out.substr(0, 2000);
  }
}

TEST(RealMeshPlan, ImplausibleScaleIsWarnedWithTheFix) {
  // CGAL's elephant is ~1 unit long: read as metres it is far larger than the gripper.
  const auto r = RunCli("plan --hand '" + kGripper + "' --object '" + CgalMesh("elephant.off") +
                        "' --samples 5 --grasps 1 --threads 1 --no-refine --no-approach --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("times the hand's span"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--object-scale"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--object-size"), std::string::npos) << r.err;
  EXPECT_EQ(json::parse(r.out)["problem"]["object"]["scale_warnings"].size(), 1u);
}

TEST(RealMeshPlan, UnrepairableAndRefusedMeshesExit2NamingFileAndReason) {
  const std::string flat = graspq::test_support::ScratchDir() + "flat.obj";
  {
    std::ofstream f(flat);
    f << "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nf 1 2 3\nf 2 3 4\n";
  }
  auto r = RunCli("plan --hand '" + kGripper + "' --object '" + flat + "' --samples 5 --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("flat.obj"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("degenerate"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  r = RunCli("plan --hand '" + kGripper + "' --object '" + CgalMesh("cow.off") + "' --repair none --samples 5 --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("cow.off"), std::string::npos) << r.err;
  r = RunCli("plan --hand '" + kGripper + "' --object '" + CgalMesh("cow.off") + "' --repair fix --samples 5 --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--repair"), std::string::npos) << r.err;
}

TEST(RealMeshPlan, ObjectInfoReportsTheProxy) {
  const auto r = RunCli("object info '" + CgalMesh("bull.off") + "' --size 0.1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc["repair"]["surface"], "alpha_wrap_proxy");
  EXPECT_NEAR(doc["bounding_box"]["max"][0].get<double>() - doc["bounding_box"]["min"][0].get<double>(), 0.1, 0.01);
  const auto t = RunCli("object info '" + CgalMesh("bull.off") + "' --format table");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("alpha-wrap proxy"), std::string::npos) << t.out;
  const auto strict = RunCli("object info '" + CgalMesh("bull.off") + "' --no-repair");
  EXPECT_EQ(strict.exit_code, 2);
  EXPECT_NE(strict.err.find("self-intersecting"), std::string::npos) << strict.err;
}

}  // namespace
}  // namespace graspq
