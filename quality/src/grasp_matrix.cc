#include "graspq/quality/grasp_matrix.h"

#include <cmath>

#include "graspq/common/error.h"

namespace graspq::quality {

Eigen::Vector3d ContactCentroid(const std::vector<Contact>& contacts) {
  GRASPQ_THROW_UNLESS(!contacts.empty(), "contacts: the grasp has no contacts");
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Contact& c : contacts) sum += c.p_WC;
  return sum / static_cast<double>(contacts.size());
}

double MaxContactDistance(const std::vector<Contact>& contacts, const Eigen::Vector3d& c) {
  double r = 0.0;
  for (const Contact& k : contacts) r = std::max(r, (k.p_WC - c).norm());
  return r;
}

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

Eigen::MatrixXd ComputeGraspMatrix(const std::vector<Contact>& contacts, const Eigen::Vector3d& c,
                                   double torque_scale) {
  GRASPQ_THROW_UNLESS(std::isfinite(torque_scale) && torque_scale > 0.0,
                      "torque_scale must be finite and > 0, got ", torque_scale);
  const int nc = static_cast<int>(contacts.size());
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(6, 3 * nc);
  for (int i = 0; i < nc; ++i) {
    G.block<3, 3>(0, 3 * i).setIdentity();
    G.block<3, 3>(3, 3 * i) = Skew(contacts[i].p_WC - c) / torque_scale;
  }
  return G;
}

}  // namespace graspq::quality
