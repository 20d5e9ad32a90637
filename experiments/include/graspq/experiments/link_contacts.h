#pragma once
/// \file
/// Contacts placed at a fraction along a finger's links, on a "virtual object" (SynGrasp's
/// SGaddContact + SGmakeObject(hand)): the way the paper (Sec. IV-C, V) and the SynGrasp reference data
/// (/work/shared/golden/syngrasp/README.md) define their grasps without any object geometry.
///
/// Link numbering: the movable links of a finger, counted from the palm (1 = the link moved by the
/// finger's first joint, 4 = the distal phalanx of a 4-joint finger). Link k spans from its own frame
/// origin (the origin of joint k) to the origin of link k+1 (the next joint), or to the finger's
/// fingertip point for the last link. The contact at fraction α ∈ [0, 1] is start + α·(end − start);
/// α = 1 on the last link is the fingertip. The contact is attached to link k (its Jacobian column for
/// a joint is non-zero only for joints 1..k of that finger).
///
/// Virtual object: c = centroid of the contact points, inward normals n_i = (c − p_i)/‖c − p_i‖.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/quality/contact.h"

namespace graspq::experiments {

/// One contact: finger name, movable-link number (1-based, from the palm) and fraction α along it.
struct LinkFractionContact {
  std::string finger;  ///< HandModel::fingers name, e.g. "index".
  int link = 4;        ///< 1 … number of movable links of the finger.
  double alpha = 1.0;  ///< Fraction along the link, in [0, 1].
};

/// A grasp on a virtual object, computed at one posture.
struct VirtualObjectGrasp {
  std::vector<quality::Contact> contacts;  ///< p_WC, inward n_WC, finger and link labels (μ, f_max untouched).
  std::vector<int> links;                  ///< HandModel::links index each contact is attached to.
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< c, centroid of the contact points [m], world.
  double max_contact_distance = 0.0;       ///< max_i ‖p_i − c‖ [m] (the torque radius ρ of the study).
  Eigen::MatrixXd hand_jacobian;           ///< J, 3·nc × nq [m/rad], world, contact-major.
};

/// The movable links of finger `finger` (indices into HandModel::links), from the palm outwards, i.e. the
/// links on the path base_link → tip_link whose parent joint is movable. Throws InputError naming the
/// hand and finger if the finger is unknown or has no tip link.
std::vector<int> FingerMovableLinks(const kinematics::HandModel& hand, const std::string& finger);

/// Places the contacts at posture q (nq) with the hand root at X_WH and builds the virtual object and J.
/// Friction and force bounds of the returned contacts are left at their defaults (set them afterwards).
/// Throws InputError if q has the wrong size, a finger is unknown, a link number is out of range, α is
/// outside [0, 1], the list is empty, or a contact coincides with the centroid (no normal).
VirtualObjectGrasp BuildVirtualObjectGrasp(const kinematics::HandModel& hand, const Eigen::VectorXd& q,
                                           const std::vector<LinkFractionContact>& contacts,
                                           const Eigen::Isometry3d& X_WH = Eigen::Isometry3d::Identity());

}  // namespace graspq::experiments
