// `graspq rank CANDIDATES.json`: scores many candidate grasps — contact sets (as for `graspq score`) or
// hand configurations (hand + wrist pose + joints / pre-shape activation + object, closed and scored as
// the planner does) — in parallel, and writes the ranked list as JSON and CSV with every measure and
// status. Format: docs/formats/candidates.md.
//
// Contact sets are parsed with apps/io/grasp_json.h and scored as `graspq score` does: PCR / PGR through
// the shared AddRobustnessMeasures (apps/io/robustness_json.h); Q_S / Q_F / Q_U with the same library calls
// and options as score.cc (which keeps that code private, so the few calls are repeated here);
// tests/apps/rank_cli_test.cc checks that every number is identical to `graspq score`'s.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/experiments/csv.h"
#include "graspq/experiments/hand_candidates.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/planner/parallel.h"
#include "graspq/planner/planner.h"
#include "graspq/planner/selection.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/wrench_space.h"
#include "io/grasp_json.h"
#include "io/output.h"
#include "io/robustness_json.h"

namespace graspq::app {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kAllMeasures = {"Q_S", "Q_F", "Q_U", "PCR", "PGR"};

struct RankArgs {
  std::string candidates;
  std::string measures = "Q_S,Q_F,Q_U,PCR,PGR";
  std::string sort_by = "Q_F";
  std::string out_prefix, out_json, out_csv;
  int threads = 0;
  bool quiet = false;
  OutputFormat format = OutputFormat::kJson;
  int top = 20;  // rows shown by --format table
  // Contact sets: the same overrides as `graspq score`.
  std::string cone, force_bound;
  int edges = 0;
  double tolerance = -1.0;
  int max_queries = 20000;
  // PCR / PGR options shared with `graspq score` (apps/io/robustness_json.h).
  RobustnessCliOptions robustness;
  // Hand configurations.
  double friction = 0.5;
};

/// The top-level fields of a grasp document that the robustness parser owns (the list score.cc passes;
/// "hand_jacobian" is shared: grasp_json reads it for realizable force bounds, robustness_json for PCR/PGR).
const std::vector<std::string>& RobustnessFields() {
  static const std::vector<std::string> fields{
      "synergies",       "activated_synergies", "joint_stiffness", "contact_stiffness", "min_force",
      "external_wrench", "pcr_method",          "bicchi_k",        "pgr_budget"};
  return fields;
}

/// Hand-configuration fields of a candidate (and of "defaults").
const std::vector<std::string>& HandFields() {
  static const std::vector<std::string> fields{
      "hand",  "sidecar", "object", "object_scale", "object_pose", "table_height", "wrist_pose", "q",
      "activation", "close", "preshape", "synergies", "friction"};
  return fields;
}

// ---- small JSON readers ---------------------------------------------------------------------------------

double Number(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_number() && std::isfinite(j.get<double>()), where, ": expected a finite number, got ",
                      j.dump());
  return j.get<double>();
}

std::vector<double> Numbers(const json& j, const std::string& where, std::size_t size = 0) {
  GRASPQ_THROW_UNLESS(j.is_array(), where, ": expected a list of numbers, got ", j.dump());
  GRASPQ_THROW_UNLESS(size == 0 || j.size() == size, where, ": expected ", size, " numbers, got ", j.size());
  std::vector<double> v;
  for (std::size_t i = 0; i < j.size(); ++i) v.push_back(Number(j[i], where + "[" + std::to_string(i) + "]"));
  return v;
}

/// {"position": [x,y,z], "quaternion_wxyz": [w,x,y,z]} or {"matrix": 4 rows of 4} (the form `graspq plan`
/// writes), lengths in m.
Eigen::Isometry3d Pose(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_object(), where, ": expected {\"position\", \"quaternion_wxyz\"} or {\"matrix\"}");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (j.contains("position") || j.contains("quaternion_wxyz")) {
    if (j.contains("position")) {
      const auto p = Numbers(j["position"], where + ".position", 3);
      X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    }
    if (j.contains("quaternion_wxyz")) {
      const auto q = Numbers(j["quaternion_wxyz"], where + ".quaternion_wxyz", 4);
      Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
      GRASPQ_THROW_UNLESS(r.norm() > 1e-9, where, ".quaternion_wxyz: zero quaternion");
      X.linear() = r.normalized().toRotationMatrix();
    }
    return X;
  }
  GRASPQ_THROW_UNLESS(j.contains("matrix"), where, ": expected \"position\"/\"quaternion_wxyz\" or \"matrix\"");
  const json& m = j["matrix"];
  GRASPQ_THROW_UNLESS(m.is_array() && m.size() == 4, where, ".matrix: expected 4 rows");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r) {
    const auto row = Numbers(m[static_cast<std::size_t>(r)], where + ".matrix[" + std::to_string(r) + "]", 4);
    for (int c = 0; c < 4; ++c) M(r, c) = row[static_cast<std::size_t>(c)];
  }
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  GRASPQ_THROW_UNLESS((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0, where,
                      ".matrix: the rotation block is not a rotation");
  X.linear() = R;
  X.translation() = M.topRightCorner<3, 1>();
  return X;
}

std::string ResolvePath(const std::string& path, const std::filesystem::path& base) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || experiments::IsGeneratedObjectSpec(path)) {
    return path;
  }
  return (base / path).lexically_normal().string();
}

// ---- candidates -----------------------------------------------------------------------------------------

/// A group of hand candidates that share hand, object, scene and planner options.
struct HandGroup {
  std::unique_ptr<kinematics::HandModel> hand;
  std::unique_ptr<objects::ObjectModel> object;
  planner::PlanningScene scene;
  planner::PlannerOptions options;
  std::unique_ptr<planner::PlanningContext> context;
  std::string hand_path, object_spec;
};

struct Candidate {
  std::size_t index = 0;
  json id;
  std::string kind;    // "contacts" | "hand"
  std::string where;   // "<file>: candidates[i]"
  json doc;            // contact set: the grasp document
  int group = -1;      // hand: index into groups
  experiments::HandConfiguration config;
};

struct Row {
  std::string status = "ok";
  int contacts = 0;
  std::map<std::string, json> measures;  // name -> {"value", "status", ...}
  json extra = json::object();           // kind-specific details
  double seconds = 0.0;
};

struct Loaded {
  std::vector<Candidate> candidates;
  std::deque<HandGroup> groups;
};

Loaded LoadCandidates(const RankArgs& a, const std::set<std::string>& measures) {
  const std::string source = a.candidates == "-" ? "<stdin>" : a.candidates;
  const json root = ParseJsonText(ReadFileOrStdin(a.candidates), source);
  const std::filesystem::path base =
      a.candidates == "-" ? std::filesystem::current_path() : std::filesystem::absolute(a.candidates).parent_path();
  json list, defaults = json::object();
  if (root.is_array()) {
    list = root;
  } else {
    GRASPQ_THROW_UNLESS(root.is_object() && root.contains("candidates"), source,
                        ": expected a list of candidates or an object with \"candidates\"");
    for (const auto& [k, v] : root.items()) {
      GRASPQ_THROW_UNLESS(k == "format" || k == "candidates" || k == "defaults", source, ": unknown field \"", k,
                          "\" (expected format, defaults, candidates)");
    }
    if (root.contains("format")) {
      GRASPQ_THROW_UNLESS(root["format"] == "graspq-candidates/1", source, ": format ", root["format"].dump(),
                          " is not \"graspq-candidates/1\"");
    }
    list = root["candidates"];
    if (root.contains("defaults")) {
      defaults = root["defaults"];
      GRASPQ_THROW_UNLESS(defaults.is_object(), source, ": defaults: expected an object");
      for (const auto& [k, v] : defaults.items()) {
        GRASPQ_THROW_UNLESS(std::find(HandFields().begin(), HandFields().end(), k) != HandFields().end(), source,
                            ": defaults: unknown field \"", k, "\"");
      }
    }
  }
  GRASPQ_THROW_UNLESS(list.is_array() && !list.empty(), source, ": candidates: expected a non-empty list");

  Loaded out;
  std::map<std::string, int> group_of;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = source + ": candidates[" + std::to_string(i) + "]";
    const json& c = list[i];
    GRASPQ_THROW_UNLESS(c.is_object(), where, ": expected an object");
    Candidate cand;
    cand.index = i;
    cand.where = where;
    cand.id = c.contains("id") ? c["id"] : json(i);
    GRASPQ_THROW_UNLESS(cand.id.is_string() || cand.id.is_number_integer(), where, ".id: expected a string or an integer");
    const bool is_contacts = c.contains("grasp") || c.contains("contacts");
    json h = defaults;
    for (const auto& [k, v] : c.items()) {
      if (k != "id" && k != "grasp" && !is_contacts) h[k] = v;
    }
    if (is_contacts) {
      cand.kind = "contacts";
      if (c.contains("grasp")) {
        for (const auto& [k, v] : c.items()) {
          GRASPQ_THROW_UNLESS(k == "id" || k == "grasp", where, ": unknown field \"", k,
                              "\" beside \"grasp\" (expected id, grasp)");
        }
        cand.doc = c["grasp"];
      } else {
        cand.doc = c;
        cand.doc.erase("id");
      }
      GRASPQ_THROW_UNLESS(cand.doc.is_object(), where, ".grasp: expected a grasp object");
      out.candidates.push_back(cand);
      continue;
    }
    cand.kind = "hand";
    for (const auto& [k, v] : h.items()) {
      GRASPQ_THROW_UNLESS(std::find(HandFields().begin(), HandFields().end(), k) != HandFields().end(), where,
                          ": unknown field \"", k, "\" (a contact set has \"contacts\" or \"grasp\"; a hand "
                          "configuration has hand, object, wrist_pose, q or activation, ...)");
    }
    GRASPQ_THROW_UNLESS(h.contains("hand") && h["hand"].is_string(), where, ": hand: expected a URDF path");
    GRASPQ_THROW_UNLESS(h.contains("object") && h["object"].is_string(), where, ": object: expected a mesh file or "
                        "generated object (sphere:R, box:XxYxZ, ...)");
    GRASPQ_THROW_UNLESS(h.contains("wrist_pose"), where, ": wrist_pose: missing");
    const std::string hand_path = ResolvePath(h["hand"].get<std::string>(), base);
    const std::string sidecar =
        h.contains("sidecar") ? ResolvePath(h["sidecar"].get<std::string>(), base) : std::string();
    const std::string object = ResolvePath(h["object"].get<std::string>(), base);
    const double scale = h.contains("object_scale") ? Number(h["object_scale"], where + ".object_scale") : 1.0;
    const std::string preshape = h.contains("preshape") ? h["preshape"].get<std::string>() : "auto";
    const int nz = h.contains("synergies") ? static_cast<int>(Number(h["synergies"], where + ".synergies")) : 2;
    const double mu = h.contains("friction") ? Number(h["friction"], where + ".friction") : a.friction;
    const std::string key = hand_path + "|" + sidecar + "|" + object + "|" + std::to_string(scale) + "|" +
                            (h.contains("object_pose") ? h["object_pose"].dump() : "") + "|" +
                            (h.contains("table_height") ? h["table_height"].dump() : "") + "|" + preshape + "|" +
                            std::to_string(nz) + "|" + experiments::CsvNumber(mu);
    auto it = group_of.find(key);
    if (it == group_of.end()) {
      HandGroup g;
      g.hand_path = hand_path;
      g.object_spec = object;
      kinematics::LoadOptions lo;
      lo.sidecar_path = sidecar;
      g.hand = std::make_unique<kinematics::HandModel>(kinematics::LoadHand(hand_path, lo));
      g.object = std::make_unique<objects::ObjectModel>(experiments::LoadObjectSpec(object, scale, where + ".object"));
      if (h.contains("table_height")) {
        g.scene = planner::ObjectOnTable(*g.object, Number(h["table_height"], where + ".table_height"));
      }
      if (h.contains("object_pose")) g.scene.X_WO = Pose(h["object_pose"], where + ".object_pose");
      g.options.preshape.mode = preshape;
      g.options.preshape.synergies = nz;
      g.options.scoring.friction = mu;
      if (a.robustness.pgr_max_evaluations >= 0) g.options.scoring.pgr_max_evaluations = a.robustness.pgr_max_evaluations;
      if (!a.robustness.pcr_method.empty()) {
        g.options.scoring.pcr.method = quality::ParsePcrMethod(a.robustness.pcr_method, "--pcr-method");
      }
      g.options.threads = 1;
      g.context = std::make_unique<planner::PlanningContext>(*g.hand, *g.object, g.scene, g.options);
      it = group_of.emplace(key, static_cast<int>(out.groups.size())).first;
      out.groups.push_back(std::move(g));
    }
    cand.group = it->second;
    const HandGroup& g = out.groups[static_cast<std::size_t>(cand.group)];
    cand.config.X_WH = Pose(h["wrist_pose"], where + ".wrist_pose");
    if (h.contains("close")) {
      GRASPQ_THROW_UNLESS(h["close"].is_boolean(), where, ".close: expected true or false");
      cand.config.close = h["close"].get<bool>();
    }
    GRASPQ_THROW_UNLESS(h.contains("q") != h.contains("activation"), where,
                        ": give exactly one of q (joint values) and activation (pre-shape coordinates)");
    if (h.contains("q")) {
      const json& q = h["q"];
      Eigen::VectorXd v = Eigen::VectorXd::Zero(g.hand->nq());
      if (q.is_object()) {
        v = g.hand->open_posture;
        for (const auto& [name, value] : q.items()) v[g.hand->QIndex(name)] = Number(value, where + ".q." + name);
      } else {
        const auto n = Numbers(q, where + ".q", static_cast<std::size_t>(g.hand->nq()));
        for (int k = 0; k < g.hand->nq(); ++k) v[k] = n[static_cast<std::size_t>(k)];
      }
      cand.config.q = v;
    } else {
      GRASPQ_THROW_UNLESS(cand.config.close, where, ": close = false needs q (an activation is always closed)");
      const auto n = Numbers(h["activation"], where + ".activation",
                             static_cast<std::size_t>(g.context->preshape().dimension()));
      cand.config.activation = Eigen::Map<const Eigen::VectorXd>(n.data(), static_cast<Eigen::Index>(n.size()));
    }
    out.candidates.push_back(cand);
  }
  (void)measures;
  return out;
}

// ---- scoring ---------------------------------------------------------------------------------------------

json EpsilonMeasure(const quality::EpsilonResult& r) {
  json m = QualityResultToJson(r);
  m["force_closure"] = r.status == quality::EpsilonStatus::kForceClosure;
  return m;
}

/// A contact set, with the calls and options of `graspq score`.
Row ScoreContactSet(const Candidate& c, const RankArgs& a, const std::set<std::string>& measures) {
  Row row;
  GraspParseOptions po;
  po.extra_fields = RobustnessFields();
  ParsedGrasp parsed = ParseGraspDocument(c.doc, c.where, po);
  quality::Grasp& g = parsed.grasp;
  if (a.cone == "linear") g.cone.model = quality::ConeModel::kLinear;
  if (a.cone == "exact") g.cone.model = quality::ConeModel::kExact;
  if (a.edges > 0) g.cone.edges = a.edges;
  if (a.force_bound == "normal") g.force_bound = quality::ForceBound::kNormal;
  if (a.force_bound == "magnitude") g.force_bound = quality::ForceBound::kMagnitude;
  g.cone.Validate();
  const quality::WrenchConventions conv = quality::ResolveConventions(g);
  row.contacts = static_cast<int>(g.contacts.size());
  quality::EpsilonOptions eo;
  if (a.tolerance >= 0.0) eo.relative_tolerance = a.tolerance;
  eo.max_support_queries = a.max_queries;
  for (quality::WrenchSpace space : {quality::WrenchSpace::kS, quality::WrenchSpace::kF, quality::WrenchSpace::kU}) {
    const std::string name = quality::MeasureName(space);
    if (!measures.count(name)) continue;
    if (space == quality::WrenchSpace::kU && !g.actuation) continue;  // not applicable
    row.measures[name] = EpsilonMeasure(quality::ComputeEpsilon(quality::BuildWrenchSpace(g, space), eo));
  }
  if (measures.count("PCR") || measures.count("PGR")) {
    // The same function `graspq score` uses (apps/io/robustness_json.h); PCR is always computed with PGR.
    RobustnessCliOptions cli = a.robustness;
    cli.threads = 1;  // candidates run in parallel already
    if (!measures.count("PGR")) cli.no_pgr = true;
    json robust = json::object();
    const json forces = AddRobustnessMeasures(c.doc, c.where, g.contacts, conv.reference_point, conv.torque_radius,
                                              parsed.length_to_m, cli, &robust);
    for (const auto& [k, v] : robust.items()) {
      if (measures.count(k)) row.measures[k] = v;
    }
    if (!forces.is_null()) row.extra["internal_forces_dimension"] = forces.value("dimension", 0);
  }
  row.extra["conventions"] = ConventionsToJson(conv);
  return row;
}

json Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

/// A hand configuration, closed and scored as the planner does.
Row ScoreHand(const Candidate& c, const HandGroup& g, const std::set<std::string>& measures) {
  Row row;
  const bool robustness = measures.count("PCR") || measures.count("PGR");
  const experiments::HandEvaluation e =
      experiments::EvaluateHandConfiguration(*g.context, *g.hand, *g.object, g.scene, g.options, c.config, robustness);
  row.status = e.status;
  row.contacts = static_cast<int>(e.contacts.size());
  if (e.measures) {
    const planner::GraspMeasures& m = *e.measures;
    if (measures.count("Q_S")) row.measures["Q_S"] = EpsilonMeasure(m.q_s);
    if (measures.count("Q_F")) row.measures["Q_F"] = EpsilonMeasure(m.q_f);
    if (measures.count("Q_U")) row.measures["Q_U"] = EpsilonMeasure(m.q_u);
    if (m.pcr && measures.count("PCR")) {
      row.measures["PCR"] = PcrToJson(*m.pcr, g.options.scoring.pcr, e.model->robustness.torque_scale);
    }
    if (m.pgr && measures.count("PGR")) {
      quality::PgrOptions po;
      po.pcr = g.options.scoring.pcr;
      po.max_evaluations = g.options.scoring.pgr_max_evaluations;
      row.measures["PGR"] = PgrToJson(*m.pgr, po, e.model->robustness.torque_scale);
    }
  }
  const Eigen::Quaterniond r(e.X_WH.linear());
  json contacts = json::array();
  for (std::size_t j = 0; j < e.contacts.size(); ++j) {
    const auto& hc = e.contacts[j];
    contacts.push_back({{"point", Vec(hc.p_W)},
                        {"normal", Vec(hc.n_W)},
                        {"link", g.hand->links[static_cast<std::size_t>(hc.link)].name},
                        {"finger", g.hand->FingerName(hc.link)},
                        {"max_force", e.model ? json(e.model->grasp.contacts[j].max_force) : json(nullptr)}});
  }
  row.extra = {{"hand", g.hand_path},
               {"object", g.object_spec},
               {"closing_status", e.closing_status},
               {"retreat", e.retreat},
               {"wrist_pose", {{"position", Vec(e.X_WH.translation())}, {"quaternion_wxyz", {r.w(), r.x(), r.y(), r.z()}}}},
               {"q_preshape", Vec(e.q_preshape)},
               {"q", Vec(e.q)},
               {"hand_contacts", contacts}};
  if (e.model) row.extra["actuation_rows"] = e.model->actuator_labels;
  return row;
}

// ---- output ----------------------------------------------------------------------------------------------

double SortKey(const Row& r, const std::string& measure) {
  auto it = r.measures.find(measure);
  if (it == r.measures.end() || !it->second.contains("value") || !it->second["value"].is_number()) {
    return std::nan("");
  }
  return it->second["value"].get<double>();
}

std::string MeasureStatus(const json& m) { return m.contains("status") ? m["status"].get<std::string>() : ""; }

std::string IdText(const json& id) { return id.is_string() ? id.get<std::string>() : id.dump(); }

void ProgressBar(std::ostream& err, std::size_t done, std::size_t total, double seconds) {
  const int width = 30;
  const int filled = total ? static_cast<int>(width * done / total) : width;
  err << "\r[" << std::string(static_cast<std::size_t>(filled), '#') << std::string(static_cast<std::size_t>(width - filled), ' ')
      << "] " << done << "/" << total << "  " << std::fixed << std::setprecision(1) << seconds << " s" << std::flush;
}

int RunRank(const RankArgs& a, const CommandContext& ctx) {
  std::set<std::string> measures;
  {
    std::stringstream s(a.measures);
    std::string m;
    while (std::getline(s, m, ',')) {
      GRASPQ_THROW_UNLESS(std::find(kAllMeasures.begin(), kAllMeasures.end(), m) != kAllMeasures.end(), "--measures: '",
                          m, "' is not one of Q_S, Q_F, Q_U, PCR, PGR");
      measures.insert(m);
    }
    if (a.robustness.no_pgr) measures.erase("PGR");
    GRASPQ_THROW_UNLESS(!measures.empty(), "--measures: no measure given");
  }
  GRASPQ_THROW_UNLESS(measures.count(a.sort_by), "--sort-by ", a.sort_by, " must be one of the --measures (",
                      a.measures, ")");
  const auto t0 = Clock::now();
  const Loaded loaded = LoadCandidates(a, measures);
  const std::size_t n = loaded.candidates.size();
  std::vector<Row> rows(n);
  const int threads = planner::ResolveThreads(a.threads);
  const bool bar = ctx.err_is_tty && !a.quiet;
  const std::size_t block = std::max<std::size_t>(static_cast<std::size_t>(threads) * 4, 8);
  for (std::size_t start = 0; start < n; start += block) {
    const std::size_t count = std::min(block, n - start);
    planner::ParallelFor(count, threads, [&](std::size_t k, int) {
      const Candidate& c = loaded.candidates[start + k];
      const auto tc = Clock::now();
      Row r = c.kind == "contacts" ? ScoreContactSet(c, a, measures)
                                   : ScoreHand(c, loaded.groups[static_cast<std::size_t>(c.group)], measures);
      r.seconds = std::chrono::duration<double>(Clock::now() - tc).count();
      rows[start + k] = std::move(r);
    });
    if (bar) ProgressBar(*ctx.err, start + count, n, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  if (bar) *ctx.err << "\n";

  std::vector<double> keys;
  for (const Row& r : rows) keys.push_back(SortKey(r, a.sort_by));
  const std::vector<std::size_t> order = planner::RankByScore(keys);  // decreasing, ties by index, NaN last

  std::vector<std::string> columns;  // measure order as in kAllMeasures
  for (const auto& m : kAllMeasures) {
    if (measures.count(m)) columns.push_back(m);
  }
  json list = json::array();
  std::string csv;
  {
    std::vector<std::string> header = {"rank", "index", "id", "kind", "status", "contacts"};
    for (const auto& m : columns) {
      header.push_back(m);
      header.push_back(m + "_status");
    }
    header.push_back("seconds");
    csv = experiments::CsvLine(header);
  }
  for (std::size_t r = 0; r < order.size(); ++r) {
    const std::size_t i = order[r];
    const Candidate& c = loaded.candidates[i];
    const Row& row = rows[i];
    json m = json::object();
    for (const auto& [k, v] : row.measures) m[k] = v;
    json item = {{"rank", r + 1},     {"index", c.index}, {"id", c.id},      {"kind", c.kind},
                 {"status", row.status}, {"contacts", row.contacts}, {"measures", m}, {"seconds", row.seconds}};
    for (const auto& [k, v] : row.extra.items()) item[k] = v;
    list.push_back(item);
    std::vector<std::string> fields = {std::to_string(r + 1), std::to_string(c.index), IdText(c.id), c.kind, row.status,
                                       std::to_string(row.contacts)};
    for (const auto& name : columns) {
      auto it = row.measures.find(name);
      if (it == row.measures.end()) {
        fields.push_back("");
        fields.push_back("not_applicable");
      } else {
        fields.push_back(it->second.contains("value") && it->second["value"].is_number()
                             ? experiments::CsvNumber(it->second["value"].get<double>())
                             : "");
        fields.push_back(MeasureStatus(it->second));
      }
    }
    fields.push_back(experiments::CsvNumber(row.seconds));
    csv += experiments::CsvLine(fields);
  }
  std::size_t hand_count = 0;
  for (const auto& c : loaded.candidates) hand_count += c.kind == "hand";
  json doc = {{"graspq", {{"version", kVersion}, {"command", "rank"}}},
              {"source", a.candidates},
              {"sort_by", a.sort_by},
              {"order", "decreasing " + a.sort_by + "; ties by input index; candidates without it last"},
              {"measures", columns},
              {"counts", {{"candidates", n}, {"contact_sets", n - hand_count}, {"hand_configurations", hand_count}}},
              {"threads", threads},
              {"conventions",
               {{"units", {{"length", "m"}, {"force", "N"}, {"Q", "N (moments divided by the torque radius)"}}},
                {"contact_sets", "as graspq score: the file's conventions (docs/formats/grasp.md) and the --cone, "
                                 "--edges, --force-bound overrides"},
                {"hand_configurations",
                 "as graspq plan: closing model, realizable force bounds, reference point = object centre of mass, "
                 "torque radius = object torque radius (docs/planner.md)"}}},
              {"seconds", std::chrono::duration<double>(Clock::now() - t0).count()},
              {"candidates", list}};
  const std::string text = doc.dump(2) + "\n";
  const std::string json_path = !a.out_json.empty() ? a.out_json : (a.out_prefix.empty() ? "" : a.out_prefix + ".json");
  const std::string csv_path = !a.out_csv.empty() ? a.out_csv : (a.out_prefix.empty() ? "" : a.out_prefix + ".csv");
  for (const std::string& out : {json_path, csv_path}) {
    std::error_code ec;
    GRASPQ_THROW_UNLESS(out.empty() || a.candidates == "-" || !std::filesystem::equivalent(out, a.candidates, ec),
                        "output file '", out, "' is the candidates file itself; choose another --out");
  }
  if (!json_path.empty()) WriteFileAtomically(json_path, text);
  if (!csv_path.empty()) WriteFileAtomically(csv_path, csv);
  if (a.format == OutputFormat::kJson) {
    *ctx.out << text;
  } else {
    std::ostringstream t;
    t << "graspq rank  " << a.candidates << ": " << n << " candidates, sorted by " << a.sort_by << "\n\n";
    t << std::left << std::setw(6) << "rank" << std::setw(8) << "index" << std::setw(16) << "id" << std::setw(10)
      << "kind" << std::setw(20) << "status";
    for (const auto& m : columns) t << std::setw(12) << m;
    t << "\n";
    for (std::size_t r = 0; r < order.size() && static_cast<int>(r) < a.top; ++r) {
      const std::size_t i = order[r];
      t << std::left << std::setw(6) << r + 1 << std::setw(8) << i << std::setw(16)
        << IdText(loaded.candidates[i].id).substr(0, 15) << std::setw(10) << loaded.candidates[i].kind << std::setw(20)
        << rows[i].status;
      for (const auto& m : columns) {
        const double v = SortKey(rows[i], m);
        std::ostringstream cell;
        if (std::isnan(v)) {
          cell << "-";
        } else {
          cell << std::setprecision(5) << v;
        }
        t << std::setw(12) << cell.str();
      }
      t << "\n";
    }
    if (static_cast<int>(order.size()) > a.top) t << "... (" << order.size() - a.top << " more; --top N)\n";
    *ctx.out << t.str();
  }
  return 0;
}

}  // namespace

void RegisterRankCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand(
      "rank",
      "Score and rank many candidate grasps (contact sets or hand configurations) with every measure, in "
      "parallel; ranked list as JSON and CSV (docs/formats/candidates.md)");
  auto a = std::make_shared<RankArgs>();
  cmd->add_option("candidates", a->candidates, "Candidates JSON file (docs/formats/candidates.md), or - for stdin")
      ->required();
  cmd->add_option("--measures", a->measures, "Comma list of Q_S, Q_F, Q_U, PCR, PGR (default all)");
  cmd->add_option("--sort-by", a->sort_by, "Measure to rank by, decreasing (default Q_F)");
  cmd->add_option("--out", a->out_prefix, "Write PREFIX.json and PREFIX.csv (atomically)");
  cmd->add_option("--out-json", a->out_json, "Write the ranked list as JSON to this file");
  cmd->add_option("--out-csv", a->out_csv, "Write the ranked list as CSV to this file");
  cmd->add_option("--threads", a->threads, "Worker threads (0 = all cores; the output does not depend on it)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", a->quiet, "No progress bar");
  cmd->add_option("--top", a->top, "Rows shown by --format table (default 20)")->check(CLI::PositiveNumber);
  cmd->add_option("--cone", a->cone, "Contact sets: override the friction-cone model (linear or exact)")
      ->check(CLI::IsMember({"linear", "exact"}));
  cmd->add_option("--edges", a->edges, "Contact sets: override the linear-cone edges (3..4096)")->check(CLI::Range(3, 4096));
  cmd->add_option("--force-bound", a->force_bound, "Contact sets: override the force bound (normal or magnitude)")
      ->check(CLI::IsMember({"normal", "magnitude"}));
  cmd->add_option("--tolerance", a->tolerance, "Relative tolerance of Q (default 1e-9 linear, 1e-6 exact cones)")
      ->check(CLI::Range(0.0, 0.999999));
  cmd->add_option("--max-queries", a->max_queries, "Support-query budget per measure (default 20000)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--friction", a->friction, "Hand configurations: friction coefficient unless the file gives one")
      ->check(CLI::NonNegativeNumber);
  // --pcr-method, --pgr-max-evaluations, --pgr-time-limit, --pgr-threads, --no-pgr (as `graspq score`); for hand
  // configurations the PGR budget defaults to the planner's (400 evaluations).
  AddRobustnessOptions(*cmd, &a->robustness);
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() { *selected = [a](const CommandContext& ctx) { return RunRank(*a, ctx); }; });
}

}  // namespace graspq::app
