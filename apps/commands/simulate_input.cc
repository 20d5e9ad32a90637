// Reading a `graspq plan` output for `graspq simulate` (simulate_input.h).
#include "commands/simulate_input.h"

#include <sys/stat.h>

#include <cmath>
#include <filesystem>

#include "commands/hand_options.h"
#include "commands/object_options.h"
#include "graspq/common/error.h"
#include "graspq/dataset/job_file.h"
#include "graspq/kinematics/urdf_loader.h"
#include "io/output.h"
#include "io/result_scene.h"
#include "io/pose_json.h"

namespace graspq::app {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const json& Field(const json& j, const std::string& key, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_object() && j.contains(key), where, ": missing field \"", key, "\"");
  return j[key];
}

double Number(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_number() && std::isfinite(j.get<double>()), where, ": expected a finite number, got ",
                      j.dump().substr(0, 80));
  return j.get<double>();
}

Eigen::VectorXd Numbers(const json& j, const std::string& where, int size) {
  GRASPQ_THROW_UNLESS(j.is_array() && (size < 0 || static_cast<int>(j.size()) == size), where, ": expected ",
                      size < 0 ? std::string("an array of numbers") : std::to_string(size) + " numbers", ", got ",
                      j.dump().substr(0, 80));
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = Number(j[i], where + "[" + std::to_string(i) + "]");
  return v;
}

std::string Text(const json& j, const std::string& where) {
  GRASPQ_THROW_UNLESS(j.is_string(), where, ": expected a string, got ", j.dump().substr(0, 80));
  return j.get<std::string>();
}

bool IsFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool Exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

// `path` from the plan's working directory, as given, or beside the document (the first that exists);
// "" and absolute paths stay as they are.
std::string Locate(const std::string& path, const std::string& working_dir, const std::string& doc_dir) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  if (!working_dir.empty() && Exists((fs::path(working_dir) / path).string())) return (fs::path(working_dir) / path).string();
  if (Exists(path)) return path;
  if (!doc_dir.empty() && Exists((fs::path(doc_dir) / path).string())) return (fs::path(doc_dir) / path).string();
  return path;
}

bool IsRankOutput(const json& doc) {
  return doc.is_object() && doc.contains("graspq") && doc["graspq"].is_object() &&
         doc["graspq"].value("command", json()) == "rank";
}

void RefuseOtherDocuments(const json& doc, const std::string& source) {
  GRASPQ_THROW_UNLESS(doc.is_object(), source, ": expected a JSON object (a `graspq plan` output)");
  const bool grasp_file = doc.contains("contacts") && !doc.contains("grasps");
  GRASPQ_THROW_UNLESS(!grasp_file, source,
                      ": a grasp document with contacts only; simulation needs a hand configuration (wrist pose and "
                      "joint values of a hand model), as in a `graspq plan` output");
  GRASPQ_THROW_UNLESS(doc.value("command", json()) == "plan" && doc.contains("grasps") && doc["grasps"].is_array(),
                      source, ": neither a `graspq plan` output ({\"command\": \"plan\", \"grasps\": [...]}) nor a "
                      "`graspq rank` ranked list; simulation needs a hand configuration per grasp");
}

std::vector<simulation::SimulationObstacle> Obstacles(const json& list, const std::string& where) {
  std::vector<simulation::SimulationObstacle> out;
  GRASPQ_THROW_UNLESS(list.is_array(), where, ": expected an array");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string w = where + "[" + std::to_string(i) + "]";
    const json& o = list[i];
    simulation::SimulationObstacle ob;
    ob.name = o.contains("name") ? Text(o["name"], w + ".name") : "obstacle";
    const std::string type = Text(Field(o, "type", w), w + ".type");
    if (type == "halfspace") {
      const Eigen::VectorXd n = Numbers(Field(o, "normal", w), w + ".normal", 3);
      ob.normal_W = Eigen::Vector3d(n[0], n[1], n[2]);
      ob.offset = Number(Field(o, "offset", w), w + ".offset");
    } else {
      GRASPQ_THROW_UNLESS(type == "box", w, ".type: expected \"halfspace\" or \"box\", got \"", type, "\"");
      ob.type = simulation::SimulationObstacle::Type::kBox;
      const Eigen::VectorXd s = Numbers(Field(o, "size", w), w + ".size", 3);
      ob.size = Eigen::Vector3d(s[0], s[1], s[2]);
      ob.X_WB = ReadPose(Field(o, "pose", w), w + ".pose");
    }
    out.push_back(ob);
  }
  return out;
}

json MeasureValues(const json& measures) {
  json out = json::object();
  if (!measures.is_object()) return out;
  for (const auto& [name, m] : measures.items()) {
    if (m.is_object() && m.contains("value")) out[name] = m["value"];
  }
  return out;
}

// One hand configuration (a plan grasp or a rank record): rank, wrist_pose, q, q_preshape, measures.
PlannedHandConfiguration ReadHandConfiguration(const json& g, int index, const std::string& where, int nq) {
  PlannedHandConfiguration h;
  h.index = index;
  h.rank = g.value("rank", json());
  h.X_WH = ReadPose(g["wrist_pose"], where + ".wrist_pose");
  h.q = Numbers(g["q"], where + ".q", nq);
  if (g.contains("q_preshape")) h.q_preshape = Numbers(g["q_preshape"], where + ".q_preshape", nq);
  h.measures = MeasureValues(g.value("measures", json()));
  return h;
}

// The report's "source": the file, the command that wrote it, the hand and the object as reloaded.
json SourceJson(const SimulationProblem& p, const std::string& source, const std::string& command,
                const std::string& urdf_path, const std::string& spec, double scale, const std::string& repair) {
  return {{"file", source},
          {"command", command},
          {"hand", {{"name", p.hand->name}, {"urdf", urdf_path}, {"sidecar", p.hand->sidecar_path}}},
          {"object", {{"argument", spec}, {"scale", scale}, {"repair", repair}, {"triangles", p.object->triangle_count()}}}};
}

void FillSimulationObject(const std::string& spec, const Eigen::Isometry3d& X_WO, SimulationProblem* p) {
  simulation::SimulationObject& so = p->sim_object;
  so.name = spec;
  so.vertices_O = p->object->mesh().vertices;
  so.triangles = p->object->mesh().triangles;
  so.mass = p->object->mass_properties().mass;
  so.p_OCm = p->object->mass_properties().p_OCm;
  so.I_Cm_O = p->object->mass_properties().I_Cm_O;
  so.X_WO = X_WO;
}

// A `graspq rank` ranked list: its hand-configuration records (hand, sidecar, object with its scale and
// repair mode, X_WO, obstacles, friction, wrist_pose, q). The selected records must share the hand, the
// object and the scene: one simulation problem per run.
SimulationProblem ReadRankProblem(const json& doc, const std::string& source, const std::string& grasp) {
  GRASPQ_THROW_UNLESS(doc.contains("candidates") && doc["candidates"].is_array(), source,
                      ": a `graspq rank` output without its ranked list (\"candidates\": rank with --top K or "
                      "without --stream)");
  const json& cands = doc["candidates"];
  SimulationProblem p;
  p.grasp_count = static_cast<int>(cands.size());
  GRASPQ_THROW_UNLESS(p.grasp_count > 0, source, ": the ranked list is empty: nothing to simulate");
  auto where = [&](int i) { return source + ": candidates[" + std::to_string(i) + "]"; };
  auto is_hand = [&](int i) {
    const json& c = cands[static_cast<std::size_t>(i)];
    return c.is_object() && c.value("kind", json()) == "hand" && c.contains("wrist_pose") && c.contains("q");
  };
  std::vector<int> chosen;
  if (grasp == "all") {
    for (int i = 0; i < p.grasp_count; ++i) {
      if (is_hand(i) && cands[static_cast<std::size_t>(i)].value("status", json()) == "ok") chosen.push_back(i);
    }
    GRASPQ_THROW_UNLESS(!chosen.empty(), source, ": no ranked candidate is a hand configuration that touched the "
                        "object; contact sets cannot be simulated: simulation needs a hand configuration (wrist pose "
                        "and joint values of a hand model)");
  } else {
    chosen = SelectGrasps(grasp, p.grasp_count, source);
    for (int i : chosen) {
      GRASPQ_THROW_UNLESS(is_hand(i), where(i), ": a contact set; simulation needs a hand configuration (wrist pose "
                          "and joint values of a hand model)");
    }
  }
  const json& first = cands[static_cast<std::size_t>(chosen.front())];
  const std::string w0 = where(chosen.front());
  auto scene_of = [](const json& c) {
    json key = json::array();
    for (const char* f : {"hand", "sidecar", "object", "object_scale", "object_repair_mode", "X_WO", "obstacles",
                          "friction"}) {
      key.push_back(c.value(f, json()));
    }
    return key;
  };
  for (int i : chosen) {
    GRASPQ_THROW_UNLESS(scene_of(cands[static_cast<std::size_t>(i)]) == scene_of(first), where(i),
                        ": another hand, object or scene than ", w0,
                        "; `graspq simulate` simulates one hand and object per run: select with --grasp N");
  }
  const std::string doc_dir = fs::path(source).parent_path().string();
  const std::string urdf = Text(Field(first, "hand", w0), w0 + ".hand");
  const std::string urdf_path = Locate(urdf, "", doc_dir);
  GRASPQ_THROW_UNLESS(IsFile(urdf_path), w0, ".hand: hand URDF '", urdf, "' not found (tried as given and beside ",
                      source, ")");
  const std::string sidecar = first.contains("sidecar") ? Text(first["sidecar"], w0 + ".sidecar") : "";
  p.hand = std::make_unique<kinematics::HandModel>(
      kinematics::LoadHand(urdf_path, HandLoadOptions(Locate(sidecar, "", doc_dir), {})));
  const std::string spec = Text(Field(first, "object", w0), w0 + ".object");
  ObjectLoadArgs load;
  if (first.contains("object_repair_mode")) load.repair = Text(first["object_repair_mode"], w0 + ".object_repair_mode");
  const double scale = first.contains("object_scale") ? Number(first["object_scale"], w0 + ".object_scale") : 1.0;
  const std::string located = Locate(spec, "", doc_dir);
  const HandScale hand_scale = ComputeHandScale(*p.hand);
  p.object = std::make_unique<objects::ObjectModel>(
      LoadObjectWithOptions(IsFile(located) ? located : spec, load, scale, &hand_scale, w0 + ".object"));
  FillSimulationObject(spec, ReadPose(Field(first, "X_WO", w0), w0 + ".X_WO"), &p);
  if (first.contains("obstacles")) p.obstacles = Obstacles(first["obstacles"], w0 + ".obstacles");
  if (first.contains("friction")) p.friction = Number(first["friction"], w0 + ".friction");
  for (int i : chosen) {
    p.grasps.push_back(ReadHandConfiguration(cands[static_cast<std::size_t>(i)], i, where(i), p.hand->nq()));
  }
  p.source = SourceJson(p, source, "rank", urdf_path, spec, scale, load.repair);
  return p;
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// A dataset job file as the `graspq plan` document it was planned from: run/options holds the plan's
// problem and conventions; the grasps come from grasps/transforms, joint_values and qualities.
json JobFileAsPlanDocument(const dataset::JobRecord& r, const std::string& source) {
  GRASPQ_THROW_UNLESS(r.status == dataset::JobStatus::kDone, source, ": the job failed (", r.error,
                      "): nothing to simulate");
  json options;
  try {
    options = json::parse(r.options_json);
  } catch (const json::parse_error& e) {
    throw InputError(source + ": /run options: not valid JSON (" + e.what() + ")");
  }
  GRASPQ_THROW_UNLESS(options.is_object() && options.contains("problem"), source,
                      ": /run options: no \"problem\" (a job file of an older graspq?)");
  json doc = {{"command", "plan"}, {"problem", options["problem"]}, {"conventions", options.value("conventions", json())},
              {"grasps", json::array()}};
  // The manifest's relative paths are relative to the manifest: DIR/dataset.json (beside DIR/jobs/) names it.
  const fs::path index = fs::path(source).parent_path().parent_path() / "dataset.json";
  if (IsFile(index.string())) {
    try {
      const json d = json::parse(ReadFileOrStdin(index.string()));
      if (d.is_object() && d.contains("manifest_file") && d["manifest_file"].is_string()) {
        doc["problem"]["working_directory"] = fs::path(d["manifest_file"].get<std::string>()).parent_path().string();
      }
    } catch (const json::parse_error&) {
      // An unreadable index leaves the plan's own working directory (the paths may still resolve).
    }
  }
  const std::size_t n = r.grasps();
  GRASPQ_THROW_UNLESS(n > 0, source, ": the job planned no grasp (see its /run summary): nothing to simulate");
  const std::size_t nq = r.joint_names.size();
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Matrix4d T;
    for (int a = 0; a < 4; ++a) {
      for (int b = 0; b < 4; ++b) T(a, b) = r.transforms.values[16 * i + static_cast<std::size_t>(4 * a + b)];
    }
    const Eigen::Quaterniond rot(Eigen::Matrix3d(T.topLeftCorner<3, 3>()));
    json q = json::array();
    for (std::size_t k = 0; k < nq; ++k) q.push_back(r.joint_values.values[nq * i + k]);
    json measures = json::object();
    for (const dataset::QualityColumn& c : r.qualities) measures[c.name] = {{"value", c.value[i]}};
    json matrix = json::array();  // the stored transform exactly (ReadPose prefers it to the quaternion)
    for (int a = 0; a < 4; ++a) matrix.push_back({T(a, 0), T(a, 1), T(a, 2), T(a, 3)});
    doc["grasps"].push_back({{"rank", i},
                             {"wrist_pose",
                              {{"position", {T(0, 3), T(1, 3), T(2, 3)}},
                               {"quaternion_wxyz", {rot.w(), rot.x(), rot.y(), rot.z()}},
                               {"matrix", matrix}}},
                             {"q", q},
                             {"measures", measures}});
  }
  return doc;
}

}  // namespace

SimulationProblem ReadSimulationInput(const std::string& path, const std::string& grasp) {
  if (EndsWith(path, ".h5")) {
    const dataset::JobRecord record = dataset::ReadJobFile(path);  // throws naming the file if it is not one
    SimulationProblem p = ReadSimulationProblem(JobFileAsPlanDocument(record, path), path, grasp);
    p.source["command"] = "dataset";
    p.source["job_key"] = record.key;
    p.source["manifest_id"] = record.manifest_id;
    return p;
  }
  const std::string text = ReadFileOrStdin(path);
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not valid JSON (" + e.what() + ")");
  }
  return ReadSimulationProblem(doc, path, grasp);
}

SimulationProblem ReadSimulationProblem(const json& doc, const std::string& source, const std::string& grasp) {
  if (IsRankOutput(doc)) return ReadRankProblem(doc, source, grasp);
  RefuseOtherDocuments(doc, source);
  SimulationProblem p;
  const json& problem = Field(doc, "problem", source);
  const std::string where = source + ": problem";
  const std::string working_dir =
      problem.contains("working_directory") ? Text(problem["working_directory"], where + ".working_directory") : "";
  const std::string doc_dir = fs::path(source).parent_path().string();

  // The hand, as plan loaded it.
  const json& hand = Field(problem, "hand", where);
  const std::string urdf = Text(Field(hand, "urdf", where + ".hand"), where + ".hand.urdf");
  const std::string urdf_path = Locate(urdf, working_dir, doc_dir);
  GRASPQ_THROW_UNLESS(IsFile(urdf_path), where, ".hand.urdf: hand URDF '", urdf,
                      "' not found (tried from the plan's working directory, the current directory and beside ",
                      source, ")");
  std::vector<std::string> package_path;
  if (hand.contains("package_path") && hand["package_path"].is_array()) {
    for (std::size_t i = 0; i < hand["package_path"].size(); ++i) {
      package_path.push_back(Locate(Text(hand["package_path"][i], where + ".hand.package_path"), working_dir, ""));
    }
  }
  const std::string sidecar =
      hand.contains("sidecar") && hand["sidecar"].is_string() ? hand["sidecar"].get<std::string>() : "";
  p.hand = std::make_unique<kinematics::HandModel>(
      kinematics::LoadHand(urdf_path, HandLoadOptions(Locate(sidecar, working_dir, doc_dir), package_path)));

  // The object, as plan loaded it.
  const json& object = Field(problem, "object", where);
  const std::string spec = Text(Field(object, "argument", where + ".object"), where + ".object.argument");
  // The applied scale (which includes --object-size) and the requested repair mode; with the same hand
  // (the alpha of a wrap depends on its fingertips) the reload is the plan's object.
  ObjectLoadArgs load;
  double scale = 1.0;
  if (object.contains("repair") && object["repair"].is_object()) {
    const json& r = object["repair"];
    if (r.contains("scale")) scale = Number(r["scale"], where + ".object.repair.scale");
    if (r.contains("mode")) load.repair = Text(r["mode"], where + ".object.repair.mode");
  }
  const std::string located = Locate(spec, working_dir, doc_dir);
  const HandScale hand_scale = ComputeHandScale(*p.hand);
  p.object = std::make_unique<objects::ObjectModel>(LoadObjectWithOptions(
      IsFile(located) ? located : spec, load, scale, &hand_scale, where + ".object.argument"));
  if (object.contains("triangles") && object["triangles"].is_number_integer()) {
    GRASPQ_THROW_UNLESS(object["triangles"].get<std::size_t>() == p.object->triangle_count(), source,
                        ": the object reloaded from '", spec, "' has ", p.object->triangle_count(),
                        " triangles, the plan's had ", object["triangles"].dump(), " (changed file?)");
  }
  FillSimulationObject(spec, ReadPose(Field(problem, "X_WO", where), where + ".X_WO"), &p);
  if (problem.contains("obstacles")) p.obstacles = Obstacles(problem["obstacles"], where + ".obstacles");

  // Conventions of the measures (the simulation's defaults).
  if (doc.contains("conventions") && doc["conventions"].is_object()) {
    const json& c = doc["conventions"];
    if (c.contains("friction")) p.friction = Number(c["friction"], source + ": conventions.friction");
    if (c.contains("contact_model")) p.contact_model = Text(c["contact_model"], source + ": conventions.contact_model");
  }

  // The hand configurations.
  const json& grasps = doc["grasps"];
  p.grasp_count = static_cast<int>(grasps.size());
  GRASPQ_THROW_UNLESS(p.grasp_count > 0, source, ": the plan found no grasp: nothing to simulate");
  for (int i : SelectGrasps(grasp, p.grasp_count, source)) {
    const json& g = grasps[static_cast<std::size_t>(i)];
    const std::string w = source + ": grasps[" + std::to_string(i) + "]";
    GRASPQ_THROW_UNLESS(g.is_object() && g.contains("wrist_pose") && g.contains("q"), w,
                        ": simulation needs a hand configuration (\"wrist_pose\" and \"q\")");
    p.grasps.push_back(ReadHandConfiguration(g, i, w, p.hand->nq()));
  }
  p.source = SourceJson(p, source, "plan", urdf_path, spec, scale, load.repair);
  return p;
}

}  // namespace graspq::app
