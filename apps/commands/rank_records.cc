#include "commands/rank_records.h"

#include <chrono>
#include <cmath>

#include "commands/object_options.h"
#include "graspq/experiments/csv.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/wrench_space.h"
#include "io/grasp_json.h"
#include "io/plan_json.h"
#include "io/reproducer.h"
#include "io/uncertainty_json.h"

namespace graspq::app {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

json EpsilonMeasure(const quality::EpsilonResult& r) {
  json m = QualityResultToJson(r);
  m["force_closure"] = r.status == quality::EpsilonStatus::kForceClosure;
  return m;
}

json Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

/// The grasp document with the command-line overrides applied (what is actually scored).
json EffectiveGraspDocument(const Candidate& c, const RankScoring& s) {
  json doc = c.doc;
  if (!s.cone.empty()) {
    json cone = doc.contains("cone") && doc["cone"].is_object() ? doc["cone"] : json::object();
    cone["model"] = s.cone;
    doc["cone"] = cone;
  }
  if (s.edges > 0) {
    json cone = doc.contains("cone") && doc["cone"].is_object() ? doc["cone"] : json::object();
    if (!cone.contains("model")) cone["model"] = "linear";
    cone["edges"] = s.edges;
    doc["cone"] = cone;
  }
  if (!s.force_bound.empty()) doc["force_bound"] = s.force_bound;
  return doc;
}

/// A contact set, with the calls and options of `graspq score` (score.cc keeps its code private, so the
/// few calls are repeated here; tests/apps/rank_cli_test.cc checks every number against `graspq score`).
void ScoreContactSet(const Candidate& c, const RankScoring& s, json* item) {
  GraspParseOptions po;
  po.extra_fields = RobustnessFieldNames();
  ParsedGrasp parsed = ParseGraspDocument(c.doc, c.where, po);
  quality::Grasp& g = parsed.grasp;
  if (s.cone == "linear") g.cone.model = quality::ConeModel::kLinear;
  if (s.cone == "exact") g.cone.model = quality::ConeModel::kExact;
  if (s.edges > 0) g.cone.edges = s.edges;
  if (s.force_bound == "normal") g.force_bound = quality::ForceBound::kNormal;
  if (s.force_bound == "magnitude") g.force_bound = quality::ForceBound::kMagnitude;
  g.cone.Validate();
  InjectFailureIfContacts(s.test_fail_contacts, g.contacts.size());
  const quality::WrenchConventions conv = quality::ResolveConventions(g);
  (*item)["contacts"] = g.contacts.size();
  quality::EpsilonOptions eo;
  if (s.tolerance >= 0.0) eo.relative_tolerance = s.tolerance;
  eo.max_support_queries = s.max_queries;
  json measures = json::object();
  const std::optional<UncertaintySpec> uncertainty = ParseUncertainty(c.doc, c.where, parsed.length_to_m);
  for (quality::WrenchSpace space : {quality::WrenchSpace::kS, quality::WrenchSpace::kF, quality::WrenchSpace::kU}) {
    const std::string name = quality::MeasureName(space);
    if (!s.measures.count(name)) continue;
    if (space == quality::WrenchSpace::kU && !g.actuation) continue;  // not applicable
    measures[name] = EpsilonMeasure(quality::ComputeEpsilon(quality::BuildWrenchSpace(g, space), eo));
    if (uncertainty) measures[name]["worst_case"] = WorstCaseMeasure(g, space, *uncertainty, eo);
  }
  if (s.measures.count("PCR") || s.measures.count("PGR")) {
    // The same function `graspq score` uses (apps/io/robustness_json.h); PCR is always computed with PGR.
    RobustnessCliOptions cli = s.robustness;
    cli.threads = 1;  // candidates run in parallel already
    if (!s.measures.count("PGR")) cli.no_pgr = true;
    json robust = json::object();
    const json forces = AddRobustnessMeasures(c.doc, c.where, g.contacts, conv.reference_point, conv.torque_radius,
                                              parsed.length_to_m, cli, &robust);
    for (const auto& [k, v] : robust.items()) {
      if (s.measures.count(k)) measures[k] = v;
    }
    if (!forces.is_null()) (*item)["internal_forces_dimension"] = forces.value("dimension", 0);
  }
  (*item)["measures"] = measures;
  (*item)["conventions"] = ConventionsToJson(conv);
}

/// A hand configuration, closed and scored as the planner does.
void ScoreHand(const Candidate& c, const RankScoring& s, json* item) {
  const HandGroup& g = *c.group;
  const bool robustness = s.measures.count("PCR") || s.measures.count("PGR");
  const experiments::HandEvaluation e =
      experiments::EvaluateHandConfiguration(*g.context, *g.hand, *g.object, g.scene, g.options, c.config, robustness);
  (*item)["status"] = e.status;
  (*item)["contacts"] = e.contacts.size();
  json measures = json::object();
  if (e.measures) {
    const planner::GraspMeasures& m = *e.measures;
    if (s.measures.count("Q_S")) measures["Q_S"] = EpsilonMeasure(m.q_s);
    if (s.measures.count("Q_F")) measures["Q_F"] = EpsilonMeasure(m.q_f);
    if (s.measures.count("Q_U")) measures["Q_U"] = EpsilonMeasure(m.q_u);
    if (m.pcr && s.measures.count("PCR")) {
      measures["PCR"] = PcrToJson(*m.pcr, g.options.scoring.pcr, e.model->robustness.torque_scale);
    }
    if (m.pgr && s.measures.count("PGR")) {
      quality::PgrOptions po;
      po.pcr = g.options.scoring.pcr;
      po.max_evaluations = g.options.scoring.pgr_max_evaluations;
      measures["PGR"] = PgrToJson(*m.pgr, po, e.model->robustness.torque_scale);
    }
  }
  (*item)["measures"] = measures;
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
  (*item)["hand"] = g.hand_path;
  (*item)["sidecar"] = g.hand->sidecar_path;
  (*item)["object"] = g.object_spec;
  (*item)["object_scale"] = g.object_scale;
  (*item)["object_repair_mode"] = g.repair_mode;
  (*item)["obstacles"] = ObstaclesJson(g.scene.obstacles);
  (*item)["friction"] = g.options.scoring.friction;
  if (g.object->report().repair.surface != objects::SurfaceSource::kInput) {
    // The surface the evaluation used, when it is not the file as given (repaired or alpha-wrap proxy).
    (*item)["object_repair"] = ObjectRepairJson(*g.object);
  }
  (*item)["closing_status"] = e.closing_status;
  (*item)["retreat"] = e.retreat;
  (*item)["wrist_pose"] = {{"position", Vec(e.X_WH.translation())}, {"quaternion_wxyz", {r.w(), r.x(), r.y(), r.z()}},
                         {"quaternion_xyzw", {r.x(), r.y(), r.z(), r.w()}}};
  {
    const Eigen::Quaterniond r_WO(g.scene.X_WO.linear());
    (*item)["X_WO"] = {{"position", Vec(g.scene.X_WO.translation())},
                       {"quaternion_wxyz", {r_WO.w(), r_WO.x(), r_WO.y(), r_WO.z()}},
                       {"quaternion_xyzw", {r_WO.x(), r_WO.y(), r_WO.z(), r_WO.w()}}};
  }
  (*item)["q_preshape"] = Vec(e.q_preshape);
  (*item)["q"] = Vec(e.q);
  (*item)["hand_contacts"] = contacts;
  if (e.model) (*item)["actuation_rows"] = e.model->actuator_labels;
}

json BaseRecord(const Candidate& c) {
  json item = {{"index", c.index}, {"id", c.id}, {"kind", c.kind}, {"status", "ok"}, {"contacts", 0},
               {"measures", json::object()}, {"seconds", 0.0}};
  if (c.line > 0) item["line"] = c.line;
  return item;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

}  // namespace

const std::vector<std::string>& RankMeasureNames() {
  static const std::vector<std::string> names = {"Q_S", "Q_F", "Q_U", "PCR", "PGR"};
  return names;
}

json ScoreCandidate(const Candidate& c, const RankScoring& s) {
  const auto t0 = Clock::now();
  json item = BaseRecord(c);
  if (c.kind == "contacts") {
    ScoreContactSet(c, s, &item);
  } else {
    ScoreHand(c, s, &item);
  }
  item["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  return item;
}

json InvalidRecord(const Candidate& c) {
  json item = BaseRecord(c);
  item["status"] = "invalid_input";
  item["error"] = c.error;
  return item;
}

json FailureRecord(const Candidate& c, const std::string& message, const std::string& reproducer,
                   const RankScoring& s) {
  json item = BaseRecord(c);
  item["status"] = "numerical_failure";
  item["error"] = message;
  if (!reproducer.empty()) {
    item["reproducer"] = reproducer;
    item["reproduce"] = ReproduceCommand(c, reproducer, s);
  }
  return item;
}

std::string WriteReproducer(const Candidate& c, const RankScoring& s, const std::string& dir) {
  json doc;
  try {
    if (c.kind == "contacts") {
      doc = EffectiveGraspDocument(c, s);
    } else {
      json cand = c.doc;
      cand["id"] = c.id;
      doc = {{"format", "graspq-candidates/1"}, {"candidates", json::array({cand})}};
    }
  } catch (const std::exception&) {
    return std::string();
  }
  return WriteReproducerFile(doc, dir, "candidate_" + std::to_string(c.index) +
                                           (c.kind == "contacts" ? ".grasp.json" : ".candidates.json"));
}

std::string ReproduceCommand(const Candidate& c, const std::string& reproducer, const RankScoring& s) {
  std::string cmd = (c.kind == "contacts" ? "graspq score " : "graspq rank ") + Quote(reproducer);
  if (s.tolerance >= 0.0) cmd += " --tolerance " + experiments::CsvNumber(s.tolerance);
  cmd += " --max-queries " + std::to_string(s.max_queries);
  if (!s.robustness.pcr_method.empty()) cmd += " --pcr-method " + s.robustness.pcr_method;
  if (s.robustness.pgr_max_evaluations >= 0) {
    cmd += " --pgr-max-evaluations " + std::to_string(s.robustness.pgr_max_evaluations);
  }
  if (!s.measures.count("PGR")) cmd += " --no-pgr";
  return cmd;
}

std::string WorstCaseBase(const std::string& measure) {
  const std::string suffix = kWorstCaseSuffix;
  if (measure.size() <= suffix.size() || measure.compare(measure.size() - suffix.size(), suffix.size(), suffix) != 0) {
    return "";
  }
  return measure.substr(0, measure.size() - suffix.size());
}

double RecordScore(const json& record, const std::string& measure) {
  const auto m = record.find("measures");
  if (m == record.end() || !m->is_object()) return std::nan("");
  // "<Q>_worst": the certified worst case under the candidate's contact uncertainty (its lower bound).
  const std::string base = WorstCaseBase(measure);
  const bool worst = !base.empty();
  const auto it = m->find(worst ? base : measure);
  if (it == m->end() || !it->is_object()) return std::nan("");
  const json* holder = &*it;
  if (worst) {
    const auto w = it->find("worst_case");
    if (w == it->end() || !w->is_object()) return std::nan("");
    holder = &*w;
  }
  const auto v = holder->find(worst ? "lower" : "value");
  return v != holder->end() && v->is_number() ? v->get<double>() : std::nan("");
}

std::vector<std::string> RecordCsvHeader(const std::vector<std::string>& columns, bool ranked) {
  std::vector<std::string> header;
  if (ranked) header.push_back("rank");
  for (const char* f : {"index", "id", "kind", "status", "contacts"}) header.push_back(f);
  for (const auto& m : columns) {
    header.push_back(m);
    header.push_back(m + "_status");
  }
  header.push_back("seconds");
  return header;
}

std::vector<std::string> RecordCsvFields(const json& record, const std::vector<std::string>& columns, bool ranked) {
  std::vector<std::string> fields;
  if (ranked) fields.push_back(record.at("rank").dump());
  const json& id = record.at("id");
  fields.push_back(record.at("index").dump());
  fields.push_back(id.is_string() ? id.get<std::string>() : id.dump());
  fields.push_back(record.at("kind").get<std::string>());
  fields.push_back(record.at("status").get<std::string>());
  fields.push_back(record.at("contacts").dump());
  const json& measures = record.at("measures");
  for (const auto& name : columns) {
    if (!measures.contains(name)) {
      fields.push_back("");
      fields.push_back("not_applicable");
      continue;
    }
    const json& m = measures[name];
    fields.push_back(m.contains("value") && m["value"].is_number() ? experiments::CsvNumber(m["value"].get<double>())
                                                                   : "");
    fields.push_back(m.contains("status") ? m["status"].get<std::string>() : "");
  }
  fields.push_back(experiments::CsvNumber(record.at("seconds").get<double>()));
  return fields;
}

}  // namespace graspq::app
