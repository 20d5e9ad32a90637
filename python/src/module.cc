// The extension module graspq._graspq: error mapping and one Bind* call per library.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"

PYBIND11_MODULE(_graspq, m) {
  namespace py = pybind11;
  m.doc() = "graspq C++ bindings (use the `graspq` package, not this module directly).";
  m.attr("__version__") = graspq::kVersion;
  // Tier 1 (bad input) -> ValueError subclass with the library's message (the CLI's exit-2 text);
  // tier 2 (internal invariant, third-party failure) -> RuntimeError subclass.
  static py::exception<graspq::InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<graspq::InternalError> internal_error(m, "InternalError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const graspq::InputError& e) {
      input_error(e.what());
    } catch (const graspq::InternalError& e) {
      internal_error(e.what());
    }
  });
  graspq::python::BindQuality(m);
  graspq::python::BindIo(m);
  graspq::python::BindKinematics(m);
  graspq::python::BindObjects(m);
  graspq::python::BindPlanner(m);
  graspq::python::BindRank(m);
}
