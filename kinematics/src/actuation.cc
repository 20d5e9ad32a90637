#include "graspq/kinematics/actuation.h"

#include <algorithm>
#include <cmath>

#include "graspq/common/error.h"

namespace graspq::kinematics {
namespace {

void CheckLinks(const HandModel& model, const std::vector<int>& links, const char* what) {
  for (size_t i = 0; i < links.size(); ++i) {
    GRASPQ_THROW_UNLESS(links[i] >= 0 && links[i] < static_cast<int>(model.links.size()), what,
                        ": contact ", i, ": link index ", links[i], " out of range (hand '", model.name,
                        "' has ", model.links.size(), " links)");
  }
}

}  // namespace

Eigen::MatrixXd ActuationSynergyMatrix(const HandModel& model) {
  Eigen::MatrixXd S(model.nq(), model.na());
  for (int a = 0; a < model.na(); ++a) S.col(a) = model.actuators[static_cast<size_t>(a)].ratios;
  return S;
}

std::vector<bool> CoordinatesMovingLink(const HandModel& model, int link) {
  GRASPQ_THROW_UNLESS(link >= 0 && link < static_cast<int>(model.links.size()),
                      "CoordinatesMovingLink: link index ", link, " out of range");
  std::vector<bool> moves(static_cast<size_t>(model.nq()), false);
  for (int l = link; l > 0; l = model.links[static_cast<size_t>(l)].parent_link) {
    const Joint& j = model.joints[static_cast<size_t>(model.links[static_cast<size_t>(l)].parent_joint)];
    if (j.movable() && j.multiplier != 0.0) moves[static_cast<size_t>(j.q_index)] = true;
  }
  return moves;
}

Eigen::MatrixXd ActuatorContactIncidence(const HandModel& model, const Eigen::MatrixXd& S_in,
                                         const std::vector<int>& contact_links, double tol) {
  GRASPQ_THROW_UNLESS(S_in.rows() == model.nq(), "ActuatorContactIncidence: the input matrix has ",
                      S_in.rows(), " rows, hand '", model.name, "' has nq = ", model.nq());
  GRASPQ_THROW_UNLESS(tol >= 0, "ActuatorContactIncidence: negative tolerance ", tol);
  CheckLinks(model, contact_links, "ActuatorContactIncidence");
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(S_in.cols(), static_cast<Eigen::Index>(contact_links.size()));
  for (size_t c = 0; c < contact_links.size(); ++c) {
    const std::vector<bool> moves = CoordinatesMovingLink(model, contact_links[c]);
    for (Eigen::Index i = 0; i < S_in.cols(); ++i) {
      for (int k = 0; k < model.nq(); ++k) {
        if (moves[static_cast<size_t>(k)] && std::abs(S_in(k, i)) > tol) {
          M(i, static_cast<Eigen::Index>(c)) = 1.0;
          break;
        }
      }
    }
  }
  return M;
}

ActuationGroups GroupContactsByInputs(const Eigen::MatrixXd& incidence) {
  const Eigen::Index nc = incidence.cols();
  std::vector<std::vector<int>> sets;  // input set of each group
  std::vector<int> group_of(static_cast<size_t>(nc), -1);
  for (Eigen::Index j = 0; j < nc; ++j) {
    std::vector<int> inputs;
    for (Eigen::Index i = 0; i < incidence.rows(); ++i) {
      if (incidence(i, j) != 0.0) inputs.push_back(static_cast<int>(i));
    }
    if (inputs.empty()) continue;
    auto it = std::find(sets.begin(), sets.end(), inputs);
    group_of[static_cast<size_t>(j)] = static_cast<int>(it - sets.begin());
    if (it == sets.end()) sets.push_back(std::move(inputs));
  }
  ActuationGroups groups;
  groups.matrix = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(sets.size()), nc);
  for (Eigen::Index j = 0; j < nc; ++j) {
    if (group_of[static_cast<size_t>(j)] >= 0) groups.matrix(group_of[static_cast<size_t>(j)], j) = 1.0;
  }
  groups.inputs = std::move(sets);
  return groups;
}

Eigen::MatrixXd ActuationMatrix(const HandModel& model, const Eigen::MatrixXd& S_in,
                                const std::vector<int>& contact_links, double tol) {
  return GroupContactsByInputs(ActuatorContactIncidence(model, S_in, contact_links, tol)).matrix;
}

Eigen::MatrixXd ActuationMatrix(const HandModel& model, const std::vector<int>& contact_links) {
  return ActuationMatrix(model, ActuationSynergyMatrix(model), contact_links);
}

std::vector<std::string> ContactFingerLabels(const HandModel& model,
                                             const std::vector<int>& contact_links) {
  CheckLinks(model, contact_links, "ContactFingerLabels");
  std::vector<std::string> labels;
  labels.reserve(contact_links.size());
  for (int l : contact_links) labels.push_back(model.FingerName(l));
  return labels;
}

Eigen::VectorXd ClosingVelocity(const HandModel& model, const Eigen::VectorXd& q,
                                const std::vector<bool>& blocked, const std::vector<bool>& active,
                                double limit_tol) {
  CheckJointVector(model, q, "ClosingVelocity q");
  GRASPQ_THROW_UNLESS(static_cast<int>(blocked.size()) == model.nq(), "ClosingVelocity: blocked has ",
                      blocked.size(), " flags, hand '", model.name, "' has nq = ", model.nq());
  GRASPQ_THROW_UNLESS(active.empty() || static_cast<int>(active.size()) == model.na(),
                      "ClosingVelocity: active has ", active.size(), " flags, hand '", model.name,
                      "' has ", model.na(), " actuators");
  Eigen::VectorXd qdot = Eigen::VectorXd::Zero(model.nq());
  for (int a = 0; a < model.na(); ++a) {
    if (!active.empty() && !active[static_cast<size_t>(a)]) continue;
    const Actuator& act = model.actuators[static_cast<size_t>(a)];
    const Eigen::VectorXd dir = act.closing_sign * act.ratios;
    Eigen::VectorXd contribution = Eigen::VectorXd::Zero(model.nq());
    bool any_blocked = false;
    for (int k = 0; k < model.nq(); ++k) {
      if (dir[k] == 0.0) continue;
      const Joint& j = model.joints[static_cast<size_t>(model.q_joints[k])];
      const bool at_limit = (dir[k] > 0 && q[k] >= j.upper - limit_tol) ||
                            (dir[k] < 0 && q[k] <= j.lower + limit_tol);
      if (blocked[static_cast<size_t>(k)] || at_limit) {
        any_blocked = true;
      } else {
        contribution[k] = dir[k];
      }
    }
    if (any_blocked && !act.adaptive) continue;
    qdot += contribution;
  }
  return qdot;
}

}  // namespace graspq::kinematics
