#pragma once
/// \file
/// One Bind* function per C++ library (python/src/<library>.cc), called by module.cc, and the Python
/// view of a grasp that several of them share.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "io/grasp_json.h"

namespace graspq::python {

namespace py = pybind11;

/// A grasp as Python sees it: the library value plus what its JSON document carried (the
/// robustness fields of `graspq score`, the max_force sources). Built from arrays or from the CLI's
/// grasp JSON (apps/io/grasp_json.h).
struct PyGrasp {
  app::ParsedGrasp parsed;  ///< SI units, validated.
  /// The document it was read from (robustness fields are read from here; for a grasp built from
  /// arrays: GraspToJson of it).
  nlohmann::json doc;
  std::string source = "<python>";  ///< Names the grasp in error messages.
};

/// The Python Hand: an immutable model shared by copies (the planner binding takes it as is).
struct PyHand {
  std::shared_ptr<const kinematics::HandModel> model;
  std::string urdf;  ///< the path it was loaded from (recorded by plan results, as the CLI's --hand)
};

/// The Python Object: an immutable model shared by copies.
struct PyObject {
  std::shared_ptr<const objects::ObjectModel> model;
  std::string path;  ///< the file it was loaded from (recorded by plan results, as the CLI's --object)
};

/// A grasp from a parsed grasp JSON document (io.cc); `source` names it in error messages.
PyGrasp GraspFromDocument(const nlohmann::json& doc, const std::string& source);

void BindQuality(py::module_& m);     ///< graspq._graspq.quality and Grasp (quality.cc).
void BindIo(py::module_& m);          ///< Grasp JSON, score (io.cc).
void BindKinematics(py::module_& m);  ///< Hand (kinematics.cc).
void BindObjects(py::module_& m);     ///< Object (objects.cc).
void BindPlanner(py::module_& m);     ///< plan, PlanResult (planner.cc).
void BindRank(py::module_& m);        ///< rank (rank.cc).

}  // namespace graspq::python
