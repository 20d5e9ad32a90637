#include "link_motion_bound.h"

#include <algorithm>
#include <cmath>

namespace graspq::planner::internal {

double MotionBound::SafeStep(double g) const {
  if (!moving()) return std::numeric_limits<double>::infinity();
  g = std::max(0.0, g);
  if (c <= 0) return g / a;
  return 2 * g / (a + std::sqrt(a * a + 2 * c * g));  // the positive root of a·s + c·s²/2 = g
}

LinkMotionBounds::LinkMotionBounds(const kinematics::HandModel& hand, const CollisionScene& scene)
    : hand_(&hand), scene_(&scene) {
  offset_.resize(hand.joints.size(), 0.0);
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    const kinematics::Joint& joint = hand.joints[j];
    double travel = 0;
    if (joint.type == kinematics::JointType::kPrismatic && joint.q_index >= 0) {
      const kinematics::Joint& master = hand.joints[static_cast<std::size_t>(hand.q_joints[static_cast<std::size_t>(joint.q_index)])];
      const double lo = joint.multiplier * master.lower + joint.offset;
      const double hi = joint.multiplier * master.upper + joint.offset;
      travel = std::max(std::abs(lo), std::abs(hi));
    }
    offset_[j] = joint.X_PJ.translation().norm() + travel;
  }
  extent_.resize(hand.links.size(), 0.0);
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    for (const ShapeSphere& s : scene.Spheres(static_cast<int>(l))) {
      extent_[l] = std::max(extent_[l], s.p_L.norm() + s.radius);
    }
  }
}

MotionBound LinkMotionBounds::Bound(int ref, int link, const kinematics::LinkPoses& X, const Eigen::VectorXd& dq,
                                    bool origin_only) const {
  const kinematics::HandModel& hand = *hand_;
  // The tree path ref → link as joint indices: up from ref to the common ancestor, then down to link.
  std::vector<int> up, down;
  {
    std::vector<int> chain_link;  // link, parent, ..., root
    for (int l = link; l >= 0; l = hand.links[static_cast<std::size_t>(l)].parent_link) chain_link.push_back(l);
    int r = ref;
    while (std::find(chain_link.begin(), chain_link.end(), r) == chain_link.end()) {
      up.push_back(hand.links[static_cast<std::size_t>(r)].parent_joint);
      r = hand.links[static_cast<std::size_t>(r)].parent_link;
    }
    for (int l = link; l != r; l = hand.links[static_cast<std::size_t>(l)].parent_link) {
      down.push_back(hand.links[static_cast<std::size_t>(l)].parent_joint);
    }
    std::reverse(down.begin(), down.end());
  }
  std::vector<int> path = up;
  path.insert(path.end(), down.begin(), down.end());
  const double ext = origin_only ? 0.0 : extent_[static_cast<std::size_t>(link)];
  const std::size_t n = path.size();
  // Signed joint rates (up-joints turn the far side the other way), axes and origins in world.
  std::vector<double> rate(n, 0.0), R(n, 0.0);
  std::vector<Eigen::Vector3d> axis(n), origin(n);
  std::vector<bool> prismatic(n, false);
  double tail = ext;  // Σ offsets from path[i] to the link, plus the extent
  for (std::size_t i = n; i-- > 0;) {
    const kinematics::Joint& joint = hand.joints[static_cast<std::size_t>(path[i])];
    tail += offset_[static_cast<std::size_t>(path[i])];
    R[i] = tail;
    prismatic[i] = joint.type == kinematics::JointType::kPrismatic;
    if (joint.movable() && joint.q_index >= 0) {
      rate[i] = joint.multiplier * dq[joint.q_index] * (i < up.size() ? -1.0 : 1.0);
    }
    const Eigen::Isometry3d& X_WC = X[static_cast<std::size_t>(joint.child_link)];
    axis[i] = X_WC.linear() * joint.axis_J;
    origin[i] = X_WC.translation();
  }
  // First order, exact at σ = 0: the twist (v, ω) of the link relative to ref; a point within a sphere
  // (c, r) moves at most at |v(c)| + |ω|·r.
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!prismatic[i]) omega += rate[i] * axis[i];
  }
  std::vector<ShapeSphere> spheres;
  if (origin_only) {
    spheres.push_back({Eigen::Vector3d::Zero(), 0.0});
  } else {
    spheres = scene_->Spheres(link);
  }
  MotionBound b;
  for (const ShapeSphere& s : spheres) {
    const Eigen::Vector3d c_W = X[static_cast<std::size_t>(link)] * s.p_L;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      if (rate[i] == 0) continue;
      v += prismatic[i] ? Eigen::Vector3d(rate[i] * axis[i]) : Eigen::Vector3d(rate[i] * axis[i].cross(c_W - origin[i]));
    }
    b.a = std::max(b.a, v.norm() + omega.norm() * s.radius);
  }
  // Second order: |d ṗ/dσ| ≤ c along the path. For joint j, ṗ_j = θ̇_j a_j × (p − o_j): a_j turns with the
  // joints before j (Σ_{i<j} |θ̇_i|), and p − o_j changes at most at (Σ_{i≤j} |θ̇_i|)·R_j + Σ_{i>j} |θ̇_i| R_i
  // (|θ̇_i| for prismatic i); a prismatic ṗ_j = θ̇_j a_j changes only with its axis.
  std::vector<double> before(n, 0.0), after(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    before[i] = i == 0 ? 0.0 : before[i - 1] + (prismatic[i - 1] ? 0.0 : std::abs(rate[i - 1]));
  }
  for (std::size_t i = n; i-- > 0;) {
    after[i] = i + 1 == n ? 0.0 : after[i + 1] + std::abs(rate[i + 1]) * (prismatic[i + 1] ? 1.0 : R[i + 1]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double w = std::abs(rate[i]);
    if (w == 0) continue;
    if (prismatic[i]) {
      b.c += w * before[i];
    } else {
      b.c += w * ((2 * before[i] + w) * R[i] + after[i]);
    }
  }
  return b;
}

}  // namespace graspq::planner::internal
