#pragma once
/// \file
/// Conversions at the Python boundary: numpy arrays (or anything numpy.asarray accepts) to Eigen
/// values with their shape, dtype and finiteness checked, Eigen to numpy, and nlohmann::json to and
/// from Python objects. Every check throws graspq::InputError (Python ValueError) naming the
/// argument and the expected shape, e.g. "positions: expected shape (n, 3), got (4, 2)". Strided
/// (non-contiguous) arrays are accepted; nothing is ever broadcast except a documented scalar.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

namespace graspq::python {

namespace py = pybind11;

/// A matrix argument: `rows` / `cols` < 0 mean "any". Real (float or integer) dtypes only, finite
/// entries only, exactly two dimensions. `shape_text` is the expected shape as shown in messages,
/// e.g. "(n, 3)".
Eigen::MatrixXd ToMatrix(py::handle obj, const char* name, Eigen::Index rows, Eigen::Index cols,
                         const char* shape_text);
/// A vector argument (one dimension, `size` < 0 means any).
Eigen::VectorXd ToVector(py::handle obj, const char* name, Eigen::Index size,
                         const char* shape_text);
/// A 3-vector argument, shape (3,).
Eigen::Vector3d ToVector3(py::handle obj, const char* name);
/// A per-contact value: a Python/numpy scalar (the same for every contact) or an array of shape
/// (n,). Finite.
Eigen::VectorXd ToPerContact(py::handle obj, const char* name, Eigen::Index n);
/// A stack of matrices, shape (k, rows, cols) (`k`, `rows`, `cols` < 0: any).
std::vector<Eigen::MatrixXd> ToMatrixStack(py::handle obj, const char* name, Eigen::Index k,
                                           Eigen::Index rows, Eigen::Index cols,
                                           const char* shape_text);
/// A finite Python float (or anything float() accepts that is a real number).
double ToFinite(py::handle obj, const char* name);

/// A copy of an Eigen matrix as a new numpy array (rows × cols, float64).
py::array_t<double> ToNumpy(const Eigen::MatrixXd& m);
/// A copy of an Eigen vector as a new 1-D numpy array.
py::array_t<double> ToNumpy(const Eigen::VectorXd& v);

/// nlohmann::json → dict / list / str / int / float / bool / None.
py::object JsonToPython(const nlohmann::json& j);
/// A dict / list / scalar (as json.dumps would accept) → nlohmann::json. Throws InputError naming
/// `name` for an unsupported type or a non-finite float (JSON has no NaN).
nlohmann::json PythonToJson(py::handle obj, const std::string& name);

}  // namespace graspq::python
