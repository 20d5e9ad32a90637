#include "graspq/quality/force_limits.h"

#include <cmath>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

struct Name {
  ForceLimitModel model;
  const char* name;
};
constexpr Name kNames[] = {{ForceLimitModel::kGiven, "given"},
                           {ForceLimitModel::kPaper, "paper"},
                           {ForceLimitModel::kStatics, "statics"}};

void CheckShape(const Eigen::MatrixXd& m, Eigen::Index rows, Eigen::Index cols,
                const std::string& name) {
  GRASPQ_THROW_UNLESS(m.rows() == rows && m.cols() == cols, name, ": expected ", rows, " x ", cols,
                      ", got ", m.rows(), " x ", m.cols());
  GRASPQ_THROW_UNLESS(m.allFinite(), name, ": has a non-finite entry");
}

}  // namespace

const char* ToString(ForceLimitModel model) {
  for (const Name& n : kNames) {
    if (n.model == model) return n.name;
  }
  return "unknown";
}

std::optional<ForceLimitModel> ParseForceLimitModel(const std::string& name) {
  for (const Name& n : kNames) {
    if (name == n.name) return n.model;
  }
  return std::nullopt;
}

const char* ToString(ContactForceStatus status) {
  return status == ContactForceStatus::kBounded ? "bounded" : "unbounded";
}

void HandStatics::Validate(int num_contacts) const {
  const Eigen::Index nq = joint_torque_limits.size();
  GRASPQ_THROW_UNLESS(nq >= 1, "statics.joint_torque_limits: empty (needs one limit per joint)");
  for (Eigen::Index k = 0; k < nq; ++k) {
    GRASPQ_THROW_UNLESS(!std::isnan(joint_torque_limits[k]) && joint_torque_limits[k] > 0.0,
                        "statics.joint_torque_limits[", k,
                        "]: must be > 0 (or +inf for an unlimited joint), got ",
                        joint_torque_limits[k]);
  }
  GRASPQ_THROW_UNLESS(static_cast<int>(jacobians.size()) == num_contacts, "statics.jacobians: ",
                      jacobians.size(), " Jacobians for ", num_contacts, " contacts");
  for (std::size_t j = 0; j < jacobians.size(); ++j) {
    CheckShape(jacobians[j], 3, nq, "statics.jacobians[" + std::to_string(j) + "]");
  }
  if (!angular_jacobians.empty()) {
    GRASPQ_THROW_UNLESS(static_cast<int>(angular_jacobians.size()) == num_contacts,
                        "statics.angular_jacobians: ", angular_jacobians.size(), " Jacobians for ",
                        num_contacts, " contacts");
    for (std::size_t j = 0; j < angular_jacobians.size(); ++j) {
      CheckShape(angular_jacobians[j], 3, nq, "statics.angular_jacobians[" + std::to_string(j) + "]");
    }
  }
  const Eigen::Index ne = transmission.cols();
  if (ne > 0) CheckShape(transmission, nq, ne, "statics.transmission");
  if (structure.cols() > 0) CheckShape(structure, nq, structure.cols(), "statics.structure");
  GRASPQ_THROW_UNLESS(effort_lower.size() == ne && effort_upper.size() == ne,
                      "statics.effort_lower/effort_upper: expected ", ne,
                      " entries (one per transmission column), got ", effort_lower.size(), " and ",
                      effort_upper.size());
  for (Eigen::Index a = 0; a < ne; ++a) {
    GRASPQ_THROW_UNLESS(!std::isnan(effort_lower[a]) && effort_lower[a] <= 0.0,
                        "statics.effort_lower[", a, "]: must be <= 0 (or -inf), got ",
                        effort_lower[a]);
    GRASPQ_THROW_UNLESS(!std::isnan(effort_upper[a]) && effort_upper[a] >= 0.0,
                        "statics.effort_upper[", a, "]: must be >= 0 (or +inf), got ",
                        effort_upper[a]);
  }
  const Eigen::Index ns = structure.cols();
  GRASPQ_THROW_UNLESS((structure_lower.size() == 0 && structure_upper.size() == 0) ||
                          (structure_lower.size() == ns && structure_upper.size() == ns),
                      "statics.structure_lower/structure_upper: expected ", ns,
                      " entries each (one per structure column) or none, got ", structure_lower.size(),
                      " and ", structure_upper.size());
  for (Eigen::Index b = 0; b < structure_lower.size(); ++b) {
    GRASPQ_THROW_UNLESS(!std::isnan(structure_lower[b]) && structure_lower[b] <= 0.0,
                        "statics.structure_lower[", b, "]: must be <= 0 (or -inf), got ",
                        structure_lower[b]);
    GRASPQ_THROW_UNLESS(!std::isnan(structure_upper[b]) && structure_upper[b] >= 0.0,
                        "statics.structure_upper[", b, "]: must be >= 0 (or +inf), got ",
                        structure_upper[b]);
  }
  if (contact_caps.size() > 0) {
    GRASPQ_THROW_UNLESS(contact_caps.size() == num_contacts, "statics.contact_caps: expected ",
                        num_contacts, " entries (one per contact), got ", contact_caps.size());
    for (Eigen::Index j = 0; j < contact_caps.size(); ++j) {
      GRASPQ_THROW_UNLESS(!std::isnan(contact_caps[j]) && contact_caps[j] >= 0.0,
                          "statics.contact_caps[", j, "]: must be >= 0 (or +inf), got ",
                          contact_caps[j]);
    }
  }
}

}  // namespace graspq::quality
