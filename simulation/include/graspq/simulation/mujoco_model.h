#pragma once
/// \file
/// Compiling generated MJCF with MuJoCo (2.2, Debian libmujoco-dev) into an owned mjModel. The
/// MuJoCo headers stay in src/mujoco_model.cc; callers that step the model include
/// <mujoco/mujoco.h> themselves.

#include <memory>
#include <string>

#include "graspq/simulation/mjcf_export.h"

struct mjModel_;  // MuJoCo's mjModel (typedef struct mjModel_ mjModel)
struct mjData_;   // MuJoCo's mjData

namespace graspq::simulation {

/// Frees an mjModel with mj_deleteModel.
struct MjModelDeleter {
  void operator()(mjModel_* m) const;
};
/// Frees an mjData with mj_deleteData.
struct MjDataDeleter {
  void operator()(mjData_* d) const;
};
using MjModelPtr = std::unique_ptr<mjModel_, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData_, MjDataDeleter>;

/// Compiles `doc.xml` with mj_loadXML from an in-memory virtual file system (nothing is written to
/// disk).
/// \throws InputError "MuJoCo could not compile the MJCF of hand 'H': <MuJoCo's message>
///         [; generated element at line N: <doc.OriginOfLine(N)>]" if MuJoCo rejects the model;
///         the element is named whenever MuJoCo reports a line.
MjModelPtr CompileMjcf(const MjcfDocument& doc);

/// mj_makeData for `model` (never null: throws InternalError if MuJoCo cannot allocate).
MjDataPtr MakeData(const mjModel_& model);

/// MuJoCo's version string (mj_versionString), e.g. "2.2.2".
std::string MujocoVersion();

}  // namespace graspq::simulation
