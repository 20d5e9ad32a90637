#include "graspq/kinematics/validation.h"

#include <cmath>

#include "graspq/kinematics/synergy.h"

namespace graspq::kinematics {

std::vector<ValidationIssue> ValidateHand(const HandModel& model) {
  std::vector<ValidationIssue> out;
  auto info = [&](const std::string& where, const std::string& msg) {
    out.push_back({Severity::kInfo, where, msg});
  };
  auto warn = [&](const std::string& where, const std::string& msg) {
    out.push_back({Severity::kWarning, where, msg});
  };
  int n_mimic = 0, n_geom = 0, n_fixed = 0;
  for (const Joint& j : model.joints) {
    n_mimic += j.is_mimic() ? 1 : 0;
    n_fixed += j.movable() ? 0 : 1;
  }
  for (const Link& l : model.links) n_geom += l.collisions.empty() ? 0 : 1;
  info("hand", std::to_string(model.links.size()) + " links (" + std::to_string(n_geom) +
                   " with collision geometry), " + std::to_string(model.joints.size()) + " joints (" +
                   std::to_string(n_fixed) + " fixed, " + std::to_string(n_mimic) + " mimic), nq = " +
                   std::to_string(model.nq()) + ", " + std::to_string(model.na()) + " actuators, " +
                   std::to_string(model.fingers.size()) + " fingers");
  if (model.sidecar_path.empty()) {
    warn("sidecar", "no actuation sidecar: defaults used (one actuator per joint, fingers = root branches)");
  }
  for (int k = 0; k < model.nq(); ++k) {
    const Joint& j = model.joints[static_cast<size_t>(model.q_joints[k])];
    bool driven = false;
    for (const Actuator& a : model.actuators) driven = driven || a.ratios[k] != 0.0;
    if (!driven) warn("joint " + j.name, "no actuator drives this joint (it stays where it is put)");
    if (!std::isfinite(j.effort)) warn("joint " + j.name, "no effort limit (infinite torque)");
    if (j.effort == 0.0) warn("joint " + j.name, "effort limit is 0");
  }
  for (const Joint& j : model.joints) {
    if (j.is_mimic() && std::isfinite(j.lower) && std::isfinite(j.upper)) {
      // Range the mimic joint reaches over its master's range.
      const Joint& master = model.joints[static_cast<size_t>(model.q_joints[j.q_index])];
      const double a = j.multiplier * master.lower + j.offset, b = j.multiplier * master.upper + j.offset;
      if (std::min(a, b) < j.lower - 1e-9 || std::max(a, b) > j.upper + 1e-9) {
        warn("joint " + j.name, "mimic range [" + std::to_string(std::min(a, b)) + ", " +
                                    std::to_string(std::max(a, b)) + "] exceeds its own limits");
      }
    }
  }
  for (const Finger& f : model.fingers) {
    if (f.tip_link < 0) warn("finger " + f.name, "no fingertip declared");
    if (f.pad_links.empty()) warn("finger " + f.name, "no pad links declared");
    for (int p : f.pad_links) {
      if (model.links[static_cast<size_t>(p)].collisions.empty()) {
        warn("finger " + f.name, "pad link " + model.links[static_cast<size_t>(p)].name +
                                     " has no collision geometry");
      }
    }
  }
  for (size_t i = 1; i < model.links.size(); ++i) {
    const Link& l = model.links[i];
    if (l.collisions.empty() && l.child_joints.empty()) {
      info("link " + l.name, "leaf link without collision geometry (a frame)");
    }
  }
  if (model.links[static_cast<size_t>(model.palm_link)].collisions.empty()) {
    warn("palm", "palm link " + model.links[static_cast<size_t>(model.palm_link)].name +
                     " has no collision geometry");
  }
  for (const SynergyBasis& s : model.synergies) {
    const Eigen::MatrixXd G = s.S.transpose() * s.S;
    const double dev = (G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff();
    info("synergy " + s.name, std::to_string(s.S.cols()) + " columns" +
                                  (dev < 1e-9 ? ", orthonormal" : ", not orthonormal") +
                                  (s.explained_variance.size() ? ", with explained variances" : ""));
    if (s.explained_variance.size() > 0 && dev > 1e-6) {
      warn("synergy " + s.name, "has explained variances (PCA) but its columns are not orthonormal");
    }
    if (!WithinLimits(model, s.q0, 1e-9)) warn("synergy " + s.name, "q0 is outside the joint limits");
  }
  if (!model.postures.empty()) {
    info("postures", std::to_string(model.postures.size()) + " named postures");
  }
  return out;
}

}  // namespace graspq::kinematics
