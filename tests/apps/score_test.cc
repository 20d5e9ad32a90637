// `graspq score` end to end, and the grasp JSON format (apps/io/grasp_json.h).
#include <gtest/gtest.h>

#include "scratch_dir.h"

#include <dirent.h>
#include <cmath>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "cli_runner.h"
#include "graspq/common/error.h"
#include "graspq/quality/epsilon.h"
#include "io/grasp_json.h"

namespace graspq::testing {
namespace {

using nlohmann::json;

const std::string kFig1 = std::string(GRASPQ_DATA_DIR) + "/grasps/fig1_three_contacts.json";

json ReadJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return json::parse(in);
}

// A small valid document to break one field at a time.
json ValidDoc() {
  return json::parse(R"({
    "contacts": [
      {"position": [0.03, 0, 0], "normal": [-1, 0, 0], "friction": 0.5, "max_force": 2.0, "finger": "a"},
      {"position": [-0.03, 0, 0.01], "normal": [1, 0, 0], "friction": 0.5, "finger": "b", "link": "b2"},
      {"position": [0, 0.03, -0.01], "normal": [0, -1, 0], "friction": 0.4}
    ],
    "actuation": [[1, 0, 0], [0, 1, 1]]
  })");
}

// Expects ParseGrasp to throw an InputError whose message contains every fragment.
void ExpectParseError(const json& doc, std::initializer_list<const char*> fragments) {
  try {
    app::ParseGrasp(doc, "test.json");
    ADD_FAILURE() << "expected InputError for " << doc.dump();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("test.json: ", 0), 0u) << what;
    for (const char* f : fragments)
      EXPECT_NE(what.find(f), std::string::npos) << "'" << f << "' not in: " << what;
  }
}

TEST(ScoreCli, Fig1JsonHasEveryMeasureOrderedAndTheConventions) {
  const CliResult r = RunCli("score '" + kFig1 + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const json j = json::parse(r.out);
  for (const char* q : {"Q_S", "Q_U", "Q_F"}) {
    const json& m = j["measures"][q];
    EXPECT_EQ(m["status"], "force_closure") << q;
    EXPECT_TRUE(m["converged"].get<bool>());
    EXPECT_LE(m["lower"].get<double>(), m["upper"].get<double>());
    EXPECT_EQ(m["value"].get<double>(), m["lower"].get<double>());
    EXPECT_EQ(m["weakest_direction"].size(), 6u);
    EXPECT_GE(m["support_queries"].get<int>(), 12);
  }
  const double qs = j["measures"]["Q_S"]["value"], qu = j["measures"]["Q_U"]["value"],
               qf = j["measures"]["Q_F"]["value"];
  EXPECT_LT(qs, qu);
  EXPECT_LT(qu, qf);
  const json& c = j["conventions"];
  EXPECT_EQ(c["force_bound"], "normal");
  EXPECT_EQ(c["cone"]["model"], "linear");
  EXPECT_EQ(c["cone"]["edges"], 8);
  EXPECT_EQ(c["reference_point_source"], "contact_centroid");
  EXPECT_EQ(c["torque_radius_source"], "max_contact_distance");
  EXPECT_EQ(c["units"]["length"], "m");
  EXPECT_EQ(c["actuation"], json::parse("[[1.0, 0.0, 0.0], [0.0, 1.0, 1.0]]"));
  ASSERT_EQ(j["contacts"].size(), 3u);
  EXPECT_EQ(j["contacts"][2]["finger"], "finger");
  EXPECT_EQ(j["contacts"][2]["link"], "distal");
  EXPECT_EQ(j["contacts"][0]["max_force_source"], "file");
  // Same numbers as the library on the parsed file.
  const quality::Grasp g = app::ParseGrasp(ReadJson(kFig1), "fig1");
  EXPECT_DOUBLE_EQ(qu, quality::ComputeEpsilon(g, quality::WrenchSpace::kU).value);
}

TEST(ScoreCli, TableIsReadable) {
  const CliResult r = RunCli("score --format table '" + kFig1 + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s :
       {"Q_S", "Q_U", "Q_F", "force closure", "thumb_distal", "linear friction cones (8 edges)",
        "torque radius rho", "actuation A (2 actuators x 3 contacts)"}) {
    EXPECT_NE(r.out.find(s), std::string::npos) << s << " missing in:\n" << r.out;
  }
  // Q_S is listed before Q_U before Q_F.
  EXPECT_LT(r.out.find("Q_S  "), r.out.find("Q_U  "));
  EXPECT_LT(r.out.find("Q_U  "), r.out.find("Q_F  "));
}

TEST(ScoreCli, StdinOverridesExplicitAndOut) {
  std::ifstream in(kFig1);
  std::stringstream text;
  text << in.rdbuf();
  const CliResult r = RunCli("score - --cone exact --force-bound magnitude", text.str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["source"], "<stdin>");
  EXPECT_EQ(j["conventions"]["cone"]["model"], "exact");
  EXPECT_EQ(j["conventions"]["force_bound"], "magnitude");
  EXPECT_EQ(j["measures"]["Q_F"]["relative_tolerance"], 1e-6);
  EXPECT_GT(j["measures"]["Q_F"]["rounding_allowance"].get<double>(), 0.0);  // δ of the certified bounds
  // --explicit adds the reference method, which agrees.
  const CliResult e = RunCli("score --explicit --edges 4 '" + kFig1 + "'");
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const json je = json::parse(e.out);
  for (const char* q : {"Q_S", "Q_U", "Q_F"}) {
    EXPECT_NEAR(je["measures"][q]["explicit"]["value"].get<double>(),
                je["measures"][q]["value"].get<double>(), 1e-9);
  }
  // --out writes the file and nothing to stdout.
  const std::string out = test_support::ScratchDir() + "score_out.json";
  const CliResult o = RunCli("score --out '" + out + "' '" + kFig1 + "'");
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(o.out.empty());
  EXPECT_TRUE(ReadJson(out).contains("measures"));
  std::remove(out.c_str());
}

TEST(ScoreCli, BadInputIsExitTwoWithTheFieldNamedAndNothingOnStdout) {
  json doc = ValidDoc();
  doc["contacts"][1]["friction"] = -0.5;
  CliResult r = RunCli("score -", doc.dump());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_NE(r.err.find("contacts[1].friction"), std::string::npos) << r.err;
  r = RunCli("score -", "{\"contacts\": [");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("not valid JSON"), std::string::npos) << r.err;
  r = RunCli("score /nonexistent/grasp.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/grasp.json"), std::string::npos) << r.err;
  r = RunCli("score --edges 2 '" + kFig1 + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
}

// Every bad-input case of the issue, with its message.
TEST(GraspJson, BadInputMessagesNameFieldAndContact) {
  json d;
  d = ValidDoc();
  d.erase("contacts");
  ExpectParseError(d, {"contacts", "missing"});
  d = ValidDoc();
  d["contacts"] = json::array();
  ExpectParseError(d, {"contacts", "non-empty"});
  d = ValidDoc();
  d["contacts"][2].erase("friction");
  ExpectParseError(d, {"contacts[2].friction", "missing"});
  d = ValidDoc();
  d["contacts"][0].erase("normal");
  ExpectParseError(d, {"contacts[0].normal", "missing"});
  d = ValidDoc();
  d["contacts"][1]["position"] = "here";
  ExpectParseError(d, {"contacts[1].position", "array of 3 numbers", "string"});
  d = ValidDoc();
  d["contacts"][1]["position"] = {0.1, "x", 0.0};
  ExpectParseError(d, {"contacts[1].position[1]", "expected a number"});
  d = ValidDoc();
  d["contacts"][1]["position"] = {0.1, 0.2};
  ExpectParseError(d, {"contacts[1].position", "3 numbers"});
  d = ValidDoc();
  d["contacts"][0]["friction"] = true;
  ExpectParseError(d, {"contacts[0].friction", "expected a number", "boolean"});
  d = ValidDoc();
  d["contacts"][0]["friction"] = nullptr;
  ExpectParseError(d, {"contacts[0].friction", "expected a number", "null"});
  // NaN/Inf: JSON text has no NaN literal and 1e999 overflows, both rejected when reading the text;
  // documents built in code (e.g. by the planner) may hold them and are rejected field by field.
  d = ValidDoc();
  d["contacts"][1]["position"][0] = std::numeric_limits<double>::infinity();
  ExpectParseError(d, {"contacts[1].position[0]", "finite", "inf"});
  d = ValidDoc();
  d["contacts"][0]["friction"] = std::numeric_limits<double>::quiet_NaN();
  ExpectParseError(d, {"contacts[0].friction", "finite", "nan"});
  d = ValidDoc();
  d["torque_radius"] = std::numeric_limits<double>::infinity();
  ExpectParseError(d, {"torque_radius", "finite"});
  for (const char* text : {R"({"contacts": [{"position": [NaN, 0, 0]}]})",
                           R"({"contacts": [{"position": [1e999, 0, 0]}]})"}) {
    try {
      app::ParseJsonText(text, "t.json");
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("t.json: not valid JSON"), std::string::npos)
          << e.what();
    }
  }
  d = ValidDoc();
  d["contacts"][1]["normal"] = {0, 0, 0};
  ExpectParseError(d, {"contacts[1].normal", "zero length"});
  d = ValidDoc();
  d["contacts"][1]["tangent"] = {2, 0, 0};
  ExpectParseError(d, {"contacts[1].tangent", "parallel"});
  d = ValidDoc();
  d["contacts"][2]["friction"] = -0.1;
  ExpectParseError(d, {"contacts[2].friction", ">= 0", "-0.1"});
  d = ValidDoc();
  d["contacts"][0]["max_force"] = -3;
  ExpectParseError(d, {"contacts[0].max_force", ">= 0", "-3"});
  d = ValidDoc();
  d["contacts"][0]["torsional_friction"] = -0.01;
  ExpectParseError(d, {"contacts[0].torsional_friction", ">= 0"});
  d = ValidDoc();
  d["contacts"][0]["model"] = "soft_finger";
  ExpectParseError(d, {"contacts[0].torsional_friction", "soft_finger"});
  d = ValidDoc();
  d["contacts"][0]["model"] = "sticky";
  ExpectParseError(d, {"contacts[0].model", "sticky"});
  d = ValidDoc();
  d["contacts"][0]["frcition"] = 0.5;
  ExpectParseError(d, {"contacts[0].frcition", "unknown field"});
  d = ValidDoc();
  d["torque_raduis"] = 0.05;
  ExpectParseError(d, {"torque_raduis", "unknown field", "torque_radius"});
  // Matrix shapes.
  d = ValidDoc();
  d["actuation"] = {{1, 0}, {0, 1}};
  ExpectParseError(d, {"actuation", "3 columns", "2 x 2"});
  d = ValidDoc();
  d["actuation"] = {{1, 0, 0}, {0, 1}};
  ExpectParseError(d, {"actuation[1]", "2 entries", "row 0 has 3"});
  d = ValidDoc();
  d["actuation"] = {{1, 0, 0}, {0, 1, -1}};
  ExpectParseError(d, {"actuation[1][2]", ">= 0", "-1"});
  d = ValidDoc();
  d["actuation"] = {{1, 0, 0}, {0, 0, 1}};
  ExpectParseError(d, {"actuation", "contact 1", "no actuator"});
  d = ValidDoc();
  d["actuation"] = json::array();
  ExpectParseError(d, {"actuation", "non-empty"});
  // Other fields.
  d = ValidDoc();
  d["torque_radius"] = 0;
  ExpectParseError(d, {"torque_radius", "> 0"});
  d = ValidDoc();
  d["reference_point"] = {0, 0};
  ExpectParseError(d, {"reference_point", "3 numbers"});
  d = ValidDoc();
  d["cone"] = {{"model", "pyramid"}};
  ExpectParseError(d, {"cone.model", "pyramid"});
  d = ValidDoc();
  d["cone"] = {{"model", "linear"}, {"edges", 2}};
  ExpectParseError(d, {"cone.edges", "between 3 and 4096", "2"});
  d = ValidDoc();
  d["cone"] = {{"model", "linear"}, {"edges", 7.5}};
  ExpectParseError(d, {"cone.edges", "integer"});
  d = ValidDoc();
  d["force_bound"] = "tangential";
  ExpectParseError(d, {"force_bound", "tangential"});
  d = ValidDoc();
  d["length_unit"] = "inch";
  ExpectParseError(d, {"length_unit", "inch"});
  d = ValidDoc();
  d["joint_torque_limits"] = {1.0, 1.0};
  ExpectParseError(d, {"joint_torque_limits", "hand_jacobian"});
  d = ValidDoc();
  d["hand_jacobian"] = json::array({{0, 0}, {0, 0}});
  d["joint_torque_limits"] = {1.0, 1.0};
  ExpectParseError(d, {"hand_jacobian", "9 x 2", "2 x 2"});
  ExpectParseError(json::parse("[1, 2]"), {"expected a JSON object"});
}

TEST(GraspJson, DefaultsSoftFingersAndLabels) {
  json d = ValidDoc();
  d["contacts"][2]["torsional_friction"] = 0.01;
  const app::ParsedGrasp p = app::ParseGraspDocument(d, "t");
  const quality::Grasp& g = p.grasp;
  EXPECT_EQ(g.contacts[0].max_force, 2.0);
  EXPECT_EQ(g.contacts[1].max_force, 1.0);  // default
  EXPECT_EQ(p.max_force_source[1], app::MaxForceSource::kDefault);
  EXPECT_EQ(g.contacts[2].model, quality::ContactModel::kSoftFinger);
  EXPECT_EQ(g.contacts[2].torsional_friction, 0.01);
  EXPECT_EQ(g.contacts[1].link, "b2");
  EXPECT_EQ(g.force_bound, quality::ForceBound::kNormal);
  EXPECT_EQ(g.cone.model, quality::ConeModel::kLinear);
  EXPECT_EQ(g.cone.edges, 8);
  EXPECT_FALSE(g.reference_point.has_value());
  // Robustness fields are accepted only when the caller says another reader owns them.
  d["synergies"] = {{1.0}};
  EXPECT_THROW(app::ParseGrasp(d, "t"), InputError);
  app::GraspParseOptions o;
  o.extra_fields = app::RobustnessFieldNames();
  EXPECT_NO_THROW(app::ParseGrasp(d, "t", o));
}

TEST(GraspJson, RoundTrip) {
  json d = ValidDoc();
  d["contacts"][0]["tangent"] = {0, 0, 1};
  d["contacts"][2]["torsional_friction"] = 0.003;
  d["reference_point"] = {0.001, 0.002, 0.003};
  d["torque_radius"] = 0.04;
  d["cone"] = {{"model", "linear"}, {"edges", 6}};
  d["force_bound"] = "magnitude";
  d["object"] = {{"center_of_mass", {0, 0, 0.001}}, {"surface_radius", 0.05}};
  const quality::Grasp a = app::ParseGrasp(d, "t");
  const json again = app::GraspToJson(a);
  const quality::Grasp b = app::ParseGrasp(again, "t2");
  EXPECT_EQ(app::GraspToJson(b), again);
  for (quality::WrenchSpace s :
       {quality::WrenchSpace::kS, quality::WrenchSpace::kU, quality::WrenchSpace::kF}) {
    EXPECT_EQ(quality::ComputeEpsilon(a, s).value, quality::ComputeEpsilon(b, s).value);
  }
}

TEST(GraspJson, LengthUnitIsConvertedAtTheBoundary) {
  json si = ReadJson(kFig1);
  json mm = si;
  mm["length_unit"] = "mm";
  for (auto& c : mm["contacts"]) {
    for (auto& x : c["position"]) x = x.get<double>() * 1000.0;
  }
  const quality::Grasp a = app::ParseGrasp(si, "si");
  const quality::Grasp b = app::ParseGrasp(mm, "mm");
  EXPECT_NEAR((a.contacts[1].p_WC - b.contacts[1].p_WC).norm(), 0.0, 1e-15);
  EXPECT_NEAR(quality::ComputeEpsilon(a, quality::WrenchSpace::kF).value,
              quality::ComputeEpsilon(b, quality::WrenchSpace::kF).value, 1e-12);
  EXPECT_EQ(app::LengthToMetres(mm, "mm"), 0.001);
}

TEST(GraspJson, RealizableForcesFromHandJacobianAndTorqueLimits) {
  // Contact 0 on a one-joint finger (τ = 0.05·f_n), contacts 1 and 2 on a second finger with two
  // joints.
  json d = ValidDoc();
  d["contacts"][0].erase("max_force");
  d["contacts"][1]["finger"] = "b";
  d["contacts"][2]["finger"] = "b";
  d["hand_jacobian"] = json::parse(R"([
    [0, 0, 0], [0, 0, 0], [0, 0, 0],
    [0, 0, 0], [0, 0, 0], [0, 0, 0],
    [0, 0, 0], [0, 0, 0], [0, 0, 0]])");
  // J_0ᵀ n_0 = 0.05 on joint 0 (n_0 = −x): row x of contact 0, column 0 = −0.05.
  d["hand_jacobian"][0][0] = -0.05;
  // Contact 1 (n = +x) loads joint 1 with 0.02 per N; contact 2 (n = −y) loads joint 1 with 0.03,
  // joint 2 with 0.01.
  d["hand_jacobian"][3][1] = 0.02;
  d["hand_jacobian"][7][1] = -0.03;
  d["hand_jacobian"][7][2] = -0.01;
  d["joint_torque_limits"] = {0.5, 0.4, 1.0};
  d["contacts"][1].erase("max_force");
  {  // without force_limits a hand's limits mean statics (issue 22); max_force is then a link cap
    const app::ParsedGrasp st = app::ParseGraspDocument(d, "t");
    EXPECT_EQ(st.grasp.force_limits, quality::ForceLimitModel::kStatics);
    ASSERT_TRUE(st.grasp.statics.has_value());
    EXPECT_TRUE(std::isinf(st.grasp.statics->contact_caps[1]));
    EXPECT_EQ(st.max_force_source[1], app::MaxForceSource::kStaticsNone);
  }
  d["force_limits"] = "paper";  // Sec. III-C exactly (the default with a hand is statics)
  const app::ParsedGrasp p = app::ParseGraspDocument(d, "t");
  EXPECT_NEAR(p.grasp.contacts[0].max_force, 0.5 / 0.05, 1e-12);
  EXPECT_EQ(p.max_force_source[0], app::MaxForceSource::kRealizable);
  // Finger b together: τ1 = 0.05, τ2 = 0.01 → s = min(0.4/0.05, 1/0.01) = 8.
  EXPECT_NEAR(p.grasp.contacts[1].max_force, 8.0, 1e-12);
  EXPECT_NEAR(p.grasp.contacts[2].max_force, 8.0, 1e-12);
  const json contacts = app::ContactsToJson(p);
  EXPECT_EQ(contacts[1]["max_force_source"], "realizable");
  EXPECT_EQ(contacts[1]["limiting_joint"], 1);
  // An unbounded realizable force without max_force is an error naming the contact.
  d["hand_jacobian"][0][0] = 0.0;
  ExpectParseError(d, {"contacts[0].max_force", "realizable"});
}

TEST(GraspJson, ForceLimitsStaticsParsesAndRoundTrips) {
  json d = ValidDoc();
  d["hand_jacobian"] = json::array();
  for (int r = 0; r < 9; ++r) d["hand_jacobian"].push_back({0.01 * (r % 3 + 1), -0.02 * (r % 2), 0.015});
  d["joint_torque_limits"] = json::array({0.5, nullptr, 1.0});
  d["contacts"][1].erase("max_force");
  d["force_limits"] = "statics";
  const app::ParsedGrasp p = app::ParseGraspDocument(d, "t");
  ASSERT_TRUE(p.grasp.statics.has_value());
  EXPECT_EQ(p.grasp.force_limits, quality::ForceLimitModel::kStatics);
  EXPECT_TRUE(std::isinf(p.grasp.statics->joint_torque_limits[1]));
  EXPECT_EQ(p.max_force_source[0], app::MaxForceSource::kStaticsCap);
  EXPECT_EQ(p.max_force_source[1], app::MaxForceSource::kStaticsNone);
  EXPECT_TRUE(std::isinf(p.grasp.statics->contact_caps[1]));
  EXPECT_EQ(app::ConventionsToJson(quality::ResolveConventions(p.grasp))["force_limits"], "statics");
  // GraspToJson writes the statics back, so the file re-parses to the same limits.
  const app::ParsedGrasp q = app::ParseGraspDocument(app::GraspToJson(p.grasp), "t2");
  ASSERT_TRUE(q.grasp.statics.has_value());
  EXPECT_EQ(q.grasp.statics->contact_caps, p.grasp.statics->contact_caps);
  EXPECT_EQ(q.grasp.statics->jacobians[2], p.grasp.statics->jacobians[2]);
  // Bad input names the field and the expected shape.
  json bad = d;
  bad["force_limits"] = "joints";
  ExpectParseError(bad, {"force_limits", "joints"});
  bad = d;
  bad["actuator_transmission"] = json::array({{1.0}, {1.0}});
  ExpectParseError(bad, {"actuator_transmission", "n_q = 3 rows", "2 x 1"});
  bad = d;
  bad["actuator_transmission"] = json::array({{1.0}, {1.0}, {0.5}});
  bad["actuator_effort_limits"] = json::array({1.0, 2.0});
  ExpectParseError(bad, {"actuator_effort_limits", "expected 1 entries"});
  json no_hand = ValidDoc();
  no_hand["force_limits"] = "statics";
  ExpectParseError(no_hand, {"force_limits", "hand_jacobian"});
}

TEST(GraspJson, SchemaListsExactlyTheFieldsTheParserReads) {
  const json schema = ReadJson(std::string(GRASPQ_DATA_DIR) + "/../docs/formats/grasp.schema.json");
  std::set<std::string> top, expected;
  for (auto it = schema["properties"].begin(); it != schema["properties"].end(); ++it)
    top.insert(it.key());
  for (const std::string& f : app::GraspFieldNames()) expected.insert(f);
  for (const std::string& f : app::RobustnessFieldNames()) expected.insert(f);
  EXPECT_EQ(top, expected);
  std::set<std::string> contact,
      expected_contact(app::ContactFieldNames().begin(), app::ContactFieldNames().end());
  for (auto it = schema["$defs"]["contact"]["properties"].begin();
       it != schema["$defs"]["contact"]["properties"].end(); ++it) {
    contact.insert(it.key());
  }
  EXPECT_EQ(contact, expected_contact);
  EXPECT_EQ(schema["$defs"]["contact"]["required"],
            json::parse(R"(["position", "normal", "friction"])"));
}

TEST(GraspJson, BundledGraspsParseAndScore) {
  const std::string dir = std::string(GRASPQ_DATA_DIR) + "/grasps";
  DIR* d = opendir(dir.c_str());
  ASSERT_NE(d, nullptr);
  int count = 0;
  while (dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.size() < 5 || name.substr(name.size() - 5) != ".json") continue;
    ++count;
    const quality::Grasp g = app::ParseGrasp(ReadJson(dir + "/" + name), name);
    const quality::EpsilonResult r = quality::ComputeEpsilon(g, quality::WrenchSpace::kF);
    EXPECT_NE(r.status, quality::EpsilonStatus::kUndecided) << name;
  }
  closedir(d);
  EXPECT_GE(count, 3);
}

}  // namespace
}  // namespace graspq::testing
