#include "graspq/kinematics/hand_model.h"

#include <algorithm>
#include <cmath>

#include "graspq/common/error.h"

namespace graspq::kinematics {

const char* JointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "unknown";
}

const char* ShapeTypeName(ShapeType type) {
  switch (type) {
    case ShapeType::kBox: return "box";
    case ShapeType::kCylinder: return "cylinder";
    case ShapeType::kSphere: return "sphere";
    case ShapeType::kMesh: return "mesh";
  }
  return "unknown";
}

namespace {
template <typename T>
std::string NameList(const std::vector<T>& items) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    if (i >= 12) {
      out += "... (" + std::to_string(items.size()) + " in all)";
      break;
    }
    out += items[i].name;
  }
  return out;
}
}  // namespace

int HandModel::LinkIndex(const std::string& link_name) const {
  for (size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  GRASPQ_THROW_UNLESS(false, "hand '", name, "': unknown link '", link_name, "' (links: ", NameList(links),
                      ")");
  return -1;
}

int HandModel::JointIndex(const std::string& joint_name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  GRASPQ_THROW_UNLESS(false, "hand '", name, "': unknown joint '", joint_name,
                      "' (joints: ", NameList(joints), ")");
  return -1;
}

int HandModel::QIndex(const std::string& joint_name) const {
  const Joint& j = joints[static_cast<size_t>(JointIndex(joint_name))];
  GRASPQ_THROW_UNLESS(j.movable(), "hand '", name, "': joint '", joint_name,
                      "' is fixed and has no coordinate");
  GRASPQ_THROW_UNLESS(!j.is_mimic(), "hand '", name, "': joint '", joint_name, "' is a mimic of '",
                      joints[static_cast<size_t>(j.mimic_joint)].name,
                      "' and has no independent coordinate");
  return j.q_index;
}

int HandModel::FingerIndex(const std::string& finger_name) const {
  for (size_t i = 0; i < fingers.size(); ++i) {
    if (fingers[i].name == finger_name) return static_cast<int>(i);
  }
  GRASPQ_THROW_UNLESS(false, "hand '", name, "': unknown finger '", finger_name,
                      "' (fingers: ", NameList(fingers), ")");
  return -1;
}

const SynergyBasis& HandModel::Synergy(const std::string& basis_name) const {
  for (const SynergyBasis& s : synergies) {
    if (s.name == basis_name) return s;
  }
  GRASPQ_THROW_UNLESS(false, "hand '", name, "': unknown synergy basis '", basis_name,
                      "' (available: ", synergies.empty() ? std::string("none") : NameList(synergies),
                      ")");
  return synergies.front();
}

std::string HandModel::FingerName(int link) const {
  const int f = links[static_cast<size_t>(link)].finger;
  return f < 0 ? std::string() : fingers[static_cast<size_t>(f)].name;
}

namespace {
template <typename Getter>
Eigen::VectorXd PerCoordinate(const HandModel& model, Getter get) {
  Eigen::VectorXd v(model.nq());
  for (int k = 0; k < model.nq(); ++k) v[k] = get(model.joints[static_cast<size_t>(model.q_joints[k])]);
  return v;
}
}  // namespace

Eigen::VectorXd LowerLimits(const HandModel& model) {
  return PerCoordinate(model, [](const Joint& j) { return j.lower; });
}

Eigen::VectorXd UpperLimits(const HandModel& model) {
  return PerCoordinate(model, [](const Joint& j) { return j.upper; });
}

Eigen::VectorXd EffortLimits(const HandModel& model) {
  return PerCoordinate(model, [](const Joint& j) { return j.effort; });
}

Eigen::VectorXd ActuatorEffortLimits(const HandModel& model) {
  Eigen::VectorXd v(model.na());
  for (int a = 0; a < model.na(); ++a) v[a] = model.actuators[static_cast<size_t>(a)].effort;
  return v;
}

void CheckJointVector(const HandModel& model, const Eigen::VectorXd& q, const std::string& what) {
  GRASPQ_THROW_UNLESS(q.size() == model.nq(), what, ": hand '", model.name, "' has nq = ", model.nq(),
                      " independent joints, got a vector of ", q.size());
  for (int k = 0; k < q.size(); ++k) {
    GRASPQ_THROW_UNLESS(std::isfinite(q[k]), what, ": entry ", k, " (joint ", model.QName(k),
                        ") is not finite: ", q[k]);
  }
}

bool WithinLimits(const HandModel& model, const Eigen::VectorXd& q, double tol) {
  GRASPQ_THROW_UNLESS(q.size() == model.nq(), "WithinLimits: hand '", model.name, "' has nq = ",
                      model.nq(), ", got ", q.size());
  for (int k = 0; k < model.nq(); ++k) {
    const Joint& j = model.joints[static_cast<size_t>(model.q_joints[k])];
    if (!(q[k] >= j.lower - tol && q[k] <= j.upper + tol)) return false;
  }
  return true;
}

Eigen::VectorXd ClampToLimits(const HandModel& model, const Eigen::VectorXd& q) {
  GRASPQ_THROW_UNLESS(q.size() == model.nq(), "ClampToLimits: hand '", model.name, "' has nq = ",
                      model.nq(), ", got ", q.size());
  Eigen::VectorXd out = q;
  for (int k = 0; k < model.nq(); ++k) {
    const Joint& j = model.joints[static_cast<size_t>(model.q_joints[k])];
    out[k] = std::min(std::max(q[k], j.lower), j.upper);
  }
  return out;
}

bool IsAncestorOrSelf(const HandModel& model, int ancestor, int link) {
  for (int l = link; l >= 0; l = model.links[static_cast<size_t>(l)].parent_link) {
    if (l == ancestor) return true;
  }
  return false;
}

}  // namespace graspq::kinematics
