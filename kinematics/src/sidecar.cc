// The actuation sidecar: docs/formats/actuation.md is the schema this file implements.
#include "sidecar.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <set>

#include "graspq/common/error.h"
#include "graspq/kinematics/synergy.h"

namespace graspq::kinematics::internal {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();
const char* const kFormat = "graspq-actuation/1";

// Throws unless the map node has only allowed keys (and is a map).
void CheckKeys(const std::string& file, const YAML::Node& node, const std::string& field,
               const std::set<std::string>& allowed) {
  GRASPQ_THROW_UNLESS(node.IsMap(), Where(file, node), field, ": expected a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      GRASPQ_THROW_UNLESS(false, Where(file, kv.first), field, ": unknown key '", key,
                          "' (allowed: ", list, ")");
    }
  }
}

std::string ReadString(const std::string& file, const YAML::Node& node, const std::string& field) {
  GRASPQ_THROW_UNLESS(node && node.IsScalar(), Where(file, node), field, ": expected a string");
  return node.as<std::string>();
}

bool ReadBool(const std::string& file, const YAML::Node& node, const std::string& field) {
  GRASPQ_THROW_UNLESS(node.IsScalar(), Where(file, node), field, ": expected true or false");
  try {
    return node.as<bool>();
  } catch (const YAML::Exception&) {
    GRASPQ_THROW_UNLESS(false, Where(file, node), field, ": expected true or false, got '",
                        node.as<std::string>(), "'");
  }
  return false;
}

Eigen::Vector3d ReadVec3(const std::string& file, const YAML::Node& node, const std::string& field) {
  GRASPQ_THROW_UNLESS(node.IsSequence() && node.size() == 3, Where(file, node), field,
                      ": expected a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = ReadNumber(file, node[i], field + "[" + std::to_string(i) + "]");
  return v;
}

int ReadLink(const std::string& file, const YAML::Node& node, const std::string& field,
             const HandModel& model) {
  const std::string name = ReadString(file, node, field);
  for (size_t i = 0; i < model.links.size(); ++i) {
    if (model.links[i].name == name) return static_cast<int>(i);
  }
  GRASPQ_THROW_UNLESS(false, Where(file, node), field, ": unknown link '", name, "' (not in ",
                      model.urdf_path, ")");
  return -1;
}

// The q index of an independent joint named by `key` (a node holding the name).
int ReadCoordinate(const std::string& file, const YAML::Node& key, const std::string& field,
                   const HandModel& model) {
  const std::string name = ReadString(file, key, field);
  for (size_t i = 0; i < model.joints.size(); ++i) {
    const Joint& j = model.joints[i];
    if (j.name != name) continue;
    GRASPQ_THROW_UNLESS(j.movable(), Where(file, key), field, ": joint '", name,
                        "' is fixed and cannot be driven");
    GRASPQ_THROW_UNLESS(!j.is_mimic(), Where(file, key), field, ": joint '", name,
                        "' is a mimic of '", model.joints[static_cast<size_t>(j.mimic_joint)].name,
                        "' (it follows its master automatically; give the master instead)");
    return j.q_index;
  }
  GRASPQ_THROW_UNLESS(false, Where(file, key), field, ": unknown joint '", name, "' (not in ",
                      model.urdf_path, ")");
  return -1;
}

// A joint-space vector: a list of nq numbers (q order) or a map joint name -> number (unlisted
// coordinates keep `fill`).
Eigen::VectorXd ReadJointVector(const std::string& file, const YAML::Node& node, const std::string& field,
                                const HandModel& model, const Eigen::VectorXd& fill) {
  Eigen::VectorXd v = fill;
  if (node.IsSequence()) {
    GRASPQ_THROW_UNLESS(static_cast<int>(node.size()) == model.nq(), Where(file, node), field,
                        ": expected ", model.nq(), " numbers (one per independent joint, q order), got ",
                        node.size());
    for (int k = 0; k < model.nq(); ++k) {
      v[k] = ReadNumber(file, node[k], field + "[" + std::to_string(k) + "]");
    }
  } else if (node.IsMap()) {
    for (const auto& kv : node) {
      const int k = ReadCoordinate(file, kv.first, field, model);
      v[k] = ReadNumber(file, kv.second, field + "." + kv.first.as<std::string>());
    }
  } else {
    GRASPQ_THROW_UNLESS(false, Where(file, node), field,
                        ": expected a list of numbers or a map joint -> number");
  }
  return v;
}

void CheckWithinLimits(const std::string& file, const YAML::Node& node, const std::string& field,
                       const HandModel& model, const Eigen::VectorXd& q) {
  for (int k = 0; k < model.nq(); ++k) {
    const Joint& j = model.joints[static_cast<size_t>(model.q_joints[k])];
    GRASPQ_THROW_UNLESS(q[k] >= j.lower - 1e-12 && q[k] <= j.upper + 1e-12, Where(file, node), field,
                        ": joint '", j.name, "' = ", q[k], " is outside its limits [", j.lower, ", ",
                        j.upper, "]");
  }
}

template <typename T>
void CheckUniqueName(const std::string& file, const YAML::Node& node, const std::string& field,
                     const std::vector<T>& items, const std::string& name) {
  for (const T& t : items) {
    GRASPQ_THROW_UNLESS(t.name != name, Where(file, node), field, ": duplicate name '", name, "'");
  }
}

}  // namespace

void DefaultActuators(HandModel* model);
void DefaultFingers(HandModel* model);

std::string Where(const std::string& file, const YAML::Node& node) {
  const int line = node.IsDefined() ? node.Mark().line : -1;
  return line >= 0 ? file + ":" + std::to_string(line + 1) + ": " : file + ": ";
}

double ReadNumber(const std::string& file, const YAML::Node& node, const std::string& field) {
  GRASPQ_THROW_UNLESS(node && node.IsScalar(), Where(file, node), field, ": expected a number");
  double v = 0;
  try {
    v = node.as<double>();
  } catch (const YAML::Exception&) {
    GRASPQ_THROW_UNLESS(false, Where(file, node), field, ": expected a number, got '",
                        node.as<std::string>(), "'");
  }
  GRASPQ_THROW_UNLESS(std::isfinite(v), Where(file, node), field, ": not a finite number: '",
                      node.as<std::string>(), "'");
  return v;
}

Eigen::MatrixXd ReadMatrix(const std::string& file, const YAML::Node& node, const std::string& field) {
  GRASPQ_THROW_UNLESS(node.IsSequence() && node.size() > 0, Where(file, node), field,
                      ": expected a non-empty list of rows");
  if (node[0].IsScalar()) {  // a flat list = one column
    Eigen::MatrixXd m(node.size(), 1);
    for (size_t i = 0; i < node.size(); ++i) {
      m(static_cast<Eigen::Index>(i), 0) =
          ReadNumber(file, node[i], field + "[" + std::to_string(i) + "]");
    }
    return m;
  }
  const size_t cols = node[0].IsSequence() ? node[0].size() : 0;
  GRASPQ_THROW_UNLESS(cols > 0, Where(file, node[0]), field, "[0]: expected a non-empty row");
  Eigen::MatrixXd m(node.size(), cols);
  for (size_t i = 0; i < node.size(); ++i) {
    const YAML::Node row = node[i];
    GRASPQ_THROW_UNLESS(row.IsSequence() && row.size() == cols, Where(file, row), field, "[", i,
                        "]: expected a row of ", cols, " numbers (ragged matrix)");
    for (size_t c = 0; c < cols; ++c) {
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(c)) =
          ReadNumber(file, row[c], field + "[" + std::to_string(i) + "][" + std::to_string(c) + "]");
    }
  }
  return m;
}

SidecarDocument ParseSidecarFile(const std::string& path) {
  SidecarDocument doc;
  doc.path = path;
  try {
    doc.root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    GRASPQ_THROW_UNLESS(false, path, ": cannot read actuation sidecar");
  } catch (const YAML::Exception& e) {
    GRASPQ_THROW_UNLESS(false, path, ":", e.mark.line + 1, ":", e.mark.column + 1,
                        ": malformed actuation sidecar: ", e.msg);
  }
  GRASPQ_THROW_UNLESS(doc.root.IsMap(), path, ": the actuation sidecar must be a mapping");
  CheckKeys(path, doc.root, "sidecar",
            {"format", "hand", "description", "joint_order", "palm", "fingers", "actuators",
             "joint_stiffness", "open_posture", "synergies", "postures", "collision_ignore"});
  if (const YAML::Node f = doc.root["format"]) {
    GRASPQ_THROW_UNLESS(ReadString(path, f, "format") == kFormat, Where(path, f),
                        "format: unsupported '", f.as<std::string>(), "' (expected ", kFormat, ")");
  }
  if (const YAML::Node order = doc.root["joint_order"]) {
    GRASPQ_THROW_UNLESS(order.IsSequence(), Where(path, order), "joint_order: expected a list of joints");
    for (size_t i = 0; i < order.size(); ++i) {
      doc.joint_order.push_back(ReadString(path, order[i], "joint_order[" + std::to_string(i) + "]"));
    }
    doc.joint_order_where = Where(path, order) + "joint_order";
  }
  return doc;
}

std::vector<std::pair<int, int>> ApplySidecar(const SidecarDocument& doc, HandModel* model) {
  const std::string& file = doc.path;
  const YAML::Node& root = doc.root;
  const int nq = model->nq();
  if (const YAML::Node h = root["hand"]) {
    const std::string name = ReadString(file, h, "hand");
    GRASPQ_THROW_UNLESS(name == model->name, Where(file, h), "hand: the sidecar is for '", name,
                        "' but ", model->urdf_path, " defines robot '", model->name, "'");
  }
  // palm
  model->palm_link = 0;
  model->approach_H = Eigen::Vector3d::UnitZ();
  if (const YAML::Node palm = root["palm"]) {
    CheckKeys(file, palm, "palm", {"link", "approach"});
    if (palm["link"]) model->palm_link = ReadLink(file, palm["link"], "palm.link", *model);
    if (palm["approach"]) {
      const Eigen::Vector3d a = ReadVec3(file, palm["approach"], "palm.approach");
      GRASPQ_THROW_UNLESS(a.norm() > 1e-12, Where(file, palm["approach"]), "palm.approach: zero vector");
      model->approach_H = a.normalized();
    }
  }
  // fingers
  if (const YAML::Node fingers = root["fingers"]) {
    GRASPQ_THROW_UNLESS(fingers.IsSequence(), Where(file, fingers), "fingers: expected a list");
    for (size_t i = 0; i < fingers.size(); ++i) {
      const YAML::Node f = fingers[i];
      const std::string field = "fingers[" + std::to_string(i) + "]";
      CheckKeys(file, f, field, {"name", "base_link", "tip_link", "tip_point", "pad_links"});
      Finger finger;
      finger.name = ReadString(file, f["name"], field + ".name");
      CheckUniqueName(file, f["name"], field + ".name", model->fingers, finger.name);
      finger.base_link = ReadLink(file, f["base_link"], field + ".base_link", *model);
      GRASPQ_THROW_UNLESS(finger.base_link != 0, Where(file, f["base_link"]), field,
                          ".base_link: the root link cannot be a finger's base");
      for (const Finger& other : model->fingers) {
        GRASPQ_THROW_UNLESS(!IsAncestorOrSelf(*model, other.base_link, finger.base_link) &&
                                !IsAncestorOrSelf(*model, finger.base_link, other.base_link),
                            Where(file, f["base_link"]), field, ".base_link: finger '", finger.name,
                            "' overlaps finger '", other.name, "'");
      }
      auto in_finger = [&](int link, const YAML::Node& n, const std::string& fld) {
        GRASPQ_THROW_UNLESS(IsAncestorOrSelf(*model, finger.base_link, link), Where(file, n), fld,
                            ": link '", model->links[static_cast<size_t>(link)].name,
                            "' is not in finger '", finger.name, "' (below ",
                            model->links[static_cast<size_t>(finger.base_link)].name, ")");
      };
      if (f["tip_link"]) {
        finger.tip_link = ReadLink(file, f["tip_link"], field + ".tip_link", *model);
        in_finger(finger.tip_link, f["tip_link"], field + ".tip_link");
      }
      if (f["tip_point"]) {
        GRASPQ_THROW_UNLESS(finger.tip_link >= 0, Where(file, f["tip_point"]), field,
                            ".tip_point: needs tip_link");
        finger.p_tip_L = ReadVec3(file, f["tip_point"], field + ".tip_point");
      }
      if (const YAML::Node pads = f["pad_links"]) {
        GRASPQ_THROW_UNLESS(pads.IsSequence(), Where(file, pads), field, ".pad_links: expected a list");
        for (size_t p = 0; p < pads.size(); ++p) {
          const std::string fld = field + ".pad_links[" + std::to_string(p) + "]";
          const int link = ReadLink(file, pads[p], fld, *model);
          in_finger(link, pads[p], fld);
          finger.pad_links.push_back(link);
        }
      }
      model->fingers.push_back(finger);
    }
  }
  // actuators
  if (const YAML::Node acts = root["actuators"]) {
    GRASPQ_THROW_UNLESS(acts.IsSequence(), Where(file, acts), "actuators: expected a list");
    for (size_t i = 0; i < acts.size(); ++i) {
      const YAML::Node a = acts[i];
      const std::string field = "actuators[" + std::to_string(i) + "]";
      CheckKeys(file, a, field, {"name", "ratios", "effort", "closing_sign", "adaptive"});
      Actuator act;
      act.name = ReadString(file, a["name"], field + ".name");
      CheckUniqueName(file, a["name"], field + ".name", model->actuators, act.name);
      const YAML::Node ratios = a["ratios"];
      GRASPQ_THROW_UNLESS(ratios && ratios.IsMap() && ratios.size() > 0, Where(file, a), field,
                          ".ratios: expected a non-empty map joint -> transmission ratio");
      act.ratios = ReadJointVector(file, ratios, field + ".ratios", *model, Eigen::VectorXd::Zero(nq));
      act.effort = kInf;
      if (a["effort"]) {
        act.effort = ReadNumber(file, a["effort"], field + ".effort");
        GRASPQ_THROW_UNLESS(act.effort > 0, Where(file, a["effort"]), field,
                            ".effort: must be positive, got ", act.effort);
      }
      if (a["closing_sign"]) {
        act.closing_sign = ReadNumber(file, a["closing_sign"], field + ".closing_sign");
        GRASPQ_THROW_UNLESS(act.closing_sign == 1.0 || act.closing_sign == -1.0 || act.closing_sign == 0.0,
                            Where(file, a["closing_sign"]), field, ".closing_sign: must be 1, -1 or 0, got ",
                            act.closing_sign);
      }
      if (a["adaptive"]) act.adaptive = ReadBool(file, a["adaptive"], field + ".adaptive");
      model->actuators.push_back(act);
    }
  } else {
    DefaultActuators(model);
  }
  if (!root["fingers"]) DefaultFingers(model);
  // joint stiffness
  model->joint_stiffness = Eigen::VectorXd::Ones(nq);
  if (const YAML::Node k = root["joint_stiffness"]) {
    if (k.IsScalar()) {
      model->joint_stiffness.setConstant(ReadNumber(file, k, "joint_stiffness"));
    } else {
      model->joint_stiffness = ReadJointVector(file, k, "joint_stiffness", *model, model->joint_stiffness);
    }
    for (int q = 0; q < nq; ++q) {
      GRASPQ_THROW_UNLESS(model->joint_stiffness[q] > 0, Where(file, k), "joint_stiffness: joint '",
                          model->QName(q), "' must be positive, got ", model->joint_stiffness[q]);
    }
  }
  // open posture
  model->open_posture = ClampToLimits(*model, Eigen::VectorXd::Zero(nq));
  if (const YAML::Node o = root["open_posture"]) {
    model->open_posture = ReadJointVector(file, o, "open_posture", *model, model->open_posture);
    CheckWithinLimits(file, o, "open_posture", *model, model->open_posture);
  }
  // synergies
  if (const YAML::Node syn = root["synergies"]) {
    GRASPQ_THROW_UNLESS(syn.IsSequence(), Where(file, syn), "synergies: expected a list");
    for (size_t i = 0; i < syn.size(); ++i) {
      const YAML::Node s = syn[i];
      const std::string field = "synergies[" + std::to_string(i) + "]";
      CheckKeys(file, s, field,
                {"name", "source", "q0", "matrix", "file", "key", "explained_variance", "total_variance"});
      SynergyBasis b;
      b.name = ReadString(file, s["name"], field + ".name");
      CheckUniqueName(file, s["name"], field + ".name", model->synergies, b.name);
      if (s["source"]) b.source = ReadString(file, s["source"], field + ".source");
      GRASPQ_THROW_UNLESS(s["q0"], Where(file, s), field, ": missing q0 (the reference posture)");
      b.q0 = ReadJointVector(file, s["q0"], field + ".q0", *model, Eigen::VectorXd::Zero(nq));
      GRASPQ_THROW_UNLESS(static_cast<bool>(s["matrix"]) != static_cast<bool>(s["file"]), Where(file, s),
                          field, ": give exactly one of 'matrix' (inline rows) or 'file'");
      if (s["matrix"]) {
        b.S = ReadMatrix(file, s["matrix"], field + ".matrix");
      } else {
        GRASPQ_THROW_UNLESS(!s["key"] || s["key"].IsScalar(), Where(file, s["key"]), field,
                            ".key: expected a string");
        fs::path p = ReadString(file, s["file"], field + ".file");
        if (p.is_relative()) p = fs::path(file).parent_path() / p;
        b.S = LoadMatrixFile(p.string(), s["key"] ? s["key"].as<std::string>() : "");
      }
      GRASPQ_THROW_UNLESS(b.S.rows() == nq, Where(file, s), field, ": the matrix has ", b.S.rows(),
                          " rows, the hand has nq = ", nq);
      if (s["explained_variance"]) {
        const Eigen::MatrixXd ev =
            ReadMatrix(file, s["explained_variance"], field + ".explained_variance");
        GRASPQ_THROW_UNLESS(ev.cols() == 1 && ev.rows() == b.S.cols(), Where(file, s["explained_variance"]),
                            field, ".explained_variance: expected ", b.S.cols(), " numbers, got ",
                            ev.size());
        b.explained_variance = ev.col(0);
      }
      if (s["total_variance"]) {
        b.total_variance = ReadNumber(file, s["total_variance"], field + ".total_variance");
      }
      model->synergies.push_back(b);
    }
  }
  // postures
  if (const YAML::Node ps = root["postures"]) {
    GRASPQ_THROW_UNLESS(ps.IsSequence(), Where(file, ps), "postures: expected a list");
    for (size_t i = 0; i < ps.size(); ++i) {
      const YAML::Node p = ps[i];
      const std::string field = "postures[" + std::to_string(i) + "]";
      CheckKeys(file, p, field, {"name", "taxonomy", "q"});
      Posture posture;
      posture.name = ReadString(file, p["name"], field + ".name");
      CheckUniqueName(file, p["name"], field + ".name", model->postures, posture.name);
      if (p["taxonomy"]) posture.taxonomy = ReadString(file, p["taxonomy"], field + ".taxonomy");
      GRASPQ_THROW_UNLESS(p["q"], Where(file, p), field, ": missing q");
      posture.q = ReadJointVector(file, p["q"], field + ".q", *model, model->open_posture);
      CheckWithinLimits(file, p["q"], field + ".q (" + posture.name + ")", *model, posture.q);
      model->postures.push_back(posture);
    }
  }
  // collision_ignore
  std::vector<std::pair<int, int>> ignored;
  if (const YAML::Node ci = root["collision_ignore"]) {
    GRASPQ_THROW_UNLESS(ci.IsSequence(), Where(file, ci), "collision_ignore: expected a list of link pairs");
    for (size_t i = 0; i < ci.size(); ++i) {
      const std::string field = "collision_ignore[" + std::to_string(i) + "]";
      GRASPQ_THROW_UNLESS(ci[i].IsSequence() && ci[i].size() == 2, Where(file, ci[i]), field,
                          ": expected [link_a, link_b]");
      const int a = ReadLink(file, ci[i][0], field + "[0]", *model);
      const int b = ReadLink(file, ci[i][1], field + "[1]", *model);
      ignored.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  return ignored;
}

void DefaultActuators(HandModel* model) {
  const int nq = model->nq();
  model->actuators.clear();
  for (int k = 0; k < nq; ++k) {
    Actuator a;
    a.name = model->QName(k);
    a.ratios = Eigen::VectorXd::Zero(nq);
    a.ratios[k] = 1.0;
    a.effort = model->joints[static_cast<size_t>(model->q_joints[k])].effort;
    model->actuators.push_back(a);
  }
}

void DefaultFingers(HandModel* model) {
  model->fingers.clear();
  const Link& root = model->links.front();
  for (int j : root.child_joints) {
    const int child = model->joints[static_cast<size_t>(j)].child_link;
    bool has_motion = false;
    for (const Joint& joint : model->joints) {
      if (joint.movable() && IsAncestorOrSelf(*model, child, joint.child_link)) has_motion = true;
    }
    if (!has_motion) continue;
    Finger f;
    f.name = model->links[static_cast<size_t>(child)].name;
    f.base_link = child;
    // Tip: the end of the chain if the finger is a serial chain.
    int l = child;
    while (model->links[static_cast<size_t>(l)].child_joints.size() == 1) {
      l = model->joints[static_cast<size_t>(model->links[static_cast<size_t>(l)].child_joints[0])].child_link;
    }
    if (model->links[static_cast<size_t>(l)].child_joints.empty()) f.tip_link = l;
    model->fingers.push_back(f);
  }
}

void ApplyDefaults(HandModel* model) {
  const int nq = model->nq();
  DefaultActuators(model);
  DefaultFingers(model);
  model->joint_stiffness = Eigen::VectorXd::Ones(nq);
  model->open_posture = ClampToLimits(*model, Eigen::VectorXd::Zero(nq));
  model->palm_link = 0;
  model->approach_H = Eigen::Vector3d::UnitZ();
}

void FinishModel(const std::vector<std::pair<int, int>>& ignored, HandModel* model) {
  const int nl = static_cast<int>(model->links.size());
  for (Link& l : model->links) l.finger = -1;
  for (int i = 0; i < nl; ++i) {
    for (size_t f = 0; f < model->fingers.size(); ++f) {
      if (IsAncestorOrSelf(*model, model->fingers[f].base_link, i)) {
        model->links[static_cast<size_t>(i)].finger = static_cast<int>(f);
      }
    }
  }
  // Nearest ancestor with geometry, and whether a movable joint lies between a link and the root.
  auto geometric_parent = [&](int l) {
    for (int p = model->links[static_cast<size_t>(l)].parent_link; p >= 0;
         p = model->links[static_cast<size_t>(p)].parent_link) {
      if (!model->links[static_cast<size_t>(p)].collisions.empty()) return p;
    }
    return -1;
  };
  // Movable joints on the path root -> l.
  auto path_joints = [&](int l) {
    std::set<int> out;
    for (int c = l; c > 0; c = model->links[static_cast<size_t>(c)].parent_link) {
      const int j = model->links[static_cast<size_t>(c)].parent_joint;
      if (model->joints[static_cast<size_t>(j)].movable()) out.insert(j);
    }
    return out;
  };
  model->self_collision_pairs.clear();
  for (int a = 0; a < nl; ++a) {
    if (model->links[static_cast<size_t>(a)].collisions.empty()) continue;
    for (int b = a + 1; b < nl; ++b) {
      if (model->links[static_cast<size_t>(b)].collisions.empty()) continue;
      if (geometric_parent(a) == b || geometric_parent(b) == a) continue;
      if (path_joints(a) == path_joints(b)) continue;  // rigidly attached to each other
      if (std::find(ignored.begin(), ignored.end(), std::make_pair(a, b)) != ignored.end()) continue;
      model->self_collision_pairs.emplace_back(a, b);
    }
  }
}

}  // namespace graspq::kinematics::internal
