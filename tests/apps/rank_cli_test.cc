// `graspq rank`: reproduces `graspq score` for every contact-set candidate, sorts correctly, reproduces
// `graspq plan` for hand configurations, and reports bad input; the streaming paths (JSON Lines input,
// --stream, --top, --sort, --shard, --resume, --on-error, failure records) give the same records.
#include <gtest/gtest.h>

#include "scratch_dir.h"

#include <cmath>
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
  const CliResult t = RunCli("rank " + Quote(path) + " --format table --rows 2");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  EXPECT_NE(t.out.find("(3 more; --rows N)"), std::string::npos) << t.out;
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

TEST(RankCli, WristPoseInEitherQuaternionOrderIsTheSamePose) {
  const std::string hand = Data("hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf");
  const CliResult p = RunCli("plan --hand " + Quote(hand) +
                             " --object cylinder:0.03x0.1 --samples 64 --grasps 1 --no-table --no-refine --no-approach");
  ASSERT_EQ(p.exit_code, 0) << p.err;
  const json plan = json::parse(p.out);
  ASSERT_FALSE(plan.at("grasps").empty()) << "the planner found no grasp to compare with";
  const json& pose = plan["grasps"][0]["wrist_pose"];
  const json& q = plan["grasps"][0]["q"];
  json c = json::array();
  c.push_back({{"id", "wxyz"}, {"wrist_pose", {{"position", pose["position"]}, {"quaternion_wxyz", pose["quaternion_wxyz"]}}},
               {"q", q}, {"close", false}});
  c.push_back({{"id", "xyzw"}, {"wrist_pose", {{"position", pose["position"]}, {"quaternion_xyzw", pose["quaternion_xyzw"]}}},
               {"q", q}, {"close", false}});
  json bad = pose;
  bad["quaternion_xyzw"] = {pose["quaternion_xyzw"][1], pose["quaternion_xyzw"][0], pose["quaternion_xyzw"][2],
                            pose["quaternion_xyzw"][3]};
  const std::string path = Temp("orders.json"), bad_path = Temp("orders_bad.json");
  std::ofstream(path) << json({{"defaults", {{"hand", hand}, {"object", "cylinder:0.03x0.1"}}}, {"candidates", c}}).dump();
  const CliResult r = RunCli("rank " + Quote(path) + " --measures Q_S,Q_U --sort-by Q_U");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json list = json::parse(r.out).at("candidates");
  ASSERT_EQ(list.size(), 2u);
  for (const char* m : {"Q_S", "Q_U"}) {
    EXPECT_EQ(list[0]["measures"][m]["value"], list[1]["measures"][m]["value"]) << m;
  }
  EXPECT_EQ(list[0]["wrist_pose"]["quaternion_xyzw"], list[1]["wrist_pose"]["quaternion_xyzw"]);
  // Both orders given but not the same rotation: refused, naming the field.
  if (std::abs(pose["quaternion_xyzw"][0].get<double>() - pose["quaternion_xyzw"][1].get<double>()) > 1e-3) {
    c[0]["wrist_pose"] = bad;
    std::ofstream(bad_path) << json({{"defaults", {{"hand", hand}, {"object", "cylinder:0.03x0.1"}}}, {"candidates", c}}).dump();
    const CliResult b = RunCli("rank " + Quote(bad_path) + " --measures Q_S --sort-by Q_S");
    EXPECT_EQ(b.exit_code, 2) << b.out;
    EXPECT_NE(b.err.find("give different rotations"), std::string::npos) << b.err;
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

// ---- streaming ------------------------------------------------------------------------------------------

/// `j` without timings ("seconds" at any depth: the only fields that differ between two runs) and without
/// the fields that depend on the output form ("rank", "line").
json Untimed(json j) {
  if (j.is_object()) {
    for (const char* k : {"seconds", "rank", "line"}) j.erase(k);
    for (auto& [k, v] : j.items()) v = Untimed(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = Untimed(v);
  }
  return j;
}

/// The lines of a JSON Lines file, parsed.
std::vector<json> ReadJsonLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<json> out;
  std::string line;
  while (std::getline(in, line)) out.push_back(json::parse(line));
  return out;
}

/// The records of a scored stream (after its header line).
std::vector<json> StreamRecords(const std::string& path) {
  std::vector<json> lines = ReadJsonLines(path);
  EXPECT_FALSE(lines.empty()) << path;
  if (lines.empty()) return lines;
  EXPECT_TRUE(lines.front().contains("graspq_rank")) << lines.front().dump();
  lines.erase(lines.begin());
  return lines;
}

void WriteLines(const std::string& path, const std::vector<std::string>& lines, bool final_newline = true) {
  std::ofstream out(path, std::ios::binary);
  for (std::size_t i = 0; i < lines.size(); ++i) out << lines[i] << (i + 1 < lines.size() || final_newline ? "\n" : "");
}

std::string HandPath() { return Data("hands/adaptive_gripper_3f/adaptive_gripper_3f.urdf"); }

/// The bundled example grasps, the duplicate of fig1, and two hand configurations (one far from the
/// object: no contact), as a candidates document and as JSON Lines (defaults on the first line).
struct Inputs {
  std::string document, jsonl;
  std::size_t count = 0;
};
Inputs WriteMixedCandidates() {
  json c = json::array();
  for (const auto& g : kGrasps) c.push_back({{"id", g}, {"grasp", ReadJson(Data("grasps/" + g + ".json"))}});
  json dup = ReadJson(Data("grasps/fig1_three_contacts.json"));
  dup["id"] = "fig1_again";
  c.push_back(dup);
  c.push_back({{"id", "far"}, {"wrist_pose", {{"position", {1, 1, 1}}}}, {"q", json::object()}});
  c.push_back({{"id", 77}, {"wrist_pose", {{"position", {0, 0, 0.3}}}}, {"q", json::object()}, {"close", false}});
  const json defaults = {{"hand", HandPath()}, {"object", "cylinder:0.03x0.1"}};
  Inputs in;
  in.count = c.size();
  in.document = Temp("mixed.json");
  std::ofstream(in.document) << json({{"defaults", defaults}, {"candidates", c}}).dump(1);
  in.jsonl = Temp("mixed.jsonl");
  std::vector<std::string> lines = {json({{"defaults", defaults}}).dump()};
  for (const auto& x : c) lines.push_back(x.dump());
  WriteLines(in.jsonl, lines);
  return in;
}

TEST(RankCliStream, JsonLinesStreamTopAndSortEqualTheRankedDocument) {
  const Inputs in = WriteMixedCandidates();
  const CliResult a = RunCli("rank " + Quote(in.document) + " --threads 1 --measures Q_S,Q_F,Q_U,PCR");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  const json ranked = json::parse(a.out).at("candidates");
  ASSERT_EQ(ranked.size(), in.count);
  std::map<std::size_t, json> by_index;
  for (const auto& item : ranked) by_index[item.at("index").get<std::size_t>()] = Untimed(item);

  // The scored stream: every record in input order, equal to the ranked document's, for any thread count.
  const std::string p = Temp("stream_a"), q = Temp("stream_b");
  const CliResult b = RunCli("rank " + Quote(in.jsonl) + " --threads 2 --measures Q_S,Q_F,Q_U,PCR --stream " + Quote(p));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(json::parse(b.out).at("summary").at("scored"), in.count);
  const std::vector<json> stream = StreamRecords(p + ".jsonl");
  ASSERT_EQ(stream.size(), in.count);
  for (std::size_t i = 0; i < stream.size(); ++i) {
    EXPECT_EQ(stream[i].at("index"), i);
    EXPECT_EQ(stream[i].at("line"), i + 2);  // line 1 holds the defaults
    EXPECT_EQ(Untimed(stream[i]), by_index.at(i)) << i;
  }
  const CliResult c = RunCli("rank " + Quote(in.jsonl) + " --threads 3 --window 1 --measures Q_S,Q_F,Q_U,PCR --stream " +
                             Quote(q));
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const std::vector<json> again = StreamRecords(q + ".jsonl");
  ASSERT_EQ(again.size(), stream.size());
  for (std::size_t i = 0; i < again.size(); ++i) EXPECT_EQ(Untimed(again[i]), Untimed(stream[i]));
  std::istringstream csv(ReadText(p + ".csv"));
  std::string header, row;
  std::getline(csv, header);
  EXPECT_EQ(header, "index,id,kind,status,contacts,Q_S,Q_S_status,Q_F,Q_F_status,Q_U,Q_U_status,PCR,PCR_status,seconds");
  for (std::size_t i = 0; i < in.count; ++i) {
    ASSERT_TRUE(std::getline(csv, row));
    EXPECT_EQ(row.rfind(std::to_string(i) + ",", 0), 0u) << row;
  }

  // --sort of the stream gives the ranked document's order and records.
  const std::string s = Temp("sorted");
  const CliResult d = RunCli("rank " + Quote(p + ".jsonl") + " --sort --sort-chunk 2 --out " + Quote(s));
  ASSERT_EQ(d.exit_code, 0) << d.err;
  EXPECT_EQ(json::parse(d.out).at("temporary_runs"), 4);  // 8 records, 2 per run: really external
  const std::vector<json> sorted = StreamRecords(s + ".jsonl");
  ASSERT_EQ(sorted.size(), ranked.size());
  for (std::size_t r = 0; r < sorted.size(); ++r) {
    EXPECT_EQ(sorted[r].at("rank"), r + 1);
    EXPECT_EQ(Untimed(sorted[r]), Untimed(ranked[r])) << r;
  }
  // The sorted CSV equals the ranked document's CSV but for the timings.
  const std::string o = Temp("ranked_out");
  ASSERT_EQ(RunCli("rank " + Quote(in.document) + " --measures Q_S,Q_F,Q_U,PCR --out " + Quote(o)).exit_code, 0);
  auto without_seconds = [](const std::string& text) {
    std::istringstream ss(text);
    std::string l, out;
    while (std::getline(ss, l)) out += l.substr(0, l.rfind(',')) + "\n";
    return out;
  };
  EXPECT_EQ(without_seconds(ReadText(s + ".csv")), without_seconds(ReadText(o + ".csv")));

  // --top K: the first K of the ranking, from a bounded heap.
  const CliResult e = RunCli("rank " + Quote(in.jsonl) + " --top 3 --threads 2 --measures Q_S,Q_F,Q_U,PCR");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const json top = json::parse(e.out);
  ASSERT_EQ(top.at("candidates").size(), 3u);
  EXPECT_EQ(top.at("counts").at("candidates"), in.count);
  for (std::size_t r = 0; r < 3; ++r) EXPECT_EQ(Untimed(top["candidates"][r]), Untimed(ranked[r])) << r;
}

TEST(RankCliStream, MalformedLinesNameTheLineAndStopBeforeAnyWork) {
  const json fig1 = ReadJson(Data("grasps/fig1_three_contacts.json"));
  const std::string path = Temp("bad.jsonl");
  WriteLines(path, {json({{"id", "good"}, {"grasp", fig1}}).dump(), "", "{\"contacts\": [", json({{"grasp", fig1}}).dump(),
                    R"({"id": "typo", "contacts": [{"position": [0, 0, 0], "normal": [0, 0, 1]}], "torque_raduis": 1})"});
  const std::string p = Temp("bad_out");
  const CliResult r = RunCli("rank " + Quote(path) + " --stream " + Quote(p));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.jsonl: line 3: not valid JSON"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(p + ".jsonl").good()) << "work started before the input was validated";

  const CliResult s = RunCli("rank " + Quote(path) + " --on-error skip --stream " + Quote(p));
  EXPECT_EQ(s.exit_code, 3) << s.err;  // completed with failures
  EXPECT_NE(s.err.find("completed with failures"), std::string::npos) << s.err;
  const std::vector<json> records = StreamRecords(p + ".jsonl");
  ASSERT_EQ(records.size(), 4u);
  EXPECT_EQ(records[0]["status"], "ok");
  EXPECT_EQ(records[1]["status"], "invalid_input");
  EXPECT_EQ(records[1]["line"], 3);
  EXPECT_NE(records[1]["error"].get<std::string>().find("line 3: not valid JSON"), std::string::npos);
  EXPECT_EQ(records[2]["status"], "ok");
  EXPECT_EQ(records[3]["status"], "invalid_input");
  EXPECT_NE(records[3]["error"].get<std::string>().find("line 5: torque_raduis: unknown field"), std::string::npos)
      << records[3]["error"];
  const json summary = json::parse(s.out).at("summary");
  EXPECT_EQ(summary.at("by_status").at("invalid_input"), 2);
  EXPECT_EQ(summary.at("result"), "completed with failures");

  // A file cut in the middle of its last line.
  const std::string cut = Temp("cut.jsonl");
  WriteLines(cut, {json({{"grasp", fig1}}).dump(), R"({"id": "t", "contacts": [{"posi)"}, false);
  const CliResult t = RunCli("rank " + Quote(cut));
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("cut.jsonl: line 2: not valid JSON"), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("truncated"), std::string::npos) << t.err;
}

/// 12 contact-set candidates (the bundled grasps three times over, with their own ids) as JSON Lines.
std::string WriteTwelve() {
  std::vector<std::string> lines;
  for (int i = 0; i < 12; ++i) {
    const json g = ReadJson(Data("grasps/" + kGrasps[static_cast<std::size_t>(i) % kGrasps.size()] + ".json"));
    lines.push_back(json({{"id", "c" + std::to_string(i)}, {"grasp", g}}).dump());
  }
  const std::string path = Temp("twelve.jsonl");
  WriteLines(path, lines);
  return path;
}

TEST(RankCliStream, ShardsPartitionTheCandidatesAndResumeContinuesACutStream) {
  const std::string in = WriteTwelve();
  const std::string full = Temp("full");
  ASSERT_EQ(RunCli("rank " + Quote(in) + " --measures Q_S,Q_F --stream " + Quote(full)).exit_code, 0);
  const std::vector<json> all = StreamRecords(full + ".jsonl");
  ASSERT_EQ(all.size(), 12u);
  std::map<std::size_t, json> merged;
  for (int k = 0; k < 3; ++k) {
    const std::string sp = Temp("shard" + std::to_string(k));
    const CliResult r = RunCli("rank " + Quote(in) + " --measures Q_S,Q_F --shard " + std::to_string(k) + "/3 --stream " +
                               Quote(sp));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& rec : StreamRecords(sp + ".jsonl")) {
      EXPECT_EQ(rec["index"].get<std::size_t>() % 3, static_cast<std::size_t>(k));
      EXPECT_TRUE(merged.emplace(rec["index"].get<std::size_t>(), Untimed(rec)).second);
    }
  }
  ASSERT_EQ(merged.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(merged[i], Untimed(all[i])) << i;

  // An interrupted run: header, 5 records and half of the 6th line. --resume scores the other 7 only.
  const std::string cut = Temp("cut_stream");
  {
    std::istringstream text(ReadText(full + ".jsonl"));
    std::vector<std::string> lines;
    std::string l;
    while (std::getline(text, l)) lines.push_back(l);
    std::ofstream out(cut + ".jsonl", std::ios::binary);
    for (int i = 0; i < 6; ++i) out << lines[static_cast<std::size_t>(i)] << "\n";
    out << lines[6].substr(0, lines[6].size() / 2);
  }
  const CliResult r = RunCli("rank " + Quote(in) + " --measures Q_S,Q_F --resume --stream " + Quote(cut));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json summary = json::parse(r.out).at("summary");
  EXPECT_EQ(summary.at("already_scored"), 5);
  EXPECT_EQ(summary.at("scored"), 7);
  const std::vector<json> resumed = StreamRecords(cut + ".jsonl");
  ASSERT_EQ(resumed.size(), 12u);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(Untimed(resumed[i]), Untimed(all[i])) << i;
  std::istringstream csv(ReadText(cut + ".csv"));
  std::size_t rows = 0;
  for (std::string l; std::getline(csv, l);) ++rows;
  EXPECT_EQ(rows, 13u);  // header + 12, regenerated from the kept records
  // Resuming with other options is refused.
  const CliResult bad = RunCli("rank " + Quote(in) + " --measures Q_F --resume --stream " + Quote(cut));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("cannot resume: it was scored with measures"), std::string::npos) << bad.err;
}

TEST(RankCliStream, ANumericalFailureIsRecordedWithAReproducerAndTheRunGoesOn) {
  // Fault injection (hidden --test-fail-contacts): the 12-contact candidate throws while scored, as a qhull or
  // solver failure would. (Until issue 11's hull rebuild, tests/data/qhull_wide_merge_exact_cone.json was a
  // real such failure; it now gives a certified result, see EpsilonAdversarial.QhullWideMergeFixture*.)
  const json bad = ReadJson(Data("grasps/cube_frictionless_12.json"));
  const std::string path = Temp("numerical.jsonl");
  WriteLines(path, {json({{"id", "before"}, {"grasp", ReadJson(Data("grasps/fig1_three_contacts.json"))}}).dump(),
                    json({{"id", "injected"}, {"grasp", bad}}).dump(),
                    json({{"id", "after"}, {"grasp", ReadJson(Data("grasps/soft_face_centres.json"))}}).dump()});
  const std::string p = Temp("numerical_out");
  const CliResult r = RunCli("rank " + Quote(path) + " --measures Q_S,Q_F --threads 2 --test-fail-contacts 12 --stream " +
                             Quote(p));
  ASSERT_EQ(r.exit_code, 3) << r.err;  // completed with failures
  EXPECT_NE(r.err.find("completed with failures"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("reproduce: graspq score"), std::string::npos) << r.err;
  const std::vector<json> records = StreamRecords(p + ".jsonl");
  ASSERT_EQ(records.size(), 3u);
  EXPECT_EQ(records[0]["status"], "ok");
  EXPECT_EQ(records[2]["status"], "ok");
  const json& f = records[1];
  EXPECT_EQ(f["status"], "numerical_failure");
  EXPECT_NE(f["error"].get<std::string>().find("injected failure: a grasp with 12 contacts"), std::string::npos)
      << f["error"];
  EXPECT_EQ(f["reproducer"], p + ".failures/candidate_1.grasp.json");
  const json summary = json::parse(r.out).at("summary");
  EXPECT_EQ(summary.at("by_status").at("numerical_failure"), 1);
  EXPECT_EQ(summary.at("failures_listed").at(0).at("reproducer"), f["reproducer"]);
  // The reproducer is the candidate as scored: `graspq score` takes it (without the injection it succeeds).
  const CliResult s = RunCli(f["reproduce"].get<std::string>().substr(7));
  EXPECT_EQ(s.exit_code, 0) << s.err;
  EXPECT_EQ(json::parse(s.out)["contacts"].size(), 12u);
}

}  // namespace
}  // namespace graspq::testing
