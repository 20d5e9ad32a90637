#pragma once
/// \file
/// The grasp matrix G, mapping stacked contact forces (world components, contact-major) to the object
/// wrench about a reference point c.

#include <vector>

#include <Eigen/Core>

#include "graspq/quality/contact.h"

namespace graspq::quality {

/// Centroid of the contact points. Throws InputError if `contacts` is empty.
Eigen::Vector3d ContactCentroid(const std::vector<Contact>& contacts);

/// Largest distance from `c` to a contact point (the default torque radius ρ when no object is known).
double MaxContactDistance(const std::vector<Contact>& contacts, const Eigen::Vector3d& c);

/// Hard-finger grasp matrix, 6 × 3·nc. Column block i is [I₃; [p_i − c]× / torque_scale]: rows 0–2 are the
/// force, rows 3–5 the moment about c (divided by torque_scale, in N·m / torque_scale), world axes.
/// The 3 force components of each contact are world x, y, z (not contact-frame components).
/// Throws InputError if torque_scale ≤ 0 or not finite.
Eigen::MatrixXd ComputeGraspMatrix(const std::vector<Contact>& contacts, const Eigen::Vector3d& c,
                                   double torque_scale = 1.0);

/// Skew-symmetric cross-product matrix [v]× such that [v]× u = v × u.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

}  // namespace graspq::quality
