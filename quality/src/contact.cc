#include "graspq/quality/contact.h"

#include <cmath>

#include <Eigen/Geometry>

#include "graspq/common/error.h"

namespace graspq::quality {
namespace {

bool AllFinite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

void Contact::Validate(int index) const {
  GRASPQ_THROW_UNLESS(AllFinite(p_WC), "contact ", index, ": position is not finite (",
                      p_WC.transpose(), ")");
  GRASPQ_THROW_UNLESS(AllFinite(n_WC), "contact ", index, ": normal is not finite (",
                      n_WC.transpose(), ")");
  GRASPQ_THROW_UNLESS(n_WC.norm() > 1e-12, "contact ", index, ": normal has zero length");
  GRASPQ_THROW_UNLESS(std::isfinite(friction) && friction >= 0.0, "contact ", index,
                      ": friction must be a finite number >= 0, got ", friction);
  GRASPQ_THROW_UNLESS(std::isfinite(max_force) && max_force >= 0.0, "contact ", index,
                      ": max_force must be a finite number >= 0, got ", max_force);
  GRASPQ_THROW_UNLESS(std::isfinite(torsional_friction) && torsional_friction >= 0.0, "contact ",
                      index, ": torsional_friction must be a finite number >= 0, got ",
                      torsional_friction);
  if (t1_WC) {
    GRASPQ_THROW_UNLESS(AllFinite(*t1_WC), "contact ", index, ": tangent is not finite");
    const Eigen::Vector3d n = n_WC.normalized();
    const Eigen::Vector3d t = *t1_WC - n.dot(*t1_WC) * n;
    GRASPQ_THROW_UNLESS(t.norm() > 1e-9 * std::max(1.0, t1_WC->norm()), "contact ", index,
                        ": tangent is zero or parallel to the normal");
  }
}

Eigen::Vector3d DefaultTangent(const Eigen::Vector3d& n) {
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::abs(n[k]) < std::abs(n[axis])) axis = k;
  }
  return n.cross(Eigen::Vector3d::Unit(axis)).normalized();
}

Eigen::Matrix3d ContactFrame(const Contact& contact) {
  const Eigen::Vector3d n = contact.n_WC.normalized();
  Eigen::Vector3d t1;
  if (contact.t1_WC) {
    t1 = (*contact.t1_WC - n.dot(*contact.t1_WC) * n).normalized();
  } else {
    t1 = DefaultTangent(n);
  }
  Eigen::Matrix3d R;
  R.col(0) = t1;
  R.col(1) = n.cross(t1);
  R.col(2) = n;
  return R;
}

void ValidateContacts(const std::vector<Contact>& contacts) {
  GRASPQ_THROW_UNLESS(!contacts.empty(), "contacts: the grasp has no contacts");
  for (std::size_t i = 0; i < contacts.size(); ++i) contacts[i].Validate(static_cast<int>(i));
}

}  // namespace graspq::quality
