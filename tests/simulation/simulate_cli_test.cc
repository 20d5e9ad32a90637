// `graspq simulate`: the protocol through the CLI on hand-written plan outputs (a top-down parallel-jaw
// grasp of a box on a table), determinism of the report, a real `graspq plan` output, and bad input
// (contacts-only grasp files, MuJoCo compile errors, unknown options, bad values) exiting 2.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/cli_runner.h"
#include "graspq/dataset/job_file.h"
#include "scratch_dir.h"

namespace {

using graspq::test_support::ScratchDir;
using graspq::testing::RunCli;
using nlohmann::json;

const std::string kJaw = std::string(GRASPQ_DATA_DIR) + "/hands/parallel_jaw/parallel_jaw.urdf";

json Pose(double x, double y, double z, double qw, double qx, double qy, double qz) {
  return {{"position", {x, y, z}}, {"quaternion_wxyz", {qw, qx, qy, qz}}};
}

// A 6 x 7 x 5 cm box on a table (top at z = 0), the jaw pointing down (π about x) with its palm 5 mm
// above the box and the box centred between the open jaws; hand-written in `graspq plan`'s format.
json BoxPlan(const std::string& urdf = kJaw, const json& q = json::array({0.0})) {
  json doc = json::object();
  doc["command"] = "plan";
  doc["problem"]["hand"] = {{"name", "parallel_jaw"}, {"urdf", urdf}, {"sidecar", ""}};
  doc["problem"]["object"] = {{"argument", "box:0.06x0.07x0.05"},
                              {"repair", {{"scale", 1.0}, {"mode", "auto"}}}};
  doc["problem"]["X_WO"] = Pose(0, 0, 0.025, 1, 0, 0, 0);
  json table = {{"name", "table"}, {"type", "halfspace"}, {"normal", {0, 0, 1}}, {"offset", 0.0}};
  doc["problem"]["obstacles"] = json::array({table});
  doc["conventions"] = {{"friction", 0.5}, {"contact_model", "hard_finger"}};
  json grasp = {{"rank", 0}, {"wrist_pose", Pose(0, 0, 0.055, 0, 1, 0, 0)}, {"q", q}};
  grasp["measures"]["Q_U"]["value"] = 1.5;
  doc["grasps"] = json::array({grasp});
  return doc;
}

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = ScratchDir() + name;
  std::ofstream(path) << text;
  return path;
}

// Short simulated times: the test takes about a second.
const std::string kShort = " --close-time 0.3 --settle-time 0.1 --test-time 0.3";

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

json Simulate(const std::string& args, int expected_exit = 0) {
  const auto r = RunCli("simulate " + args);
  EXPECT_EQ(r.exit_code, expected_exit) << r.err;
  if (r.exit_code != 0) return json();
  return json::parse(r.out);
}

// Removes every "timings_s" (wall-clock times), the only non-deterministic part of a report.
void StripTimings(json* j) {
  if (j->is_object()) {
    j->erase("timings_s");
    for (auto& [k, v] : j->items()) StripTimings(&v);
  } else if (j->is_array()) {
    for (auto& v : *j) StripTimings(&v);
  }
}

TEST(SimulateCli, SymmetricBoxGraspHoldsInAllSixDirections) {
  const std::string plan = Write("box_plan.json", BoxPlan().dump(2));
  const json r = Simulate("'" + plan + "'" + kShort);
  ASSERT_TRUE(r.is_object());
  ASSERT_EQ(r["grasps"].size(), 1u);
  const json& g = r["grasps"][0];
  EXPECT_TRUE(g["success"].get<bool>()) << g.dump(2);
  ASSERT_EQ(g["tests"].size(), 6u);
  for (const auto& t : g["tests"]) {
    EXPECT_TRUE(t["success"].get<bool>()) << t.dump();
    EXPECT_NEAR(std::hypot(t["force_N"][0].get<double>(), t["force_N"][1].get<double>(), t["force_N"][2].get<double>()),
                g["object_weight_N"].get<double>(), 1e-12);
  }
  EXPECT_EQ(r["summary"]["succeeded"], 1);
  EXPECT_EQ(r["conventions"]["friction"], 0.5);  // the plan's
  EXPECT_EQ(r["conventions"]["condim"], 3);
  EXPECT_EQ(g["planned_measures"]["Q_U"], 1.5);
  // The two jaws press on the box with 30 N each: the actuator's 60 N split by the 1:1 mimic coupling.
  double total = 0;
  for (const auto& c : g["settled"]["contacts"]) total += c["normal_force_N"].get<double>();
  EXPECT_NEAR(total, 60.0, 1.0);
  EXPECT_EQ(g["settled"]["actuators"][0]["force"], 60.0);
}

TEST(SimulateCli, TheSameGraspWithFrictionOneHundredthFails) {
  const std::string plan = Write("box_plan.json", BoxPlan().dump(2));
  const json r = Simulate("'" + plan + "' --friction 0.01" + kShort);
  ASSERT_TRUE(r.is_object());
  EXPECT_FALSE(r["grasps"][0]["success"].get<bool>());
  EXPECT_EQ(r["conventions"]["friction"], 0.01);
  for (const auto& t : r["grasps"][0]["tests"]) {
    const std::string n = t["name"];
    // Held only along the grip axis (the actuator) and towards the palm (+z: the palm is 5 mm above).
    EXPECT_EQ(t["success"].get<bool>(), n == "+y" || n == "-y" || n == "+z") << t.dump();
  }
}

TEST(SimulateCli, AnOpenHandDropsTheObject) {
  const std::string plan = Write("box_plan.json", BoxPlan().dump(2));
  const json r = Simulate("'" + plan + "' --no-close --tests gravity" + kShort);
  ASSERT_TRUE(r.is_object());
  const json& t = r["grasps"][0]["tests"][0];
  EXPECT_EQ(t["name"], "gravity");
  EXPECT_FALSE(t["success"].get<bool>());
  // The table does not collide during the tests: the box falls freely, g t²/2 = 0.44 m in 0.3 s.
  EXPECT_NEAR(t["displacement_m"].get<double>(), 0.5 * 9.81 * 0.09, 0.01);
}

TEST(SimulateCli, SameReportTwiceApartFromTimings) {
  const std::string plan = Write("box_plan.json", BoxPlan().dump(2));
  const std::string out = ScratchDir() + "report.json";
  const auto a = RunCli("simulate '" + plan + "' --out '" + out + "'" + kShort);
  const auto b = RunCli("simulate '" + plan + "'" + kShort);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  std::ifstream f(out);
  std::stringstream s;
  s << f.rdbuf();
  EXPECT_EQ(s.str(), a.out);  // --out holds the same document as stdout
  json ja = json::parse(a.out), jb = json::parse(b.out);
  StripTimings(&ja);
  StripTimings(&jb);
  EXPECT_EQ(ja.dump(), jb.dump());
}

TEST(SimulateCli, SimulatesARealPlanOutput) {
  const std::string dir = ScratchDir();
  const auto plan = RunCli("plan --hand '" + kJaw + "' --object box:0.06x0.07x0.05 --grasps 2 --samples 150 "
                           "--no-refine --no-approach --threads 1 --quiet --out '" + dir + "real_plan.json'");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const json doc = json::parse(plan.out);
  ASSERT_FALSE(doc["grasps"].empty());
  EXPECT_TRUE(doc["problem"]["working_directory"].is_string());  // where simulate finds relative paths
  EXPECT_TRUE(doc["problem"]["hand"]["package_path"].is_array());
  const json r = Simulate("'" + dir + "real_plan.json' --grasp 0" + kShort);
  ASSERT_TRUE(r.is_object());
  ASSERT_EQ(r["grasps"].size(), 1u);
  EXPECT_EQ(r["grasps"][0]["tests"].size(), 6u);
  EXPECT_GT(r["grasps"][0]["steps"].get<long>(), 0);
}

// A plan's grasps fed to `graspq rank` as hand configurations (close: false, the plan's table) and the
// ranked list simulated: the same outcome per grasp as simulating the plan (paths, poses and joint values
// go through rank's records; displacements agree to 1e-9 m, every test outcome exactly). Contact sets in
// the ranked list are skipped by --grasp all and refused by index; records of another object are refused.
TEST(SimulateCli, RankOutputOfAPlanSimulatesLikeThePlan) {
  const std::string dir = ScratchDir();
  const auto plan = RunCli("plan --hand '" + kJaw + "' --object box:0.06x0.07x0.05 --grasps 2 --samples 150 "
                           "--no-refine --no-approach --threads 1 --quiet --out '" + dir + "rank_src_plan.json'");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const json doc = json::parse(plan.out);
  ASSERT_FALSE(doc["grasps"].empty());
  json cands = json::array();
  for (std::size_t i = 0; i < doc["grasps"].size(); ++i) {
    const json& g = doc["grasps"][i];
    cands.push_back({{"id", "g" + std::to_string(i)}, {"wrist_pose", g["wrist_pose"]}, {"q", g["q"]}, {"close", false}});
  }
  cands.push_back({{"id", "contacts"}, {"contacts", {{{"position", {0, 0, 0}}, {"normal", {0, 0, 1}}, {"friction", 0.5}}}}, {"torque_radius", 0.05}});
  const json input = {{"defaults", {{"hand", kJaw}, {"object", "box:0.06x0.07x0.05"}, {"table_height", 0.0}}},
                      {"candidates", cands}};
  const std::string cfile = Write("rank_cands.json", input.dump());
  const auto rank = RunCli("rank '" + cfile + "' --sort-by Q_U --out '" + dir + "ranked'");
  ASSERT_EQ(rank.exit_code, 0) << rank.err;
  const std::string ranked = dir + "ranked.json";
  const json from_plan = Simulate("'" + dir + "rank_src_plan.json' --grasp all" + kShort);
  const json from_rank = Simulate("'" + ranked + "' --grasp all" + kShort);
  ASSERT_TRUE(from_plan.is_object());
  ASSERT_TRUE(from_rank.is_object());
  EXPECT_EQ(from_rank["source"]["command"], "rank");
  ASSERT_EQ(from_rank["grasps"].size(), doc["grasps"].size());  // the contact set is skipped
  const json rdoc = json::parse(Slurp(ranked));
  for (const json& g : from_rank["grasps"]) {
    // Which plan grasp this ranked record is: its id "g<i>".
    const std::string id = rdoc["candidates"][g["index"].get<std::size_t>()]["id"].get<std::string>();
    const json& p = from_plan["grasps"][std::stoul(id.substr(1))];
    EXPECT_EQ(g["success"], p["success"]) << id;
    ASSERT_EQ(g["tests"].size(), p["tests"].size());
    for (std::size_t t = 0; t < g["tests"].size(); ++t) {
      EXPECT_EQ(g["tests"][t]["success"], p["tests"][t]["success"]) << id << " test " << t;
      EXPECT_NEAR(g["tests"][t]["displacement_m"].get<double>(), p["tests"][t]["displacement_m"].get<double>(), 1e-9);
    }
  }
  // The contact set by index: refused.
  int contacts_at = -1;
  for (std::size_t i = 0; i < rdoc["candidates"].size(); ++i) {
    if (rdoc["candidates"][i]["kind"] == "contacts") contacts_at = static_cast<int>(i);
  }
  ASSERT_GE(contacts_at, 0);
  const auto refused = RunCli("simulate '" + ranked + "' --grasp " + std::to_string(contacts_at) + kShort);
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("simulation needs a hand configuration"), std::string::npos) << refused.err;
  // Records of two objects in one run: refused, naming the record.
  json mixed = rdoc;
  for (const json& c : rdoc["candidates"]) {
    if (c["kind"] == "hand") {
      json other = c;
      other["object"] = "box:0.06x0.07x0.06";
      mixed["candidates"].push_back(other);
      break;
    }
  }
  const auto two = RunCli("simulate '" + Write("mixed_rank.json", mixed.dump()) + "' --grasp all" + kShort);
  EXPECT_EQ(two.exit_code, 2);
  EXPECT_NE(two.err.find("another hand, object or scene"), std::string::npos) << two.err;
}

// A dataset job file (DIR/jobs/KEY.h5) simulates like the `graspq plan` run with the job's seed and the
// manifest's options (the same grasps: datasets are deterministic under a sample budget), and its
// manifest-relative paths are found through DIR/dataset.json.
TEST(SimulateCli, ADatasetJobFileSimulatesLikeThePlanWithItsSeed) {
  const std::string dir = ScratchDir() + "sim_dataset/";
  const json manifest = {{"graspq_dataset", 1},
                         {"seed", 7},
                         {"objects", {{{"path", std::string(GRASPQ_DATA_DIR) + "/objects/cylinder_r30mm_h100mm.obj"},
                                       {"name", "cylinder"}}}},
                         {"hands", {{{"urdf", "../../" + std::string("parallel_jaw.urdf")}}}},
                         {"planner", {{"grasps", 2}, {"samples", 128}, {"approach", false}}}};
  // The hand by a manifest-relative path: copy the bundled URDF and sidecar two levels below.
  std::filesystem::create_directories(dir + "m/a/b");
  for (const char* f : {"parallel_jaw.urdf", "parallel_jaw.actuation.yaml"}) {
    std::filesystem::copy_file(std::string(GRASPQ_DATA_DIR) + "/hands/parallel_jaw/" + f, dir + "m/" + f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  const std::string mfile = dir + "m/a/b/manifest.json";
  std::ofstream(mfile) << manifest.dump();
  const auto run = RunCli("dataset plan '" + mfile + "' --out '" + dir + "ds' --threads 1");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string job = dir + "ds/jobs/cylinder__parallel_jaw.h5";
  const graspq::dataset::JobRecord record = graspq::dataset::ReadJobFile(job);
  ASSERT_GT(record.grasps(), 0u);
  const json from_job = Simulate("'" + job + "' --grasp all" + kShort);
  ASSERT_TRUE(from_job.is_object());
  EXPECT_EQ(from_job["source"]["command"], "dataset");
  EXPECT_EQ(from_job["source"]["job_key"], "cylinder__parallel_jaw");
  ASSERT_EQ(from_job["grasps"].size(), record.grasps());
  const auto plan = RunCli("plan --hand '" + dir + "m/parallel_jaw.urdf' --object '" + std::string(GRASPQ_DATA_DIR) +
                           "/objects/cylinder_r30mm_h100mm.obj' --grasps 2 --samples 128 --no-approach --time 3600 "
                           "--threads 1 --quiet --seed " + std::to_string(record.seed) + " --out '" + dir + "p.json'");
  ASSERT_EQ(plan.exit_code, 0) << plan.err;
  const json from_plan = Simulate("'" + dir + "p.json' --grasp all" + kShort);
  ASSERT_EQ(from_plan["grasps"].size(), from_job["grasps"].size());
  for (std::size_t i = 0; i < from_job["grasps"].size(); ++i) {
    const json& a = from_job["grasps"][i];
    const json& b = from_plan["grasps"][i];
    EXPECT_EQ(a["success"], b["success"]) << i;
    EXPECT_NEAR(a["planned_measures"]["Q_U"].get<double>(), b["planned_measures"]["Q_U"].get<double>(), 1e-12) << i;
    for (std::size_t t = 0; t < a["tests"].size(); ++t) {
      EXPECT_NEAR(a["tests"][t]["displacement_m"].get<double>(), b["tests"][t]["displacement_m"].get<double>(), 1e-9);
    }
  }
  // Not a job file: named.
  const std::string bogus = Write("bogus.h5", "not hdf5");
  const auto bad = RunCli("simulate '" + bogus + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bogus.h5"), std::string::npos) << bad.err;
}

TEST(SimulateCli, AContactsOnlyGraspFileNeedsAHandConfiguration) {
  const std::string grasp = Write("contacts.json", R"({"contacts": [{"point": [0, 0, 0], "normal": [0, 0, 1]}]})");
  const auto r = RunCli("simulate '" + grasp + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("simulation needs a hand configuration"), std::string::npos) << r.err;
}

TEST(SimulateCli, AMujocoCompileErrorNamesTheGeneratedElement) {
  // A hand whose link has the object body's name: MuJoCo refuses the repeated body name.
  const std::string urdf = Write("clash.urdf", R"(<robot name="clash"><link name="graspq_object">
    <collision><geometry><box size="0.01 0.01 0.01"/></geometry></collision></link></robot>)");
  const std::string plan = Write("clash_plan.json", BoxPlan(urdf, json::array()).dump());
  const auto r = RunCli("simulate '" + plan + "'" + kShort);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("repeated name"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("generated element at line"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("object 'box:0.06x0.07x0.05'"), std::string::npos) << r.err;
}

TEST(SimulateCli, BadOptionsAndValuesExit2) {
  const std::string plan = Write("box_plan.json", BoxPlan().dump(2));
  for (const std::string args : {" --no-such-option", " --k -1", " --condim 5", " --grasp 3", " --tests +x,+w",
                                 " --test-time 0", " --cone round"}) {
    const auto r = RunCli("simulate '" + plan + "'" + args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  const auto unknown = RunCli("simulate '" + plan + "' --tests +x,+w");
  EXPECT_NE(unknown.err.find("'+w'"), std::string::npos) << unknown.err;
  const auto wrong_q = RunCli("simulate '" + Write("q.json", BoxPlan(kJaw, json::array({0.0, 1.0})).dump()) + "'");
  EXPECT_EQ(wrong_q.exit_code, 2);
  EXPECT_NE(wrong_q.err.find("grasps[0].q"), std::string::npos) << wrong_q.err;
  const auto missing = RunCli("simulate '" + ScratchDir() + "nothing.json'");
  EXPECT_EQ(missing.exit_code, 2) << missing.err;
}

}  // namespace
