#pragma once
/// \file
/// Umbrella header of graspq::kinematics: hand models (URDF + actuation sidecar), forward kinematics,
/// Jacobians, actuation and synergy matrices. Frames and conventions: docs/hands.md.
#include "graspq/kinematics/actuation.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/kinematics/jacobian.h"
#include "graspq/kinematics/resource_uri.h"
#include "graspq/kinematics/sidecar_draft.h"
#include "graspq/kinematics/synergy.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/kinematics/validation.h"
