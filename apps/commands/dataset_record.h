#pragma once
/// \file
/// A planning run of one dataset job as a dataset::JobRecord (the arrays of its HDF5 file): wrist poses,
/// joint values, activations, every measure with its status and conventions, the ragged contacts, the object
/// and hand records, and the options and summary of the `graspq plan` document (apps/io/plan_json.h).

#include "graspq/dataset/job_record.h"
#include "graspq/dataset/manifest.h"
#include "io/plan_json.h"

namespace graspq::app {

/// The record of a finished PlanGrasps run (identity fields are left to dataset::RunDataset). The measures
/// are the columns Q_S, Q_F, Q_U (value = certified lower bound, lower, upper, status), Q_U_worst (robust_qu),
/// PCR and PGR when the objective computed them, in name order.
dataset::JobRecord MakeJobRecord(const PlanJsonInput& input, const dataset::ObjectEntry& object,
                                 const dataset::HandEntry& hand);

}  // namespace graspq::app
