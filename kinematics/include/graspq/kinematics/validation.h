#pragma once
/// \file
/// A report on a loaded hand (loading already threw for hard errors): things a user should know about,
/// e.g. joints no actuator drives, links without collision geometry, postures outside limits.

#include <string>
#include <vector>

#include "graspq/common/diagnostics.h"
#include "graspq/kinematics/hand_model.h"

namespace graspq::kinematics {

/// One finding of ValidateHand.
struct ValidationIssue {
  Severity severity = Severity::kInfo;
  std::string where;    ///< Element concerned, e.g. "joint index_j2", "finger thumb", "synergy pca".
  std::string message;
};

/// Checks a loaded model and lists findings (never throws for a model LoadHand returned):
/// warnings for independent joints driven by no actuator, infinite effort limits, missing fingertips,
/// pad links without geometry, synergy bases whose columns are not unit/orthogonal where PCA promises it;
/// infos for counts (nq, mimic joints, links with geometry).
std::vector<ValidationIssue> ValidateHand(const HandModel& model);

}  // namespace graspq::kinematics
