#include "io/candidates_json.h"

#include "commands/object_options.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/experiments/csv.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/kinematics/urdf_loader.h"
#include "io/grasp_json.h"
#include "io/output.h"
#include "io/pose_json.h"

namespace graspq::app {
namespace {

using nlohmann::json;

/// Hand-configuration fields of a candidate (and of "defaults").
const std::vector<std::string>& HandFields() {
  static const std::vector<std::string> fields{
      "hand",  "sidecar", "object", "object_scale", "object_pose", "table_height", "wrist_pose", "q",
      "activation", "close", "preshape", "synergies", "friction"};
  return fields;
}

bool IsHandField(const std::string& k) {
  return std::find(HandFields().begin(), HandFields().end(), k) != HandFields().end();
}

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

std::string String(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_string(), where, ": expected a string, got ", j.dump());
  return j.get<std::string>();
}

std::string ResolvePath(const std::string& path, const std::filesystem::path& base) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || experiments::IsGeneratedObjectSpec(path)) {
    return path;
  }
  return (base / path).lexically_normal().string();
}

bool Blank(const std::string& line) {
  return std::all_of(line.begin(), line.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

}  // namespace

CandidateParser::CandidateParser(std::filesystem::path base, CandidateSettings settings)
    : base_(std::move(base)), settings_(std::move(settings)) {}

void CandidateParser::SetDefaults(const json& defaults, const std::string& where) {
  GRASPQ_THROW_UNLESS(defaults.is_object(), where, ": defaults: expected an object");
  for (const auto& [k, v] : defaults.items()) {
    GRASPQ_THROW_UNLESS(IsHandField(k), where, ": defaults: unknown field \"", k, "\"");
  }
  defaults_ = defaults;
}

const HandGroup& CandidateParser::Group(const json& h, const std::string& where) {
  const std::string hand_path = ResolvePath(String(h["hand"], where + ".hand"), base_);
  const std::string sidecar = h.contains("sidecar") ? ResolvePath(String(h["sidecar"], where + ".sidecar"), base_)
                                                    : std::string();
  const std::string object = ResolvePath(String(h["object"], where + ".object"), base_);
  const double scale = h.contains("object_scale") ? Number(h["object_scale"], where + ".object_scale") : 1.0;
  const std::string preshape = h.contains("preshape") ? String(h["preshape"], where + ".preshape") : "auto";
  const int nz = h.contains("synergies") ? static_cast<int>(Number(h["synergies"], where + ".synergies")) : 2;
  const double mu = h.contains("friction") ? Number(h["friction"], where + ".friction") : settings_.friction;
  const std::string key = hand_path + "|" + sidecar + "|" + object + "|" + std::to_string(scale) + "|" +
                          (h.contains("object_pose") ? h["object_pose"].dump() : "") + "|" +
                          (h.contains("table_height") ? h["table_height"].dump() : "") + "|" + preshape + "|" +
                          std::to_string(nz) + "|" + experiments::CsvNumber(mu);
  auto it = group_of_.find(key);
  if (it != group_of_.end()) return *it->second;
  HandGroup g;
  g.hand_path = hand_path;
  g.object_spec = object;
  g.object_scale = scale;
  g.repair_mode = settings_.repair;
  kinematics::LoadOptions lo;
  lo.sidecar_path = sidecar;
  g.hand = std::make_unique<kinematics::HandModel>(kinematics::LoadHand(hand_path, lo));
  {
    // Mesh repair and the alpha-wrap alpha from this hand's fingertip (commands/object_options.h).
    ObjectLoadArgs load;
    load.repair = settings_.repair;
    load.size = settings_.object_size;
    const HandScale hand_scale = ComputeHandScale(*g.hand);
    g.object = std::make_unique<objects::ObjectModel>(
        LoadObjectWithOptions(object, load, scale, &hand_scale, where + ".object"));
  }
  if (h.contains("table_height")) {
    g.scene = planner::ObjectOnTable(*g.object, Number(h["table_height"], where + ".table_height"));
  }
  if (h.contains("object_pose")) g.scene.X_WO = ReadPose(h["object_pose"], where + ".object_pose");
  g.options.preshape.mode = preshape;
  g.options.preshape.synergies = nz;
  g.options.scoring.friction = mu;
  const RobustnessCliOptions& r = settings_.robustness;
  if (r.pgr_max_evaluations >= 0) g.options.scoring.pgr_max_evaluations = r.pgr_max_evaluations;
  if (!r.pcr_method.empty()) g.options.scoring.pcr.method = quality::ParsePcrMethod(r.pcr_method, "--pcr-method");
  g.options.threads = 1;
  g.context = std::make_unique<planner::PlanningContext>(*g.hand, *g.object, g.scene, g.options);
  groups_.push_back(std::move(g));
  group_of_.emplace(key, &groups_.back());
  return groups_.back();
}

Candidate CandidateParser::Parse(const json& c, std::size_t index, const std::string& where) {
  GRASPQ_THROW_UNLESS(c.is_object(), where, ": expected an object");
  Candidate cand;
  cand.index = index;
  cand.where = where;
  cand.id = c.contains("id") ? c["id"] : json(index);
  GRASPQ_THROW_UNLESS(cand.id.is_string() || cand.id.is_number_integer(), where, ".id: expected a string or an integer");
  const bool is_contacts = c.contains("grasp") || c.contains("contacts");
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
    // Validate now (before any scoring): the grasp fields, then the robustness fields' types and shapes.
    GraspParseOptions po;
    po.extra_fields = RobustnessFieldNames();
    const ParsedGrasp parsed = ParseGraspDocument(cand.doc, where, po);
    if (cand.doc.contains("hand_jacobian")) {
      ParseRobustnessFields(cand.doc, where, static_cast<int>(parsed.grasp.contacts.size()), parsed.length_to_m);
    }
    return cand;
  }
  cand.kind = "hand";
  json h = defaults_;
  for (const auto& [k, v] : c.items()) {
    if (k != "id") h[k] = v;
  }
  for (const auto& [k, v] : h.items()) {
    GRASPQ_THROW_UNLESS(IsHandField(k), where, ": unknown field \"", k,
                        "\" (a contact set has \"contacts\" or \"grasp\"; a hand "
                        "configuration has hand, object, wrist_pose, q or activation, ...)");
  }
  GRASPQ_THROW_UNLESS(h.contains("hand") && h["hand"].is_string(), where, ": hand: expected a URDF path");
  GRASPQ_THROW_UNLESS(h.contains("object") && h["object"].is_string(), where, ": object: expected a mesh file or "
                      "generated object (sphere:R, box:XxYxZ, ...)");
  GRASPQ_THROW_UNLESS(h.contains("wrist_pose"), where, ": wrist_pose: missing");
  const HandGroup& g = Group(h, where);
  cand.group = &g;
  cand.config.X_WH = ReadPose(h["wrist_pose"], where + ".wrist_pose");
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
  // Paths resolved, so that the fields reproduce the candidate from anywhere (failure reproducers).
  h["hand"] = g.hand_path;
  h["object"] = g.object_spec;
  if (h.contains("sidecar")) h["sidecar"] = ResolvePath(h["sidecar"].get<std::string>(), base_);
  cand.doc = std::move(h);
  return cand;
}

CandidatesFormat GuessCandidatesFormat(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  return ext == ".jsonl" || ext == ".ndjson" ? CandidatesFormat::kJsonLines : CandidatesFormat::kDocument;
}

CandidateSource::CandidateSource(const std::string& path, const std::string& display, CandidatesFormat format,
                                 const std::string& defaults_file, CandidateParser* parser)
    : display_(display), format_(format), parser_(parser) {
  if (!defaults_file.empty()) {
    json d = ParseJsonText(ReadFileOrStdin(defaults_file), defaults_file);
    if (d.is_object() && d.size() == 1 && d.contains("defaults")) d = json(d["defaults"]);
    parser_->SetDefaults(d, defaults_file);
    has_defaults_file_ = true;
  }
  if (format_ == CandidatesFormat::kJsonLines) {
    lines_ = std::make_unique<experiments::LineReader>(path);
    return;
  }
  const json root = ParseJsonText(ReadFileOrStdin(path), display);
  if (root.is_array()) {
    list_ = root;
  } else {
    GRASPQ_THROW_UNLESS(root.is_object() && root.contains("candidates"), display,
                        ": expected a list of candidates or an object with \"candidates\" (JSON Lines input: name "
                        "the file *.jsonl or pass --input-format jsonl)");
    for (const auto& [k, v] : root.items()) {
      GRASPQ_THROW_UNLESS(k == "format" || k == "candidates" || k == "defaults", display, ": unknown field \"", k,
                          "\" (expected format, defaults, candidates)");
    }
    if (root.contains("format")) {
      GRASPQ_THROW_UNLESS(root["format"] == "graspq-candidates/1", display, ": format ", root["format"].dump(),
                          " is not \"graspq-candidates/1\"");
    }
    list_ = root["candidates"];
    if (root.contains("defaults")) {
      GRASPQ_THROW_UNLESS(!has_defaults_file_, display, ": defaults are given both in the file and by --defaults");
      parser_->SetDefaults(root["defaults"], display);
    }
  }
  GRASPQ_THROW_UNLESS(list_.is_array() && !list_.empty(), display, ": candidates: expected a non-empty list");
}

std::optional<Candidate> CandidateSource::Next(bool keep_invalid) {
  json value;
  std::string where;
  std::size_t line_number = 0;
  if (format_ == CandidatesFormat::kDocument) {
    if (next_index_ >= list_.size()) return std::nullopt;
    where = display_ + ": candidates[" + std::to_string(next_index_) + "]";
    value = std::move(list_[next_index_]);  // each candidate is read once: free it as we go
  } else {
    std::string line;
    for (;;) {
      if (!lines_->Next(&line)) {
        GRASPQ_THROW_UNLESS(next_index_ > 0 || keep_invalid, display_, ": no candidates (an empty JSON Lines file)");
        return std::nullopt;
      }
      if (!Blank(line)) break;
    }
    line_number = lines_->line_number();
    where = display_ + ": line " + std::to_string(line_number);
    try {
      std::string text = line;
      if (lines_->last_line_unterminated() && !Blank(text)) {
        // A last line without its line end may be cut short; parse it anyway and name it if it is not JSON.
        try {
          value = ParseJsonText(text, where);
        } catch (const InputError& e) {
          throw InputError(std::string(e.what()) + " (the last line has no line end: truncated file?)");
        }
      } else {
        value = ParseJsonText(text, where);
      }
      if (first_line_ && value.is_object() && value.size() == 1 && value.contains("defaults")) {
        first_line_ = false;
        GRASPQ_THROW_UNLESS(!has_defaults_file_, where, ": defaults are given both in the file and by --defaults");
        parser_->SetDefaults(value["defaults"], where);
        return Next(keep_invalid);
      }
    } catch (const InputError& e) {
      first_line_ = false;
      if (!keep_invalid) throw;
      Candidate bad;
      bad.index = next_index_++;
      bad.line = line_number;
      bad.id = json(bad.index);
      bad.kind = "invalid";
      bad.where = where;
      bad.error = e.what();
      return bad;
    }
    first_line_ = false;
  }
  const std::size_t index = next_index_++;
  try {
    Candidate c = parser_->Parse(value, index, where);
    c.line = line_number;
    return c;
  } catch (const InputError& e) {
    if (!keep_invalid) throw;
    Candidate bad;
    bad.index = index;
    bad.line = line_number;
    bad.id = value.is_object() && value.contains("id") && (value["id"].is_string() || value["id"].is_number_integer())
                 ? value["id"]
                 : json(index);
    bad.kind = "invalid";
    bad.where = where;
    bad.error = e.what();
    return bad;
  }
}

}  // namespace graspq::app
