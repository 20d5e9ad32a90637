#pragma once
/// \file
/// A hand's opposition axis and aperture, for the planner's opposition proposal (search_space.h): the
/// direction along which its opposing fingers close on an object held between them, and how wide a
/// section the open fingers span.
///
/// The closing motion of every finger is taken from its actuators: the joints driven with a closing sign
/// move half-way from the open posture to the joint limit they close towards. Each fingertip's
/// displacement, projected on the plane orthogonal to the approach axis and taken relative to the mean
/// displacement (a motion common to every fingertip is one the wrist could make: it does not squeeze), is
/// a closing direction d; the opposition axis is their principal axis (the largest eigenvector of Σ d·dᵀ), kept
/// only if fingertips close along it from both sides (some d·o > 0 and some < 0, each at least a fifth
/// of |d|). For the bundled 3-finger gripper and the Barrett-like hand it is the line from the single
/// finger to the pair; for an anthropomorphic hand the thumb–fingers line.

#include <Eigen/Core>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"

namespace graspq::planner {

/// The hand's opposition axis in its frame H and the span of its open fingertips along it.
struct OppositionAxis {
  bool valid = false;                                ///< Fingertips close along o_H from both sides.
  Eigen::Vector3d o_H = Eigen::Vector3d::UnitX();    ///< Unit, orthogonal to the approach axis.
  double aperture = 0.0;                             ///< FingertipSpan at the open posture [m]; 0 if not valid.
};

/// The opposition axis of `hand` for the unit approach axis a_H (file comment). Hands without declared
/// fingertips or closing actuators have none (valid = false).
OppositionAxis HandOppositionAxis(const kinematics::HandModel& hand, const Eigen::Vector3d& a_H);

/// Extent of the declared fingertip points along the unit axis o_H for link poses X_H in the hand frame
/// (max − min of o_H·tip) [m]; 0 with fewer than two fingertips.
double FingertipSpan(const kinematics::HandModel& hand, const kinematics::LinkPoses& X_H, const Eigen::Vector3d& o_H);

}  // namespace graspq::planner
