// Drafting an actuation sidecar from a URDF alone; URDF <transmission> reading. Heuristics: docs/hands.md.
#include "graspq/kinematics/sidecar_draft.h"

#include <tinyxml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <locale>
#include <map>
#include <sstream>

#include "graspq/common/error.h"
#include "graspq/kinematics/forward_kinematics.h"

namespace graspq::kinematics {
namespace {

constexpr char kTodoMarker[] = "# TODO(hand init): ";
constexpr double kOpenMargin = 0.3;         // [rad] opening beyond the URDF zero posture, limits permitting
constexpr double kPostureThreshold = 0.25;  // |closing score| below this: a posture actuator (sign 0)
constexpr double kTieTolerance = 1e-5;      // [m] support points this close to the maximum are averaged
constexpr int kCylinderRim = 32;            // rim points per cylinder cap for the support
constexpr double kSnapDegrees = 20;         // a guessed approach this close to a palm-frame axis is snapped to it

std::string Num(double v) {
  if (std::abs(v) < 1e-12) v = 0;
  std::ostringstream o;
  o.imbue(std::locale::classic());
  o << std::setprecision(6) << v;
  return o.str();
}

std::string Vec3(const Eigen::Vector3d& v) { return "[" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + "]"; }

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string Text(const TiXmlElement* e) { return e != nullptr && e->GetText() != nullptr ? e->GetText() : ""; }

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

bool SupportedTransmission(const std::string& type) {
  for (const char* t : {"transmission_interface/SimpleTransmission", "pr2_mechanism_model/SimpleTransmission",
                        "SimpleTransmission"}) {
    if (type == t) return true;
  }
  return false;
}

int JointByName(const HandModel& m, const std::string& name) {
  for (std::size_t j = 0; j < m.joints.size(); ++j) {
    if (m.joints[j].name == name) return static_cast<int>(j);
  }
  return -1;
}

// Links of the subtree below (and including) `root`, depth-first in document order.
void Subtree(const HandModel& m, int root, std::vector<int>* out) {
  out->push_back(root);
  for (int j : m.links[static_cast<std::size_t>(root)].child_joints) {
    Subtree(m, m.joints[static_cast<std::size_t>(j)].child_link, out);
  }
}

int MovableDepth(const HandModel& m, int link, int stop) {
  int depth = 0;
  for (int l = link; l != stop && l > 0; l = m.links[static_cast<std::size_t>(l)].parent_link) {
    if (m.joints[static_cast<std::size_t>(m.links[static_cast<std::size_t>(l)].parent_joint)].movable()) ++depth;
  }
  return depth;
}

bool HasMovable(const HandModel& m, const std::vector<int>& links) {
  for (int l : links) {
    const int j = m.links[static_cast<std::size_t>(l)].parent_joint;
    if (j >= 0 && m.joints[static_cast<std::size_t>(j)].movable()) return true;
  }
  return false;
}

// The link where the fingers branch: the lowest common ancestor of the parents of all movable joints.
int GuessPalm(const HandModel& m) {
  std::vector<int> common;
  bool first = true;
  for (const Joint& j : m.joints) {
    if (!j.movable()) continue;
    std::vector<int> path;
    for (int l = j.parent_link; l >= 0; l = m.links[static_cast<std::size_t>(l)].parent_link) path.push_back(l);
    std::reverse(path.begin(), path.end());
    if (first) {
      common = path;
      first = false;
    } else {
      std::size_t n = 0;
      while (n < common.size() && n < path.size() && common[n] == path[n]) ++n;
      common.resize(n);
    }
  }
  return common.empty() ? 0 : common.back();
}

// Candidate support points of a shape in the link frame L for direction d_L.
std::vector<Eigen::Vector3d> ShapePoints(const CollisionShape& s, const Eigen::Vector3d& d_L,
                                         const MeshVerticesFn& mesh_vertices, bool* mesh_unknown) {
  std::vector<Eigen::Vector3d> g;  // in G
  const Eigen::Vector3d d_G = s.X_LG.linear().transpose() * d_L;
  switch (s.type) {
    case ShapeType::kBox:
      for (int i = 0; i < 8; ++i) {
        g.emplace_back((i & 1 ? 0.5 : -0.5) * s.box_size.x(), (i & 2 ? 0.5 : -0.5) * s.box_size.y(),
                       (i & 4 ? 0.5 : -0.5) * s.box_size.z());
      }
      break;
    case ShapeType::kSphere: g.push_back(s.radius * d_G); break;
    case ShapeType::kCylinder:
      for (int k = 0; k < kCylinderRim; ++k) {
        const double t = 2 * M_PI * k / kCylinderRim;
        for (double z : {-0.5 * s.length, 0.5 * s.length}) g.emplace_back(s.radius * std::cos(t), s.radius * std::sin(t), z);
      }
      break;
    case ShapeType::kMesh:
      if (mesh_vertices) {
        g = mesh_vertices(s);
      } else {
        *mesh_unknown = true;
        g.emplace_back(0, 0, 0);
      }
      break;
  }
  std::vector<Eigen::Vector3d> out;
  out.reserve(g.size());
  for (const auto& p : g) out.push_back(s.X_LG * p);
  return out;
}

Eigen::Vector3d Centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  return points.empty() ? c : Eigen::Vector3d(c / static_cast<double>(points.size()));
}

struct FingerDraft {
  std::string name;
  int base = -1, tip = -1;
  Eigen::Vector3d p_tip_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_tip_H = Eigen::Vector3d::Zero();
  std::vector<int> links, pads;
  std::string tip_note;
};

// Tip point: the far end of the tip link's geometry along the phalanx direction (from the link origin,
// i.e. its joint, to the centre of its geometry; else along the finger chain; else the approach).
void DraftTip(const HandModel& m, const LinkPoses& X, const Eigen::Vector3d& chain_H, const Eigen::Vector3d& a_H,
              const MeshVerticesFn& mesh_vertices, FingerDraft* f, std::vector<std::string>* unresolved) {
  const Link& tip = m.links[static_cast<std::size_t>(f->tip)];
  const Eigen::Matrix3d R_HL = X[static_cast<std::size_t>(f->tip)].linear();
  if (tip.collisions.empty()) {
    f->p_tip_L.setZero();
    f->tip_note = "guess: the origin of " + tip.name + " (a link without geometry at the end of the chain)";
    return;
  }
  bool mesh_unknown = false;
  std::vector<Eigen::Vector3d> all;
  for (const auto& s : tip.collisions) {
    const auto pts = ShapePoints(s, Eigen::Vector3d::UnitX(), mesh_vertices, &mesh_unknown);
    all.insert(all.end(), pts.begin(), pts.end());
  }
  const Eigen::Vector3d centre = Centroid(all);
  Eigen::Vector3d d_L = centre;
  std::string along = "from its joint through the centre of its geometry";
  if (d_L.norm() < 1e-6) {
    d_L = R_HL.transpose() * (chain_H.norm() > 1e-6 ? chain_H : a_H);
    along = chain_H.norm() > 1e-6 ? "along the finger chain" : "along the approach";
  }
  d_L.normalize();
  std::vector<Eigen::Vector3d> pts;
  for (const auto& s : tip.collisions) {
    const auto p = ShapePoints(s, d_L, mesh_vertices, &mesh_unknown);
    pts.insert(pts.end(), p.begin(), p.end());
  }
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& p : pts) best = std::max(best, d_L.dot(p));
  std::vector<Eigen::Vector3d> ties;
  for (const auto& p : pts) {
    if (d_L.dot(p) >= best - kTieTolerance) ties.push_back(p);
  }
  f->p_tip_L = Centroid(ties);
  f->tip_note = "guess: far end of " + tip.name + "'s geometry " + along;
  if (mesh_unknown) {
    unresolved->push_back("finger " + f->name + ": tip_point of the mesh link " + tip.name +
                          " (meshes were not read): measure it");
  }
}

struct ActuatorDraft {
  std::string name;
  std::map<int, double> ratios;  // q index -> ratio
  double effort = std::numeric_limits<double>::infinity();
  int closing_sign = 1;
  std::string note, sign_note;
};

}  // namespace

std::vector<Transmission> ReadTransmissions(const std::string& urdf_path, const HandModel& model) {
  TiXmlDocument doc;
  GRASPQ_THROW_UNLESS(doc.LoadFile(urdf_path.c_str()), urdf_path, ": cannot read the URDF: ", doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  GRASPQ_THROW_UNLESS(robot != nullptr, urdf_path, ": not a URDF file");
  std::vector<Transmission> out;
  int k = 0;
  for (const TiXmlElement* e = robot->FirstChildElement("transmission"); e;
       e = e->NextSiblingElement("transmission"), ++k) {
    Transmission t;
    t.name = e->Attribute("name") ? e->Attribute("name") : "#" + std::to_string(k + 1);
    t.source = urdf_path + ":" + std::to_string(e->Row()) + ": <transmission name='" + t.name + "'>";
    t.type = Trim(Text(e->FirstChildElement("type")));
    if (t.type.empty() && e->Attribute("type")) t.type = Trim(e->Attribute("type"));
    GRASPQ_THROW_UNLESS(!t.type.empty(), t.source, ": no <type>");
    GRASPQ_THROW_UNLESS(SupportedTransmission(t.type), t.source, ": unsupported transmission type '", t.type,
                        "' (supported: transmission_interface/SimpleTransmission, pr2_mechanism_model/SimpleTransmission)");
    int joints = 0;
    for (const TiXmlElement* j = e->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
      ++joints;
      GRASPQ_THROW_UNLESS(j->Attribute("name"), t.source, ": <joint> without a name");
      t.joint = j->Attribute("name");
    }
    GRASPQ_THROW_UNLESS(joints == 1, t.source, ": a SimpleTransmission has one <joint>, found ", joints);
    const int ji = JointByName(model, t.joint);
    GRASPQ_THROW_UNLESS(ji >= 0, t.source, ": unknown joint '", t.joint, "'");
    GRASPQ_THROW_UNLESS(model.joints[static_cast<std::size_t>(ji)].movable(), t.source, ": joint '", t.joint,
                        "' is fixed");
    const TiXmlElement* act = e->FirstChildElement("actuator");
    t.actuator = act && act->Attribute("name") ? act->Attribute("name") : t.name;
    std::string red = Trim(Text(act ? act->FirstChildElement("mechanicalReduction") : nullptr));
    if (red.empty()) red = Trim(Text(e->FirstChildElement("mechanicalReduction")));
    if (!red.empty()) {
      std::istringstream in(red);
      in.imbue(std::locale::classic());
      std::string rest;
      const bool ok = static_cast<bool>(in >> t.reduction) && !(in >> rest) && std::isfinite(t.reduction) &&
                      t.reduction != 0;
      GRASPQ_THROW_UNLESS(ok, t.source, ": <mechanicalReduction> '", red, "' must be a finite non-zero number");
    }
    out.push_back(t);
  }
  return out;
}

SidecarDraft DraftSidecar(const std::string& urdf_path, const DraftOptions& options) {
  LoadOptions load = options.load;
  load.ignore_sidecar = true;
  load.sidecar_path.clear();
  const HandModel m = LoadHand(urdf_path, load);
  GRASPQ_THROW_UNLESS(m.nq() >= 1, urdf_path, ": the URDF has no movable joint that is not a mimic joint");
  const std::vector<Transmission> transmissions = ReadTransmissions(urdf_path, m);
  SidecarDraft draft;
  auto guess = [&](const std::string& s) { draft.guesses.push_back(s); };

  // Palm.
  int palm = -1;
  std::string palm_note;
  if (!options.palm_link.empty()) {
    for (std::size_t l = 0; l < m.links.size(); ++l) {
      if (m.links[l].name == options.palm_link) palm = static_cast<int>(l);
    }
    std::string names;
    for (const Link& l : m.links) names += (names.empty() ? "" : ", ") + l.name;
    GRASPQ_THROW_UNLESS(palm >= 0, urdf_path, ": --palm '", options.palm_link, "' is not a <link> of the URDF (links: ",
                        names, ")");
    palm_note = "given (--palm)";
  } else {
    palm = GuessPalm(m);
    palm_note = "guess: the link where the movable chains branch (lowest common ancestor of all movable joints)";
    guess("palm link " + m.links[static_cast<std::size_t>(palm)].name);
  }
  const std::string& palm_name = m.links[static_cast<std::size_t>(palm)].name;

  // Zero posture (clamped into the limits): the URDF's reference pose.
  const Eigen::VectorXd q0 = ClampToLimits(m, Eigen::VectorXd::Zero(m.nq()));
  const LinkPoses X = ForwardKinematics(m, Eigen::Isometry3d::Identity(), q0);
  const Eigen::Vector3d p_palm_H = X[static_cast<std::size_t>(palm)].translation();

  // Fingers: the branches of the palm that hold a movable joint.
  std::vector<FingerDraft> fingers;
  std::vector<int> finger_of(m.links.size(), -1);
  for (int j : m.links[static_cast<std::size_t>(palm)].child_joints) {
    FingerDraft f;
    f.base = m.joints[static_cast<std::size_t>(j)].child_link;
    Subtree(m, f.base, &f.links);
    if (!HasMovable(m, f.links)) continue;
    f.name = m.links[static_cast<std::size_t>(f.base)].name;
    int best = -1;
    for (int l : f.links) {
      if (!m.links[static_cast<std::size_t>(l)].child_joints.empty()) continue;  // leaves only
      if (best < 0 || MovableDepth(m, l, palm) > MovableDepth(m, best, palm)) best = l;
    }
    f.tip = best;
    for (int l : f.links) {
      if (!m.links[static_cast<std::size_t>(l)].collisions.empty()) f.pads.push_back(l);
      finger_of[static_cast<std::size_t>(l)] = static_cast<int>(fingers.size());
    }
    fingers.push_back(f);
  }
  GRASPQ_THROW_UNLESS(!fingers.empty(), urdf_path, ": no finger below the palm '", palm_name,
                      "' (no branch of it holds a movable joint); choose the palm with --palm LINK");
  // Approach (needs tip points; tip points need a direction only for shapes centred on their joint).
  Eigen::Vector3d a_H = options.approach_H.value_or(Eigen::Vector3d::UnitZ());
  if (options.approach_H) {
    GRASPQ_THROW_UNLESS(a_H.allFinite() && a_H.norm() > 1e-9, "--approach must be a non-zero vector, got ",
                        a_H.transpose());
    a_H.normalize();
  }
  for (FingerDraft& f : fingers) {
    const Eigen::Vector3d chain_H =
        X[static_cast<std::size_t>(f.tip)].translation() - X[static_cast<std::size_t>(f.base)].translation();
    DraftTip(m, X, chain_H, a_H, options.mesh_vertices, &f, &draft.unresolved);
    f.p_tip_H = X[static_cast<std::size_t>(f.tip)] * f.p_tip_L;
    guess("finger " + f.name + " tip " + m.links[static_cast<std::size_t>(f.tip)].name + " " + Vec3(f.p_tip_L));
  }
  Eigen::Vector3d tips_H = Eigen::Vector3d::Zero();
  for (const FingerDraft& f : fingers) tips_H += f.p_tip_H;
  tips_H /= static_cast<double>(fingers.size());
  std::string approach_note = "given (--approach)";
  if (!options.approach_H) {
    const Eigen::Vector3d d = tips_H - p_palm_H;
    if (d.norm() > 1e-6) {
      a_H = d.normalized();
      approach_note = "guess: from the palm origin towards the mean fingertip at the zero posture";
      // Designers align the approach with a frame axis: snap to the nearest one within kSnapDegrees.
      Eigen::Index axis = 0;
      a_H.cwiseAbs().maxCoeff(&axis);
      if (std::abs(a_H[axis]) >= std::cos(kSnapDegrees * M_PI / 180)) {
        const double sign = a_H[axis] > 0 ? 1.0 : -1.0;
        a_H = Eigen::Vector3d::Unit(axis) * sign;
        approach_note += ", snapped to the nearest palm-frame axis";
      }
      guess("approach " + Vec3(a_H));
    } else {
      approach_note = "default +z";
      draft.unresolved.push_back("palm.approach: the fingertips' mean is at the palm origin; give --approach X,Y,Z");
    }
  }

  // Closing score of every movable joint: how much its positive motion moves its finger's tip towards the
  // grasp centre g, on the approach line through the mean fingertip, max(mean tip height, half the mean
  // finger length) in front of the palm (a gripper's fingers close sideways onto g; a flat hand's curl
  // forwards onto it).
  double height = 0, length = 0;
  for (const FingerDraft& f : fingers) {
    height += (f.p_tip_H - p_palm_H).dot(a_H);
    length += (f.p_tip_H - p_palm_H).norm();
  }
  height /= static_cast<double>(fingers.size());
  length /= static_cast<double>(fingers.size());
  const Eigen::Vector3d g_H = tips_H - (tips_H - p_palm_H).dot(a_H) * a_H + std::max(height, 0.5 * length) * a_H;
  std::vector<double> score(static_cast<std::size_t>(m.nq()), 0.0), speed(static_cast<std::size_t>(m.nq()), 0.0);
  for (std::size_t ji = 0; ji < m.joints.size(); ++ji) {
    const Joint& j = m.joints[ji];
    if (!j.movable() || j.q_index < 0) continue;
    const int f = finger_of[static_cast<std::size_t>(j.child_link)];
    if (f < 0) continue;
    Eigen::Vector3d w, o;
    JointAxisInWorld(m, X, static_cast<int>(ji), &w, &o);
    const Eigen::Vector3d p = fingers[static_cast<std::size_t>(f)].p_tip_H;
    const Eigen::Vector3d v = j.multiplier * (j.type == JointType::kPrismatic ? w : Eigen::Vector3d(w.cross(p - o)));
    const Eigen::Vector3d r = g_H - p;
    const Eigen::Vector3d u = r.norm() > 1e-6 ? Eigen::Vector3d(r.normalized()) : Eigen::Vector3d(-a_H);
    score[static_cast<std::size_t>(j.q_index)] += v.dot(u);
    speed[static_cast<std::size_t>(j.q_index)] += v.norm();
  }

  // Actuators: one per transmission (merged by actuator name), then one per remaining coordinate.
  std::vector<ActuatorDraft> actuators;
  std::vector<bool> driven(static_cast<std::size_t>(m.nq()), false);
  for (const Transmission& t : transmissions) {
    const Joint& j = m.joints[static_cast<std::size_t>(JointByName(m, t.joint))];
    auto it = std::find_if(actuators.begin(), actuators.end(), [&](const ActuatorDraft& a) { return a.name == t.actuator; });
    if (it == actuators.end()) {
      actuators.push_back({});
      it = actuators.end() - 1;
      it->name = t.actuator;
      it->note = "from " + t.source.substr(t.source.find("<transmission")) + " (" + t.type +
                 (t.reduction != 1 ? ", mechanicalReduction " + Num(t.reduction) + " not applied: u is the joint-side input" : "") + ")";
    }
    if (std::abs(j.multiplier) < 1e-12) {
      draft.unresolved.push_back("actuator " + t.actuator + ": joint " + t.joint + " mimics with multiplier 0");
      continue;
    }
    // A transmission on a mimic joint drives its master (u on the mimic joint: q = u / multiplier); an
    // actuator that reaches the same coordinate twice (master and mimic) drives it once.
    it->ratios.emplace(j.q_index, 1.0 / j.multiplier);
    it->effort = std::min(it->effort, j.effort * std::abs(j.multiplier));
    driven[static_cast<std::size_t>(j.q_index)] = true;
  }
  for (int k = 0; k < m.nq(); ++k) {
    if (driven[static_cast<std::size_t>(k)]) continue;
    ActuatorDraft a;
    a.name = m.QName(k);
    a.ratios[k] = 1.0;
    a.effort = m.joints[static_cast<std::size_t>(m.q_joints[static_cast<std::size_t>(k)])].effort;
    a.note = transmissions.empty() ? "guess: one actuator per independent joint (no <transmission>)"
                                   : "guess: joint " + a.name + " has no <transmission>";
    actuators.push_back(a);
  }
  for (ActuatorDraft& a : actuators) {
    double s = 0, n = 0;
    for (const auto& [k, r] : a.ratios) {
      s += r * score[static_cast<std::size_t>(k)];
      n += std::abs(r) * speed[static_cast<std::size_t>(k)];
    }
    const double c = n > 1e-12 ? s / n : 0.0;
    a.closing_sign = std::abs(c) < kPostureThreshold ? 0 : (c > 0 ? 1 : -1);
    a.sign_note = "guess: fingertip motion towards the hand axis per unit speed = " + Num(c) +
                  (a.closing_sign == 0 ? " (|.| < " + Num(kPostureThreshold) + ": posture actuator)" : "");
    if (n <= 1e-12) {
      draft.unresolved.push_back("actuator " + a.name + ": moves no fingertip; closing_sign set to 0 (posture)");
    }
    guess("actuator " + a.name + " closing_sign " + std::to_string(a.closing_sign));
  }

  // Open posture: the URDF zero, opened by up to kOpenMargin rad (prismatic: to the opening limit).
  Eigen::VectorXd open = q0;
  const Eigen::VectorXd lo = LowerLimits(m), hi = UpperLimits(m);
  for (int k = 0; k < m.nq(); ++k) {
    double sigma = 0;
    for (const ActuatorDraft& a : actuators) {
      const auto it = a.ratios.find(k);
      if (it != a.ratios.end() && a.closing_sign != 0 && sigma == 0) sigma = a.closing_sign * (it->second > 0 ? 1 : -1);
    }
    if (sigma == 0) continue;
    const Joint& j = m.joints[static_cast<std::size_t>(m.q_joints[static_cast<std::size_t>(k)])];
    const double target = j.type == JointType::kPrismatic ? (sigma > 0 ? lo[k] : hi[k]) : -sigma * kOpenMargin;
    open[k] = std::clamp(target, lo[k], hi[k]);
  }
  guess("open posture from the limits");

  // Compose the YAML.
  std::ostringstream y;
  y << "# Actuation sidecar of " << m.name << " drafted by `graspq hand init` from " << urdf_path << ".\n"
    << "# Schema: docs/formats/actuation.md. Heuristics: docs/hands.md (\"Drafting a sidecar\").\n"
    << "# Every value marked \"guess\" was inferred from the URDF alone: check it. Lines starting with\n"
    << "# \"TODO(hand init)\" name what could not be guessed; `graspq hand info` lists them.\n";
  for (const std::string& u : draft.unresolved) y << kTodoMarker << u << "\n";
  y << "format: graspq-actuation/1\n"
    << "hand: " << Quote(m.name) << "\n"
    << "description: " << Quote("Drafted by graspq hand init from the URDF alone") << "\n"
    << "joint_order: [";
  for (int k = 0; k < m.nq(); ++k) y << (k ? ", " : "") << Quote(m.QName(k));
  y << "]  # the URDF's independent joints in document order\n"
    << "palm: {link: " << Quote(palm_name) << ", approach: " << Vec3(a_H) << "}  # link " << palm_note
    << "; approach " << approach_note << "\n"
    << "fingers:  # guess: one per branch of the palm holding a movable joint\n";
  for (const FingerDraft& f : fingers) {
    y << "  - name: " << Quote(f.name) << "\n"
      << "    base_link: " << Quote(m.links[static_cast<std::size_t>(f.base)].name) << "\n"
      << "    tip_link: " << Quote(m.links[static_cast<std::size_t>(f.tip)].name)
      << "  # guess: the leaf with the most movable joints from the palm\n"
      << "    tip_point: " << Vec3(f.p_tip_L) << "  # " << f.tip_note << "\n"
      << "    pad_links: [";
    for (std::size_t i = 0; i < f.pads.size(); ++i) {
      y << (i ? ", " : "") << Quote(m.links[static_cast<std::size_t>(f.pads[i])].name);
    }
    y << "]  # guess: every link of the finger with collision geometry\n";
  }
  y << "actuators:\n";
  for (const ActuatorDraft& a : actuators) {
    y << "  - name: " << Quote(a.name) << "  # " << a.note << "\n    ratios: {";
    bool first = true;
    for (const auto& [k, r] : a.ratios) {
      y << (first ? "" : ", ") << Quote(m.QName(k)) << ": " << Num(r);
      first = false;
    }
    y << "}\n";
    if (std::isfinite(a.effort)) y << "    effort: " << Num(a.effort) << "  # the URDF effort limit of the joint\n";
    y << "    closing_sign: " << a.closing_sign << "  # " << a.sign_note << "\n";
  }
  bool any_mimic = false;
  for (const Joint& j : m.joints) {
    if (!j.is_mimic()) continue;
    if (!any_mimic) y << "# Couplings from URDF <mimic> (kept by the URDF; nothing to write here):\n";
    any_mimic = true;
    y << "#   " << j.name << " = " << Num(j.multiplier) << " * " << m.QName(j.q_index) << " + " << Num(j.offset) << "\n";
  }
  y << "joint_stiffness: 1  # guess: the URDF has no stiffness (unit Kq)\n"
    << "open_posture: {";
  for (int k = 0; k < m.nq(); ++k) y << (k ? ", " : "") << Quote(m.QName(k)) << ": " << Num(open[k]);
  y << "}  # guess: the zero posture opened by up to " << Num(kOpenMargin)
    << " rad (prismatic: to the opening limit), within the limits\n";
  draft.yaml = y.str();
  return draft;
}

std::vector<std::string> DraftTodos(const std::string& sidecar_path) {
  std::vector<std::string> out;
  std::ifstream in(sidecar_path);
  std::string line;
  const std::string marker = kTodoMarker;
  while (std::getline(in, line)) {
    const auto at = line.find(marker);
    if (at != std::string::npos) out.push_back(line.substr(at + marker.size()));
  }
  return out;
}

}  // namespace graspq::kinematics
