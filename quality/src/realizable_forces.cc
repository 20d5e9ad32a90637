#include "graspq/quality/realizable_forces.h"

#include <cmath>
#include <limits>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

void CheckInputs(const std::vector<Contact>& contacts,
                 const std::vector<Eigen::MatrixXd>& jacobians, const Eigen::VectorXd& limits) {
  ValidateContacts(contacts);
  GRASPQ_THROW_UNLESS(jacobians.size() == contacts.size(), "realizable forces: got ",
                      jacobians.size(), " Jacobians for ", contacts.size(), " contacts");
  const Eigen::Index nq = limits.size();
  GRASPQ_THROW_UNLESS(nq >= 1, "joint_torque_limits: empty");
  for (Eigen::Index k = 0; k < nq; ++k) {
    GRASPQ_THROW_UNLESS(!std::isnan(limits[k]) && limits[k] > 0.0, "joint_torque_limits[", k,
                        "]: must be > 0 (or +inf for an unlimited joint), got ", limits[k]);
  }
  for (std::size_t j = 0; j < jacobians.size(); ++j) {
    GRASPQ_THROW_UNLESS(jacobians[j].rows() == 3 && jacobians[j].cols() == nq, "contact ", j,
                        ": jacobian must be 3 x ", nq, " (nq from joint_torque_limits), got ",
                        jacobians[j].rows(), " x ", jacobians[j].cols());
    GRASPQ_THROW_UNLESS(jacobians[j].allFinite(), "contact ", j,
                        ": jacobian has a non-finite entry");
  }
}

// Finger groups: same non-empty label together; an unlabelled contact alone.
void Group(const std::vector<Contact>& contacts, std::vector<int>* finger_of_contact,
           std::vector<std::string>* fingers) {
  finger_of_contact->assign(contacts.size(), -1);
  for (std::size_t j = 0; j < contacts.size(); ++j) {
    const std::string& label = contacts[j].finger;
    int g = -1;
    if (!label.empty()) {
      for (std::size_t k = 0; k < fingers->size(); ++k) {
        if ((*fingers)[k] == label) g = static_cast<int>(k);
      }
    }
    if (g < 0) {
      g = static_cast<int>(fingers->size());
      fingers->push_back(label);
    }
    (*finger_of_contact)[j] = g;
  }
}

}  // namespace

RealizableForces ComputeRealizableForces(const std::vector<Contact>& contacts,
                                         const std::vector<Eigen::MatrixXd>& jacobians,
                                         const Eigen::VectorXd& joint_torque_limits) {
  CheckInputs(contacts, jacobians, joint_torque_limits);
  RealizableForces out;
  Group(contacts, &out.finger_of_contact, &out.fingers);
  const Eigen::Index nq = joint_torque_limits.size();
  const double inf = std::numeric_limits<double>::infinity();
  out.max_normal_force = Eigen::VectorXd::Constant(static_cast<Eigen::Index>(contacts.size()), inf);
  out.limiting_joint.assign(contacts.size(), -1);
  for (std::size_t g = 0; g < out.fingers.size(); ++g) {
    Eigen::VectorXd tau = Eigen::VectorXd::Zero(nq);
    for (std::size_t j = 0; j < contacts.size(); ++j) {
      if (out.finger_of_contact[j] != static_cast<int>(g)) continue;
      tau += jacobians[j].transpose() * contacts[j].n_WC.normalized();
    }
    double scale = inf;
    int joint = -1;
    for (Eigen::Index k = 0; k < nq; ++k) {
      const double t = std::abs(tau[k]);
      if (t > 0.0 && std::isfinite(joint_torque_limits[k])) {
        const double s = joint_torque_limits[k] / t;
        if (s < scale) {
          scale = s;
          joint = static_cast<int>(k);
        }
      }
    }
    for (std::size_t j = 0; j < contacts.size(); ++j) {
      if (out.finger_of_contact[j] != static_cast<int>(g)) continue;
      out.max_normal_force[static_cast<Eigen::Index>(j)] = scale;
      out.limiting_joint[j] = joint;
    }
  }
  return out;
}

void ApplyRealizableForces(const RealizableForces& forces, std::vector<Contact>* contacts) {
  GRASPQ_THROW_UNLESS(forces.max_normal_force.size() == static_cast<Eigen::Index>(contacts->size()),
                      "realizable forces: ", forces.max_normal_force.size(), " forces for ",
                      contacts->size(), " contacts");
  for (std::size_t j = 0; j < contacts->size(); ++j) {
    const double f = forces.max_normal_force[static_cast<Eigen::Index>(j)];
    GRASPQ_THROW_UNLESS(std::isfinite(f), "contact ", j,
                        ": realizable force is unbounded (no joint torque limits it); give its "
                        "max_force explicitly");
    (*contacts)[j].max_force = f;
  }
}

bool FingerForceSet::Contains(const Eigen::VectorXd& f, double tolerance) const {
  if (f.size() != A.cols()) return false;
  return ((A * f).array() <= b.array() + tolerance).all();
}

std::vector<FingerForceSet> ComputeFingerForceSets(const std::vector<Contact>& contacts,
                                                   const std::vector<Eigen::MatrixXd>& jacobians,
                                                   const Eigen::VectorXd& joint_torque_limits) {
  CheckInputs(contacts, jacobians, joint_torque_limits);
  std::vector<int> finger_of_contact;
  std::vector<std::string> fingers;
  Group(contacts, &finger_of_contact, &fingers);
  const Eigen::Index nq = joint_torque_limits.size();
  std::vector<Eigen::Index> limited;
  for (Eigen::Index k = 0; k < nq; ++k) {
    if (std::isfinite(joint_torque_limits[k])) limited.push_back(k);
  }
  const auto nl = static_cast<Eigen::Index>(limited.size());
  std::vector<FingerForceSet> sets;
  for (std::size_t g = 0; g < fingers.size(); ++g) {
    FingerForceSet set;
    set.finger = fingers[g];
    for (std::size_t j = 0; j < contacts.size(); ++j) {
      if (finger_of_contact[j] == static_cast<int>(g)) set.contacts.push_back(static_cast<int>(j));
    }
    const auto nf = static_cast<Eigen::Index>(3 * set.contacts.size());
    set.A.resize(2 * nl, nf);
    set.b.resize(2 * nl);
    for (std::size_t c = 0; c < set.contacts.size(); ++c) {
      const Eigen::MatrixXd& J = jacobians[set.contacts[c]];
      for (Eigen::Index r = 0; r < nl; ++r) {
        const Eigen::Vector3d row = J.col(limited[r]);  // τ_k = J(:,k)·f
        set.A.block<1, 3>(r, 3 * static_cast<Eigen::Index>(c)) = row.transpose();
        set.A.block<1, 3>(nl + r, 3 * static_cast<Eigen::Index>(c)) = -row.transpose();
      }
    }
    for (Eigen::Index r = 0; r < nl; ++r) {
      set.b[r] = set.b[nl + r] = joint_torque_limits[limited[r]];
    }
    sets.push_back(std::move(set));
  }
  return sets;
}

}  // namespace graspq::quality
