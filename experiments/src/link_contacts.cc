#include "graspq/experiments/link_contacts.h"

#include <algorithm>
#include <cmath>

#include "graspq/common/error.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/jacobian.h"

namespace graspq::experiments {

std::vector<int> FingerMovableLinks(const kinematics::HandModel& hand, const std::string& finger) {
  const int f = hand.FingerIndex(finger);
  const kinematics::Finger& fg = hand.fingers[static_cast<size_t>(f)];
  GRASPQ_THROW_UNLESS(fg.tip_link >= 0, "hand '", hand.name, "': finger '", finger,
                      "' has no tip link (needed to place contacts along its links)");
  std::vector<int> chain;
  int link = fg.tip_link;
  while (link >= 0) {
    const kinematics::Link& l = hand.links[static_cast<size_t>(link)];
    if (l.parent_joint >= 0 && hand.joints[static_cast<size_t>(l.parent_joint)].movable()) {
      chain.push_back(link);
    }
    if (link == fg.base_link) break;
    link = l.parent_link;
  }
  GRASPQ_THROW_UNLESS(link == fg.base_link, "hand '", hand.name, "': finger '", finger,
                      "': tip link is not a descendant of the base link");
  std::reverse(chain.begin(), chain.end());
  GRASPQ_THROW_UNLESS(!chain.empty(), "hand '", hand.name, "': finger '", finger, "' has no movable links");
  return chain;
}

VirtualObjectGrasp BuildVirtualObjectGrasp(const kinematics::HandModel& hand, const Eigen::VectorXd& q,
                                           const std::vector<LinkFractionContact>& contacts,
                                           const Eigen::Isometry3d& X_WH) {
  GRASPQ_THROW_UNLESS(!contacts.empty(), "virtual-object grasp: no contacts given");
  kinematics::CheckJointVector(hand, q, "posture q");
  const kinematics::LinkPoses X_WL = kinematics::ForwardKinematics(hand, X_WH, q);
  VirtualObjectGrasp g;
  std::vector<kinematics::WorldLinkPoint> points;
  for (size_t i = 0; i < contacts.size(); ++i) {
    const LinkFractionContact& c = contacts[i];
    const std::vector<int> chain = FingerMovableLinks(hand, c.finger);
    const int n = static_cast<int>(chain.size());
    GRASPQ_THROW_UNLESS(c.link >= 1 && c.link <= n, "contact ", i, ": link ", c.link, " of finger '",
                        c.finger, "' is out of range 1..", n);
    GRASPQ_THROW_UNLESS(std::isfinite(c.alpha) && c.alpha >= 0.0 && c.alpha <= 1.0, "contact ", i,
                        ": alpha ", c.alpha, " is outside [0, 1]");
    const int link = chain[static_cast<size_t>(c.link - 1)];
    const Eigen::Vector3d start = X_WL[static_cast<size_t>(link)].translation();
    Eigen::Vector3d end;
    if (c.link < n) {
      end = X_WL[static_cast<size_t>(chain[static_cast<size_t>(c.link)])].translation();
    } else {
      const kinematics::Finger& fg = hand.fingers[static_cast<size_t>(hand.FingerIndex(c.finger))];
      end = kinematics::PointInWorld(X_WL, fg.tip_link, fg.p_tip_L);
    }
    quality::Contact contact;
    contact.p_WC = start + c.alpha * (end - start);
    contact.finger = c.finger;
    contact.link = hand.links[static_cast<size_t>(link)].name;
    g.contacts.push_back(contact);
    g.links.push_back(link);
    points.push_back({link, contact.p_WC});
  }
  g.center.setZero();
  for (const auto& c : g.contacts) g.center += c.p_WC;
  g.center /= static_cast<double>(g.contacts.size());
  for (size_t i = 0; i < g.contacts.size(); ++i) {
    const Eigen::Vector3d d = g.center - g.contacts[i].p_WC;
    const double len = d.norm();
    GRASPQ_THROW_UNLESS(len > 1e-12, "contact ", i, " (finger '", contacts[i].finger, "', link ",
                        contacts[i].link, ", alpha ", contacts[i].alpha,
                        ") coincides with the contact centroid: no virtual-object normal");
    g.contacts[i].n_WC = d / len;
    g.max_contact_distance = std::max(g.max_contact_distance, len);
  }
  g.hand_jacobian = kinematics::HandJacobian(hand, X_WL, points);
  return g;
}

}  // namespace graspq::experiments
