#pragma once
/// \file
/// One Bind* function per C++ library (python/src/<library>.cc), called by module.cc, and the Python
/// view of a grasp that several of them share.

#include <string>

#include <nlohmann/json.hpp>
#include <pybind11/pybind11.h>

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

void BindQuality(py::module_& m);     ///< graspq._graspq.quality and Grasp (quality.cc).
void BindIo(py::module_& m);          ///< Grasp JSON, score (io.cc).
void BindKinematics(py::module_& m);  ///< Hand (kinematics.cc).
void BindObjects(py::module_& m);     ///< Object (objects.cc).

}  // namespace graspq::python
