#include "io/result_scene.h"

#include <sys/stat.h>

#include <cmath>
#include <filesystem>

#include "graspq/common/error.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/scene/gltf.h"
#include "graspq/scene/viewer_page.h"
#include "io/grasp_json.h"
#include "io/output.h"
#include "io/pose_json.h"

namespace graspq::app {
namespace {

using nlohmann::json;

const json& Field(const json& j, const std::string& key, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_object() && j.contains(key), where, ": missing field \"", key, "\"");
  return j[key];
}

double Number(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_number() && std::isfinite(j.get<double>()), where, ": expected a finite number, got ",
                      j.dump());
  return j.get<double>();
}

Eigen::VectorXd Numbers(const json& j, const std::string& where, int size = -1) {
  GRASPQ_THROW_UNLESS(j.is_array() && (size < 0 || static_cast<int>(j.size()) == size), where, ": expected ",
                      size < 0 ? std::string("an array of numbers") : std::to_string(size) + " numbers", ", got ",
                      j.dump().substr(0, 80));
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = Number(j[i], where + "[" + std::to_string(i) + "]");
  return v;
}

Eigen::Vector3d Vec3(const json& j, const std::string& where) { return Numbers(j, where, 3); }

std::string Text(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_string(), where, ": expected a string, got ", j.dump().substr(0, 80));
  return j.get<std::string>();
}

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/// `path` as given if it exists, else beside the document.
std::string Locate(const std::string& path, const ViewOptions& o) {
  if (path.empty() || IsFile(path) || o.base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  const std::string beside = (std::filesystem::path(o.base_dir) / path).string();
  return IsFile(beside) ? beside : path;
}

std::unique_ptr<kinematics::HandModel> LoadHandAt(const std::string& urdf, const std::string& sidecar,
                                                  const ViewOptions& o, const std::string& where) {
  const std::string path = Locate(urdf, o);
  GRASPQ_THROW_UNLESS(IsFile(path), where, ": hand URDF '", urdf, "' not found (relative paths are tried from the "
                      "current directory and beside the result)");
  kinematics::LoadOptions lo;
  lo.sidecar_path = Locate(sidecar, o);
  return std::make_unique<kinematics::HandModel>(kinematics::LoadHand(path, lo));
}

std::unique_ptr<objects::ObjectModel> LoadObjectAt(const std::string& spec, const ViewOptions& o,
                                                   const std::string& where) {
  const std::string s = experiments::IsGeneratedObjectSpec(spec) ? spec : Locate(spec, o);
  return std::make_unique<objects::ObjectModel>(experiments::LoadObjectSpec(s, o.object_scale, where));
}

kinematics::HandState State(const json& pose, const json& q, const kinematics::HandModel& hand,
                            const std::string& where) {
  kinematics::HandState s;
  s.X_WH = ReadPose(pose, where + ".pose");
  s.q = Numbers(q, where + ".q", hand.nq());
  return s;
}

std::vector<scene::ObstacleGlyph> Obstacles(const json& list, const std::string& where) {
  std::vector<scene::ObstacleGlyph> out;
  if (!list.is_array()) return out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    const json& o = list[i];
    scene::ObstacleGlyph g;
    g.name = o.contains("name") ? Text(o["name"], w + ".name") : "obstacle";
    const std::string type = Text(Field(o, "type", w), w + ".type");
    if (type == "halfspace") {
      g.normal_W = Vec3(Field(o, "normal", w), w + ".normal");
      g.offset = Number(Field(o, "offset", w), w + ".offset");
    } else {
      GRASPQ_THROW_UNLESS(type == "box", w, ".type: expected \"halfspace\" or \"box\", got \"", type, "\"");
      g.type = scene::ObstacleGlyph::Type::kBox;
      g.size = Vec3(Field(o, "size", w), w + ".size");
      g.X_WB = ReadPose(Field(o, "pose", w), w + ".pose");
    }
    out.push_back(g);
  }
  return out;
}

/// Contacts of plan's and rank's "hand_contacts"; friction and max_force from the scoreable grasp when
/// present (plan), else `friction`.
std::vector<scene::ContactGlyph> HandContacts(const json& list, const json* grasp, const json* actuators,
                                              double friction, const std::string& where) {
  std::vector<scene::ContactGlyph> out;
  GRASPQ_THROW_UNLESS(list.is_array(), where, ": expected an array of contacts");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    const json& c = list[i];
    scene::ContactGlyph g;
    g.p_W = Vec3(Field(c, "point", w), w + ".point");
    g.n_W = Vec3(Field(c, "normal", w), w + ".normal");
    g.link = c.contains("link") ? Text(c["link"], w + ".link") : "";
    g.finger = c.contains("finger") ? Text(c["finger"], w + ".finger") : "";
    g.friction = friction;
    g.max_force = c.contains("max_force") && c["max_force"].is_number() ? Number(c["max_force"], w + ".max_force") : 1.0;
    if (grasp != nullptr && grasp->contains("contacts") && i < (*grasp)["contacts"].size()) {
      const json& gc = (*grasp)["contacts"][i];
      if (gc.contains("friction")) g.friction = Number(gc["friction"], w + ".friction");
    }
    if (c.contains("actuator") && c["actuator"].is_string()) g.actuator = c["actuator"].get<std::string>();
    if (c.contains("actuator") && c["actuator"].is_number_integer()) {
      const int a = c["actuator"].get<int>();
      g.actuator = actuators != nullptr && actuators->is_array() && a >= 0 && a < static_cast<int>(actuators->size()) &&
                           (*actuators)[static_cast<std::size_t>(a)].is_string()
                       ? (*actuators)[static_cast<std::size_t>(a)].get<std::string>()
                       : std::to_string(a);
    }
    out.push_back(g);
  }
  return out;
}

/// The numbers of a measure: {"value", "status"} of each.
json MeasureSummary(const json& measures) {
  json out = json::object();
  if (!measures.is_object()) return out;
  for (const auto& [name, m] : measures.items()) {
    if (!m.is_object()) continue;
    json s = json::object();
    for (const char* k : {"value", "status", "lower", "upper", "method"}) {
      if (m.contains(k)) s[k] = m[k];
    }
    out[name] = s;
  }
  return out;
}

void SetWeakest(const json& measures, scene::GraspGlyphs* g) {
  for (const char* name : {"Q_U", "Q_F", "Q_S"}) {
    if (!measures.is_object() || !measures.contains(name)) continue;
    const json& m = measures[name];
    if (!m.is_object() || !m.contains("weakest_direction") || !m["weakest_direction"].is_array() ||
        m["weakest_direction"].size() != 6) {
      continue;
    }
    bool finite = true;
    Eigen::Matrix<double, 6, 1> w;
    for (int k = 0; k < 6; ++k) {
      finite = finite && m["weakest_direction"][static_cast<std::size_t>(k)].is_number();
      if (finite) w[k] = m["weakest_direction"][static_cast<std::size_t>(k)].get<double>();
    }
    if (!finite || !w.allFinite() || w.norm() == 0) continue;
    g->weakest_direction = w.normalized();
    g->extras["weakest_direction_of"] = name;
    return;
  }
}

scene::GraspGlyphs PlanGrasp(const json& doc, std::size_t index, const kinematics::HandModel& hand, bool pregrasp,
                             const std::string& source) {
  const std::string where = source + ": grasps[" + std::to_string(index) + "]";
  const json& g = doc["grasps"][index];
  scene::GraspGlyphs out;
  out.name = "grasp " + std::to_string(index) + " (rank " + (g.contains("rank") ? g["rank"].dump() : "?") + ")";
  out.state = State(Field(g, "wrist_pose", where), Field(g, "q", where), hand, where);
  if (pregrasp && g.contains("pregrasp_pose") && g.contains("q_preshape")) {
    out.pregrasp = State(g["pregrasp_pose"], g["q_preshape"], hand, where + ".pregrasp");
  }
  if (g.contains("approach") && g["approach"].contains("path_xyz_wxyz")) {
    for (const auto& p : g["approach"]["path_xyz_wxyz"]) {
      if (p.is_array() && p.size() == 7) out.approach_path_W.push_back(Vec3(json{p[0], p[1], p[2]}, where + ".approach"));
    }
  }
  const double mu = doc.contains("conventions") && doc["conventions"].contains("friction") &&
                            doc["conventions"]["friction"].is_number()
                        ? doc["conventions"]["friction"].get<double>()
                        : 0.5;
  const json* grasp = g.contains("grasp") ? &g["grasp"] : nullptr;
  out.contacts = HandContacts(Field(g, "hand_contacts", where), grasp, g.contains("actuation_rows") ? &g["actuation_rows"] : nullptr,
                              mu, where + ".hand_contacts");
  if (grasp != nullptr && grasp->contains("reference_point")) {
    out.p_W_reference = Vec3((*grasp)["reference_point"], where + ".grasp.reference_point");
  }
  const json measures = g.value("measures", json::object());
  out.extras = {{"grasp", index},
                {"rank", g.value("rank", json())},
                {"objective", g.value("objective", json())},
                {"score", g.value("score", json())},
                {"force_closure", g.value("force_closure", json())},
                {"contacts", out.contacts.size()},
                {"measures", MeasureSummary(measures)},
                {"approach", g.contains("approach") ? g["approach"].value("status", "") : ""},
                {"conventions", doc.value("conventions", json::object())}};
  SetWeakest(measures, &out);
  return out;
}

ResultScene LoadPlan(const json& doc, const std::string& source, const ViewOptions& o) {
  ResultScene r;
  const json& grasps = Field(doc, "grasps", source);
  GRASPQ_THROW_UNLESS(grasps.is_array(), source, ": grasps: expected an array");
  r.grasp_count = static_cast<int>(grasps.size());
  const std::vector<int> selected = SelectGrasps(o.grasp, r.grasp_count, source);
  const json& problem = Field(doc, "problem", source);
  const json& hand = Field(problem, "hand", source + ": problem");
  const json& object = Field(problem, "object", source + ": problem");
  r.hand = LoadHandAt(Text(Field(hand, "urdf", source + ": problem.hand"), source + ": problem.hand.urdf"),
                      hand.contains("sidecar") && hand["sidecar"].is_string() ? hand["sidecar"].get<std::string>() : "",
                      o, source + ": problem.hand.urdf");
  const std::string spec = Text(Field(object, "argument", source + ": problem.object"), source + ": problem.object.argument");
  r.object = LoadObjectAt(spec, o, source + ": problem.object.argument");
  if (object.contains("triangles") && object["triangles"].is_number_integer()) {
    GRASPQ_THROW_UNLESS(object["triangles"].get<std::size_t>() == r.object->triangle_count(), source,
                        ": the object reloaded from '", spec, "' has ", r.object->triangle_count(),
                        " triangles, the plan's had ", object["triangles"].dump(), " (changed file?)");
  }
  if (object.contains("torque_radius") && object["torque_radius"].is_number()) {
    const double planned = object["torque_radius"].get<double>();
    GRASPQ_THROW_UNLESS(std::abs(planned - r.object->torque_radius()) <= 1e-6 * std::max(1.0, planned), source,
                        ": the object reloaded from '", spec, "' has torque radius ", r.object->torque_radius(),
                        " m, the plan's was ", planned, " m (pass the plan's --object-scale?)");
  }
  r.input = PlanSceneInput(doc, *r.hand, *r.object, selected, o.pregrasp, source);
  return r;
}

ResultScene LoadRank(const json& doc, const std::string& source, const ViewOptions& o) {
  ResultScene r;
  const json& list = Field(doc, "candidates", source);
  GRASPQ_THROW_UNLESS(list.is_array(), source, ": candidates: expected an array");
  r.grasp_count = static_cast<int>(list.size());
  std::vector<int> selected = SelectGrasps(o.grasp, r.grasp_count, source);
  if (o.grasp == "all") {  // every hand-configuration candidate with a posture; contact sets are skipped
    std::vector<int> hands;
    for (const int i : selected) {
      const json& c = list[static_cast<std::size_t>(i)];
      if (c.value("kind", "") == "hand" && c.contains("wrist_pose") && c.contains("q")) hands.push_back(i);
    }
    GRASPQ_THROW_UNLESS(!hands.empty(), source, ": no hand-configuration candidate with a wrist_pose and q to show");
    selected = hands;
  }
  std::string hand_path, object_spec;
  bool object_pose_missing = false;
  for (const int i : selected) {
    const std::string where = source + ": candidates[" + std::to_string(i) + "]";
    const json& c = list[static_cast<std::size_t>(i)];
    GRASPQ_THROW_UNLESS(c.value("kind", "") == "hand", where, ": a ", c.value("kind", "?"),
                        " candidate; graspq view draws rank's hand-configuration candidates (view a contact set's "
                        "grasp file directly)");
    GRASPQ_THROW_UNLESS(c.contains("wrist_pose") && c.contains("q"), where, ": no wrist_pose/q (status ",
                        c.value("status", "?"), ")");
    const std::string h = Text(Field(c, "hand", where), where + ".hand");
    const std::string ob = Text(Field(c, "object", where), where + ".object");
    if (!r.hand) {
      hand_path = h;
      object_spec = ob;
      r.hand = LoadHandAt(h, c.value("sidecar", ""), o, where + ".hand");
      r.object = LoadObjectAt(ob, o, where + ".object");
      if (c.contains("X_WO")) {
        r.input.X_WO = ReadPose(c["X_WO"], where + ".X_WO");
      } else {
        object_pose_missing = true;
      }
    }
    GRASPQ_THROW_UNLESS(h == hand_path && ob == object_spec, where, ": uses hand '", h, "' and object '", ob,
                        "', the first selected candidate '", hand_path, "' and '", object_spec,
                        "': view them one at a time (--grasp N)");
    scene::GraspGlyphs g;
    g.name = "candidate " + std::to_string(i) + " (rank " + c.value("rank", json()).dump() + ")";
    g.state = State(c["wrist_pose"], c["q"], *r.hand, where);
    g.contacts = HandContacts(c.value("hand_contacts", json::array()), nullptr,
                              c.contains("actuation_rows") ? &c["actuation_rows"] : nullptr, 0.5, where + ".hand_contacts");
    for (auto& contact : g.contacts) {
      if (!(contact.max_force > 0)) contact.max_force = 1.0;
    }
    g.p_W_reference = r.input.X_WO * r.object->mass_properties().p_OCm;
    g.extras = {{"candidate", i},
                {"rank", c.value("rank", json())},
                {"id", c.value("id", json())},
                {"status", c.value("status", json())},
                {"contacts", g.contacts.size()},
                {"measures", MeasureSummary(c.value("measures", json::object()))},
                {"conventions", doc.value("conventions", json::object())}};
    SetWeakest(c.value("measures", json::object()), &g);
    r.input.grasps.push_back(std::move(g));
  }
  if (object_pose_missing) {
    r.warnings.push_back(source + ": the rank result does not record the object pose; the object is drawn at the "
                                  "world origin (X_WO = identity), rank's default without object_pose/table_height");
  }
  r.input.hand = r.hand.get();
  r.input.object = r.object.get();
  r.input.object_label = object_spec;
  // Friction: rank's hand rows do not carry μ per contact; the cones use 0.5 (rank's default) unless set.
  return r;
}

ResultScene LoadGraspDocument(const json& doc, const std::string& source, const ViewOptions& o) {
  ResultScene r;
  r.grasp_count = 1;
  SelectGrasps(o.grasp, 1, source);
  GraspParseOptions po;
  po.extra_fields = RobustnessFieldNames();
  const ParsedGrasp parsed = ParseGraspDocument(doc, source, po);
  scene::GraspGlyphs g;
  g.name = source;
  for (std::size_t i = 0; i < parsed.grasp.contacts.size(); ++i) {
    const auto& c = parsed.grasp.contacts[i];
    scene::ContactGlyph glyph{c.p_WC, c.n_WC, c.friction, c.max_force, c.link, c.finger, ""};
    if (!(glyph.max_force > 0) || !std::isfinite(glyph.max_force)) glyph.max_force = 1.0;
    g.contacts.push_back(glyph);
  }
  if (parsed.grasp.reference_point) g.p_W_reference = *parsed.grasp.reference_point;
  g.extras = {{"contacts", g.contacts.size()}, {"contacts_detail", ContactsToJson(parsed)}};
  if (doc.contains("object") && doc["object"].is_object() && doc["object"].contains("torque_radius") &&
      doc["object"]["torque_radius"].is_number()) {
    r.input.style.length_scale = doc["object"]["torque_radius"].get<double>() * parsed.length_to_m;
  }
  r.input.grasps.push_back(std::move(g));
  return r;
}

}  // namespace

ResultKind DetectResultKind(const json& doc, const std::string& source) {
  if (doc.is_object() && doc.value("command", json()) == "plan" && doc.contains("grasps")) return ResultKind::kPlan;
  if (doc.is_object() && doc.contains("graspq") && doc["graspq"].is_object() &&
      doc["graspq"].value("command", json()) == "rank" && doc.contains("candidates")) {
    return ResultKind::kRank;
  }
  if (doc.is_object() && doc.contains("contacts") && doc["contacts"].is_array()) return ResultKind::kGrasp;
  throw InputError(source +
                   ": not a graspq plan result ({\"command\": \"plan\", \"grasps\": ...}), rank result "
                   "({\"graspq\": {\"command\": \"rank\"}, \"candidates\": ...}) or grasp document "
                   "({\"contacts\": [...]}, docs/formats/grasp.md)");
}

std::vector<int> SelectGrasps(const std::string& grasp, int count, const std::string& source) {
  GRASPQ_THROW_UNLESS(count > 0, source, ": has no grasps to show");
  const std::string range = source + " has " + std::to_string(count) + " grasp(s) (valid: " +
                            (count == 1 ? std::string("0") : "0.." + std::to_string(count - 1)) + " or all)";
  if (grasp == "all") {
    std::vector<int> all(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) all[static_cast<std::size_t>(i)] = i;
    return all;
  }
  std::size_t used = 0;
  long long n = -1;
  try {
    n = std::stoll(grasp, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  GRASPQ_THROW_UNLESS(used == grasp.size() && !grasp.empty(), "--grasp '", grasp, "': not an index or 'all'; ", range);
  GRASPQ_THROW_UNLESS(n >= 0 && n < count, "--grasp ", grasp, ": out of range: ", range);
  return {static_cast<int>(n)};
}

scene::SceneInput PlanSceneInput(const json& doc, const kinematics::HandModel& hand, const objects::ObjectModel& object,
                                 const std::vector<int>& grasps, bool pregrasp, const std::string& source) {
  scene::SceneInput in;
  in.hand = &hand;
  in.object = &object;
  const json& problem = Field(doc, "problem", source);
  in.X_WO = ReadPose(Field(problem, "X_WO", source + ": problem"), source + ": problem.X_WO");
  in.obstacles = Obstacles(problem.value("obstacles", json::array()), source + ": problem.obstacles");
  in.object_label = problem.contains("object") ? problem["object"].value("argument", "object") : "object";
  for (const int i : grasps) {
    GRASPQ_THROW_UNLESS(i >= 0 && static_cast<std::size_t>(i) < doc["grasps"].size(), source, ": no grasp ", i);
    in.grasps.push_back(PlanGrasp(doc, static_cast<std::size_t>(i), hand, pregrasp, source));
  }
  return in;
}

ResultScene LoadResultScene(const json& doc, const std::string& source, const ViewOptions& options) {
  switch (DetectResultKind(doc, source)) {
    case ResultKind::kPlan:
      return LoadPlan(doc, source, options);
    case ResultKind::kRank:
      return LoadRank(doc, source, options);
    case ResultKind::kGrasp:
      break;
  }
  return LoadGraspDocument(doc, source, options);
}

void WriteResultSceneFile(const std::string& path, const json& doc, const std::string& source,
                          const ViewOptions& options) {
  CheckSceneFileName(path, "scene file");
  const ResultScene r = LoadResultScene(doc, source, options);
  WriteSceneFile(path, r.input, std::filesystem::path(source).filename().string(), source);
}

void CheckSceneFileName(const std::string& path, const std::string& option) {
  const std::string ext = std::filesystem::path(path).extension().string();
  GRASPQ_THROW_UNLESS(ext == ".glb" || ext == ".html", option, " '", path,
                      "': the file name must end in .glb (glTF 2.0 binary) or .html (self-contained viewer page)");
  GRASPQ_THROW_UNLESS(ext == ".glb" || scene::ViewerAvailable(), option, " '", path,
                      "': this graspq was built without the browser viewer (run scripts/install-deps.sh, which runs "
                      "`npm ci` in viewer/, and rebuild); a .glb works");
}

void WriteSceneFile(const std::string& path, const scene::SceneInput& input, const std::string& title,
                    const std::string& source) {
  CheckSceneFileName(path, "scene file");
  const std::string glb = scene::WriteGlb(scene::BuildGraspScene(input));
  if (std::filesystem::path(path).extension() == ".glb") {
    WriteFileAtomically(path, glb);
    return;
  }
  scene::ViewerPageInput page;
  page.title = title;
  page.source = source;
  WriteFileAtomically(path, scene::ViewerPage(glb, page));
}

}  // namespace graspq::app
