// `graspq rank`: reproduces `graspq score` for every contact-set candidate, sorts correctly, reproduces
// `graspq plan` for hand configurations, and reports bad input.
#include <gtest/gtest.h>

#include "scratch_dir.h"

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cli_runner.h"

namespace graspq::testing {
namespace {

using nlohmann::json;

std::string Data(const std::string& f) { return std::string(GRASPQ_DATA_DIR) + "/" + f; }
std::string Quote(const std::string& s) { return "'" + s + "'"; }
std::string Temp(const std::string& name) { return test_support::ScratchDir() + "rank_" + name; }

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return json::parse(in);
}
std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const std::vector<std::string> kGrasps = {"fig1_three_contacts", "cube_frictionless_12", "two_finger_realizable",
                                          "soft_face_centres"};

/// Candidates: every bundled example grasp, then fig1 again (a tie with candidate 0).
std::string WriteContactCandidates() {
  json c = json::array();
  for (const auto& g : kGrasps) c.push_back({{"id", g}, {"grasp", ReadJson(Data("grasps/" + g + ".json"))}});
  json dup = ReadJson(Data("grasps/fig1_three_contacts.json"));
  dup["id"] = "fig1_again";  // inline form: the grasp fields beside the id
  c.push_back(dup);
  const std::string path = Temp("contacts.json");
  std::ofstream(path) << json({{"format", "graspq-candidates/1"}, {"candidates", c}}).dump(1);
  return path;
}

TEST(RankCli, ReproducesScoreForEveryCandidateAndSorts) {
  const std::string path = WriteContactCandidates();
  const std::string prefix = Temp("out");
  const CliResult r = RunCli("rank " + Quote(path) + " --threads 2 --out " + Quote(prefix));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json doc = json::parse(r.out);
  EXPECT_EQ(doc, ReadJson(prefix + ".json"));  // the same document is written to --out
  const json& list = doc.at("candidates");
  ASSERT_EQ(list.size(), kGrasps.size() + 1);
  std::map<std::string, json> by_id;
  for (const auto& c : list) by_id[c.at("id").get<std::string>()] = c;
  for (const auto& g : kGrasps) {
    const CliResult s = RunCli("score " + Quote(Data("grasps/" + g + ".json")));
    ASSERT_EQ(s.exit_code, 0) << s.err;
    const json score = json::parse(s.out).at("measures");
    const json& rank = by_id.at(g).at("measures");
    for (const auto& [name, m] : score.items()) {
      if (!rank.contains(name)) {
        ADD_FAILURE() << g << ": rank lacks " << name;
        continue;
      }
      for (const char* field : {"value", "status", "lower", "upper"}) {
        if (m.contains(field)) {
          EXPECT_EQ(rank[name][field], m[field]) << g << " " << name << "." << field;
        }
      }
    }
    for (const auto& [name, m] : rank.items()) EXPECT_TRUE(score.contains(name)) << g << ": score lacks " << name;
  }
  // Sorted by Q_F, decreasing; the duplicate of candidate 0 comes right after it (ties by index).
  for (std::size_t i = 1; i < list.size(); ++i) {
    EXPECT_GE(list[i - 1]["measures"]["Q_F"]["value"].get<double>(), list[i]["measures"]["Q_F"]["value"].get<double>());
    EXPECT_EQ(list[i]["rank"], i + 1);
  }
  std::size_t pos0 = 0, pos_dup = 0;
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i]["index"] == 0) pos0 = i;
    if (list[i]["index"] == 4) pos_dup = i;
  }
  EXPECT_EQ(pos_dup, pos0 + 1);
  EXPECT_EQ(list[pos0]["measures"]["Q_F"]["value"], list[pos_dup]["measures"]["Q_F"]["value"]);
  // The CSV has the same order and every measure with its status.
  std::istringstream csv(ReadText(prefix + ".csv"));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "rank,index,id,kind,status,contacts,Q_S,Q_S_status,Q_F,Q_F_status,Q_U,Q_U_status,PCR,PCR_status,PGR,"
                    "PGR_status,seconds");
  for (std::size_t i = 0; i < list.size(); ++i) {
    ASSERT_TRUE(std::getline(csv, line));
    EXPECT_EQ(line.rfind(std::to_string(i + 1) + "," + list[i]["index"].dump() + ",", 0), 0u) << line;
  }
  EXPECT_FALSE(std::getline(csv, line));
}

TEST(RankCli, SortByAMeasureSomeCandidatesLackPutsThemLast) {
  const std::string path = WriteContactCandidates();
  const CliResult r = RunCli("rank " + Quote(path) + " --sort-by Q_U --measures Q_F,Q_U --format json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json list = json::parse(r.out).at("candidates");
  EXPECT_EQ(list.back()["id"], "soft_face_centres");  // no actuation matrix: no Q_U
  EXPECT_FALSE(list.back()["measures"].contains("Q_U"));
  EXPECT_FALSE(list.front()["measures"].contains("Q_S"));
  const CliResult t = RunCli("rank " + Quote(path) + " --format table --top 2");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("(3 more; --top N)"), std::string::npos) << t.out;
}

TEST(RankCli, HandConfigurationsReproduceThePlanner) {
  const std::string hand = Data("hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf");
  const CliResult p = RunCli("plan --hand " + Quote(hand) +
                             " --object cylinder:0.03x0.1 --samples 64 --grasps 2 --no-table --no-refine --no-approach");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const json plan = json::parse(p.out);
  ASSERT_FALSE(plan.at("grasps").empty()) << "the planner found no grasp to compare with";
  json c = json::array();
  for (const auto& g : plan["grasps"]) {
    c.push_back({{"id", "activation"}, {"wrist_pose", g["pregrasp_pose"]}, {"activation", g["activation"]}});
    c.push_back({{"id", "final_q"}, {"wrist_pose", g["wrist_pose"]}, {"q", g["q"]}, {"close", false}});
  }
  c.push_back({{"id", "far"}, {"wrist_pose", {{"position", {1, 1, 1}}}}, {"q", plan["grasps"][0]["q_preshape"]}});
  const std::string path = Temp("hands.json");
  std::ofstream(path) << json({{"defaults", {{"hand", hand}, {"object", "cylinder:0.03x0.1"}}}, {"candidates", c}}).dump(1);
  const CliResult r = RunCli("rank " + Quote(path) + " --sort-by Q_U --measures Q_S,Q_F,Q_U");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json list = json::parse(r.out).at("candidates");
  ASSERT_EQ(list.size(), c.size());
  for (const auto& item : list) {
    if (item["id"] == "far") {
      EXPECT_EQ(item["status"], "no_contact");
      EXPECT_EQ(item["rank"], c.size());  // no measures: last
      continue;
    }
    const std::size_t g = item["index"].get<std::size_t>() / 2;
    const json& want = plan["grasps"][g]["measures"];
    EXPECT_EQ(item["status"], "ok");
    EXPECT_EQ(item["kind"], "hand");
    for (const char* m : {"Q_S", "Q_F", "Q_U"}) {
      EXPECT_NEAR(item["measures"][m]["value"].get<double>(), want[m]["value"].get<double>(),
                  1e-9 * (1 + want[m]["value"].get<double>()))
          << item["id"] << " " << m;
    }
  }
}

TEST(RankCli, BadInputIsExitTwoNamingTheCandidate) {
  const std::string path = Temp("bad.json");
  json doc = {{"candidates", {{{"grasp", ReadJson(Data("grasps/fig1_three_contacts.json"))}},
                              {{"contacts", {{{"position", {0, 0, 0}}}}}, {"torque_raduis", 1}}}}};
  std::ofstream(path) << doc.dump();
  const CliResult r = RunCli("rank " + Quote(path));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("candidates[1]"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
  const CliResult s = RunCli("rank " + Quote(WriteContactCandidates()) + " --measures Q_F --sort-by PGR");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("--sort-by PGR must be one of the --measures"), std::string::npos) << s.err;
  const CliResult u = RunCli("rank " + Quote(WriteContactCandidates()) + " --measures Q_X");
  EXPECT_EQ(u.exit_code, 2);
  EXPECT_NE(u.err.find("'Q_X' is not one of"), std::string::npos) << u.err;
  const std::string hp = Temp("badhand.json");
  std::ofstream(hp) << json::array({{{"hand", Data("hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf")},
                                     {"object", "sphere:0.03"},
                                     {"wrist_pose", {{"position", {0, 0, 0.2}}}},
                                     {"q", {0}},
                                     {"activation", {0}}}})
                           .dump();
  const CliResult h = RunCli("rank " + Quote(hp));
  EXPECT_EQ(h.exit_code, 2);
  EXPECT_NE(h.err.find("candidates[0]: give exactly one of q"), std::string::npos) << h.err;
}

}  // namespace
}  // namespace graspq::testing
