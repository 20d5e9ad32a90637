#include "convert.h"

#include <cmath>
#include <sstream>

#include "graspq/common/error.h"

namespace graspq::python {
namespace {

std::string ShapeOf(const py::array& a) {
  std::ostringstream s;
  s << "(";
  for (py::ssize_t k = 0; k < a.ndim(); ++k) s << (k ? ", " : "") << a.shape(k);
  if (a.ndim() == 1) s << ",";
  s << ")";
  return s.str();
}

/// numpy.asarray(obj) with a real dtype, or InputError naming the argument.
py::array AsRealArray(py::handle obj, const char* name, const char* shape_text) {
  if (obj.is_none()) {
    throw InputError(internal::Concat(name, ": expected an array of shape ", shape_text, ", got None"));
  }
  py::array a = py::array::ensure(obj);
  if (!a) {
    throw InputError(internal::Concat(name, ": expected an array of shape ", shape_text,
                                      ", got an object numpy cannot convert (ragged or not numeric)"));
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw InputError(internal::Concat(name, ": expected a real (float or integer) array of shape ",
                                      shape_text, ", got dtype ",
                                      std::string(py::str(a.dtype()))));
  }
  return py::array_t<double, py::array::forcecast>::ensure(a);
}

void CheckFinite(double v, const char* name, const std::string& where) {
  if (!std::isfinite(v)) {
    throw InputError(internal::Concat(name, where, ": must be finite, got ", v));
  }
}

}  // namespace

Eigen::MatrixXd ToMatrix(py::handle obj, const char* name, Eigen::Index rows, Eigen::Index cols,
                         const char* shape_text) {
  const py::array a = AsRealArray(obj, name, shape_text);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols)) {
    throw InputError(internal::Concat(name, ": expected shape ", shape_text, ", got ", ShapeOf(a)));
  }
  const auto v = py::array_t<double>(a).unchecked<2>();
  Eigen::MatrixXd m(v.shape(0), v.shape(1));
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    for (py::ssize_t j = 0; j < v.shape(1); ++j) {
      m(i, j) = v(i, j);
      if (!std::isfinite(m(i, j))) CheckFinite(m(i, j), name, internal::Concat("[", i, ", ", j, "]"));
    }
  }
  return m;
}

Eigen::VectorXd ToVector(py::handle obj, const char* name, Eigen::Index size,
                         const char* shape_text) {
  const py::array a = AsRealArray(obj, name, shape_text);
  if (a.ndim() != 1 || (size >= 0 && a.shape(0) != size)) {
    throw InputError(internal::Concat(name, ": expected shape ", shape_text, ", got ", ShapeOf(a)));
  }
  const auto v = py::array_t<double>(a).unchecked<1>();
  Eigen::VectorXd out(v.shape(0));
  for (py::ssize_t i = 0; i < v.shape(0); ++i) {
    out[i] = v(i);
    if (!std::isfinite(out[i])) CheckFinite(out[i], name, internal::Concat("[", i, "]"));
  }
  return out;
}

Eigen::Vector3d ToVector3(py::handle obj, const char* name) {
  return ToVector(obj, name, 3, "(3,)");
}

Eigen::VectorXd ToPerContact(py::handle obj, const char* name, Eigen::Index n) {
  const std::string shape = internal::Concat("(", n, ",) or a scalar");
  const py::array a = AsRealArray(obj, name, shape.c_str());
  if (a.ndim() == 0) {
    const double v = py::array_t<double>(a).at();
    CheckFinite(v, name, "");
    return Eigen::VectorXd::Constant(n, v);
  }
  return ToVector(a, name, n, shape.c_str());
}

std::vector<Eigen::MatrixXd> ToMatrixStack(py::handle obj, const char* name, Eigen::Index k,
                                           Eigen::Index rows, Eigen::Index cols,
                                           const char* shape_text) {
  const py::array a = AsRealArray(obj, name, shape_text);
  if (a.ndim() != 3 || (k >= 0 && a.shape(0) != k) || (rows >= 0 && a.shape(1) != rows) ||
      (cols >= 0 && a.shape(2) != cols)) {
    throw InputError(internal::Concat(name, ": expected shape ", shape_text, ", got ", ShapeOf(a)));
  }
  const auto v = py::array_t<double>(a).unchecked<3>();
  std::vector<Eigen::MatrixXd> out;
  for (py::ssize_t s = 0; s < v.shape(0); ++s) {
    Eigen::MatrixXd m(v.shape(1), v.shape(2));
    for (py::ssize_t i = 0; i < v.shape(1); ++i) {
      for (py::ssize_t j = 0; j < v.shape(2); ++j) {
        m(i, j) = v(s, i, j);
        if (!std::isfinite(m(i, j))) {
          CheckFinite(m(i, j), name, internal::Concat("[", s, ", ", i, ", ", j, "]"));
        }
      }
    }
    out.push_back(std::move(m));
  }
  return out;
}

double ToFinite(py::handle obj, const char* name) {
  const py::array a = AsRealArray(obj, name, "() (a real number)");
  if (a.ndim() != 0) {
    throw InputError(internal::Concat(name, ": expected a real number, got an array of shape ", ShapeOf(a)));
  }
  const double v = py::array_t<double>(a).at();
  CheckFinite(v, name, "");
  return v;
}

py::array_t<double> ToNumpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto w = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) w(i, j) = m(i, j);
  }
  return a;
}

py::array_t<double> ToNumpy(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  auto w = a.mutable_unchecked<1>();
  for (Eigen::Index i = 0; i < v.size(); ++i) w(i) = v[i];
  return a;
}

py::object JsonToPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(JsonToPython(e));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = JsonToPython(it.value());
      return std::move(d);
    }
    default:
      throw InternalError("JsonToPython: unsupported JSON value type");
  }
}

nlohmann::json PythonToJson(py::handle obj, const std::string& name) {
  if (obj.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(obj)) return obj.cast<bool>();
  if (py::isinstance<py::int_>(obj)) return obj.cast<std::int64_t>();
  if (py::isinstance<py::float_>(obj)) {
    const double v = obj.cast<double>();
    if (!std::isfinite(v)) throw InputError(internal::Concat(name, ": must be finite, got ", v));
    return v;
  }
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::isinstance<py::dict>(obj)) {
    nlohmann::json out = nlohmann::json::object();
    for (auto item : obj.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first)) {
        throw InputError(internal::Concat(name, ": dictionary keys must be strings"));
      }
      const std::string key = item.first.cast<std::string>();
      out[key] = PythonToJson(item.second, name + "." + key);
    }
    return out;
  }
  if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj) ||
      py::isinstance<py::array>(obj)) {
    py::object seq = py::isinstance<py::array>(obj) ? obj.attr("tolist")() : py::reinterpret_borrow<py::object>(obj);
    nlohmann::json out = nlohmann::json::array();
    std::size_t k = 0;
    for (auto e : seq) out.push_back(PythonToJson(e, internal::Concat(name, "[", k++, "]")));
    return out;
  }
  // numpy scalars (float64, int64, ...).
  if (py::hasattr(obj, "item") && py::hasattr(obj, "dtype")) return PythonToJson(obj.attr("item")(), name);
  throw InputError(internal::Concat(name, ": cannot be written as JSON (type ",
                                    std::string(py::str(obj.get_type().attr("__name__"))), ")"));
}

}  // namespace graspq::python
