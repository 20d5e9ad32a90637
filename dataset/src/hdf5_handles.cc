// RAII handles and typed reads/writes over HDF5's C API (src/hdf5_handles.h).
#include "hdf5_handles.h"

#include <filesystem>
#include <numeric>

#include "graspq/common/error.h"

namespace graspq::dataset::h5 {
namespace {

[[noreturn]] void Fail(const Where& w, const std::string& what) {
  throw InputError(w.Text() + ": " + what);
}

Where Sub(const Where& w, const std::string& name) { return {w.file, w.path == "/" ? "/" + name : w.path + "/" + name}; }

Handle StringType() {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), H5T_VARIABLE);
  H5Tset_cset(t.get(), H5T_CSET_UTF8);
  return t;
}

Handle Space(const std::vector<hsize_t>& dims) {
  if (dims.empty()) return Handle(H5Screate(H5S_SCALAR), H5Sclose);
  return Handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), H5Sclose);
}

void WriteRaw(hid_t parent, const std::string& name, hid_t type, const std::vector<hsize_t>& dims, const void* data,
              const Where& w) {
  const Where at = Sub(w, name);
  Handle space = Space(dims);
  Handle d(H5Dcreate2(parent, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose);
  if (!d.valid()) Fail(at, "cannot create the dataset");
  const hsize_t n = std::accumulate(dims.begin(), dims.end(), hsize_t{1}, std::multiplies<hsize_t>());
  if (n > 0 && H5Dwrite(d.get(), type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) Fail(at, "cannot write the dataset");
}

// Opens a dataset and returns its shape; checks its type class.
Handle OpenDataset(hid_t parent, const std::string& name, H5T_class_t cls, std::vector<hsize_t>* dims,
                   const Where& at) {
  if (!Exists(parent, name)) Fail(at, "missing");
  Handle d(H5Dopen2(parent, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.valid()) Fail(at, "not a readable dataset");
  Handle type(H5Dget_type(d.get()), H5Tclose);
  if (H5Tget_class(type.get()) != cls) Fail(at, "unexpected element type");
  Handle space(H5Dget_space(d.get()), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  if (rank < 0) Fail(at, "unreadable shape");
  dims->assign(static_cast<std::size_t>(rank), 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims->data(), nullptr);
  return d;
}

template <typename T>
std::vector<T> ReadNumeric(hid_t parent, const std::string& name, hid_t mem_type, H5T_class_t cls,
                           std::vector<hsize_t>* dims, const Where& w) {
  const Where at = Sub(w, name);
  Handle d = OpenDataset(parent, name, cls, dims, at);
  const hsize_t n = std::accumulate(dims->begin(), dims->end(), hsize_t{1}, std::multiplies<hsize_t>());
  std::vector<T> v(static_cast<std::size_t>(n));
  if (n > 0 && H5Dread(d.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) {
    Fail(at, "cannot read the data (corrupted file?)");
  }
  return v;
}

Handle OpenAttr(hid_t obj, const std::string& name, const Where& w) {
  if (H5Aexists(obj, name.c_str()) <= 0) Fail(w, "missing attribute '" + name + "'");
  Handle a(H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose);
  if (!a.valid()) Fail(w, "unreadable attribute '" + name + "'");
  return a;
}

void WriteAttrRaw(hid_t obj, const std::string& name, hid_t type, const void* data, const Where& w) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle a(H5Acreate2(obj, name.c_str(), type, space.get(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
  if (!a.valid() || H5Awrite(a.get(), type, data) < 0) Fail(w, "cannot write attribute '" + name + "'");
}

}  // namespace

void Quiet() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

Handle CreateFile(const std::string& path) {
  Quiet();
  Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw InputError(path + ": cannot create the HDF5 file");
  return f;
}

Handle OpenFileReadOnly(const std::string& path) {
  Quiet();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path + ": not an HDF5 file (corrupted or truncated?)");
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw InputError(path + ": cannot open the HDF5 file (corrupted or truncated?)");
  return f;
}

Handle CreateGroup(hid_t parent, const std::string& name, const Where& w) {
  Handle g(H5Gcreate2(parent, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  if (!g.valid()) Fail(Sub(w, name), "cannot create the group");
  return g;
}

Handle OpenGroup(hid_t parent, const std::string& name, const Where& w) {
  if (!Exists(parent, name)) Fail(Sub(w, name), "missing group");
  Handle g(H5Gopen2(parent, name.c_str(), H5P_DEFAULT), H5Gclose);
  if (!g.valid()) Fail(Sub(w, name), "not a readable group");
  return g;
}

bool Exists(hid_t parent, const std::string& name) { return H5Lexists(parent, name.c_str(), H5P_DEFAULT) > 0; }

void WriteAttr(hid_t obj, const std::string& name, const std::string& value, const Where& w) {
  Handle t = StringType();
  const char* p = value.c_str();
  WriteAttrRaw(obj, name, t.get(), &p, w);
}
void WriteAttr(hid_t obj, const std::string& name, double value, const Where& w) {
  WriteAttrRaw(obj, name, H5T_NATIVE_DOUBLE, &value, w);
}
void WriteAttr(hid_t obj, const std::string& name, std::uint64_t value, const Where& w) {
  WriteAttrRaw(obj, name, H5T_NATIVE_UINT64, &value, w);
}

std::string ReadStringAttr(hid_t obj, const std::string& name, const Where& w) {
  Handle a = OpenAttr(obj, name, w);
  Handle type(H5Aget_type(a.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) <= 0) {
    Fail(w, "attribute '" + name + "' is not a string");
  }
  Handle mem = StringType();
  char* p = nullptr;
  if (H5Aread(a.get(), mem.get(), &p) < 0 || p == nullptr) Fail(w, "cannot read attribute '" + name + "'");
  std::string s(p);
  H5free_memory(p);
  return s;
}

double ReadDoubleAttr(hid_t obj, const std::string& name, const Where& w) {
  Handle a = OpenAttr(obj, name, w);
  double v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_DOUBLE, &v) < 0) Fail(w, "cannot read attribute '" + name + "'");
  return v;
}

std::uint64_t ReadUintAttr(hid_t obj, const std::string& name, const Where& w) {
  Handle a = OpenAttr(obj, name, w);
  std::uint64_t v = 0;
  if (H5Aread(a.get(), H5T_NATIVE_UINT64, &v) < 0) Fail(w, "cannot read attribute '" + name + "'");
  return v;
}

void WriteDoubles(hid_t parent, const std::string& name, const DoubleArray& a, const Where& w) {
  a.Check(name);
  const std::vector<hsize_t> dims(a.shape.begin(), a.shape.end());
  WriteRaw(parent, name, H5T_IEEE_F64LE, dims, a.values.data(), w);
}
void WriteDoubles(hid_t parent, const std::string& name, const std::vector<double>& v, const Where& w) {
  WriteRaw(parent, name, H5T_IEEE_F64LE, {v.size()}, v.data(), w);
}
void WriteInt64s(hid_t parent, const std::string& name, const std::vector<std::int64_t>& v, const Where& w) {
  WriteRaw(parent, name, H5T_STD_I64LE, {v.size()}, v.data(), w);
}
void WriteUint8s(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& v, const Where& w) {
  WriteRaw(parent, name, H5T_STD_U8LE, {v.size()}, v.data(), w);
}
void WriteStrings(hid_t parent, const std::string& name, const std::vector<std::string>& v, const Where& w) {
  std::vector<const char*> p;
  p.reserve(v.size());
  for (const auto& s : v) p.push_back(s.c_str());
  Handle t = StringType();
  WriteRaw(parent, name, t.get(), {v.size()}, p.data(), w);
}

DoubleArray ReadDoubles(hid_t parent, const std::string& name, const Where& w) {
  std::vector<hsize_t> dims;
  DoubleArray a;
  a.values = ReadNumeric<double>(parent, name, H5T_NATIVE_DOUBLE, H5T_FLOAT, &dims, w);
  a.shape.assign(dims.begin(), dims.end());
  return a;
}

namespace {
template <typename T>
std::vector<T> ReadVector(hid_t parent, const std::string& name, hid_t mem, H5T_class_t cls, const Where& w) {
  std::vector<hsize_t> dims;
  std::vector<T> v = ReadNumeric<T>(parent, name, mem, cls, &dims, w);
  if (dims.size() != 1) Fail(Sub(w, name), "expected a one-dimensional dataset");
  return v;
}
}  // namespace

std::vector<double> ReadDoubleVector(hid_t parent, const std::string& name, const Where& w) {
  return ReadVector<double>(parent, name, H5T_NATIVE_DOUBLE, H5T_FLOAT, w);
}
std::vector<std::int64_t> ReadInt64s(hid_t parent, const std::string& name, const Where& w) {
  return ReadVector<std::int64_t>(parent, name, H5T_NATIVE_INT64, H5T_INTEGER, w);
}
std::vector<std::uint8_t> ReadUint8s(hid_t parent, const std::string& name, const Where& w) {
  return ReadVector<std::uint8_t>(parent, name, H5T_NATIVE_UINT8, H5T_INTEGER, w);
}

std::vector<std::string> ReadStrings(hid_t parent, const std::string& name, const Where& w) {
  const Where at = Sub(w, name);
  std::vector<hsize_t> dims;
  Handle d = OpenDataset(parent, name, H5T_STRING, &dims, at);
  if (dims.size() != 1) Fail(at, "expected a one-dimensional dataset");
  std::vector<char*> p(static_cast<std::size_t>(dims[0]), nullptr);
  std::vector<std::string> out;
  if (p.empty()) return out;
  Handle mem = StringType();
  if (H5Dread(d.get(), mem.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()) < 0) {
    Fail(at, "cannot read the strings (corrupted file?)");
  }
  for (char* s : p) out.emplace_back(s == nullptr ? "" : s);
  Handle space(H5Dget_space(d.get()), H5Sclose);
  H5Dvlen_reclaim(mem.get(), space.get(), H5P_DEFAULT, p.data());
  return out;
}

std::vector<std::string> MemberNames(hid_t group, const Where& w) {
  H5G_info_t info{};
  if (H5Gget_info(group, &info) < 0) Fail(w, "unreadable group");
  std::vector<std::string> names;
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
    if (len < 0) Fail(w, "unreadable member name");
    std::string name(static_cast<std::size_t>(len), '\0');
    H5Lget_name_by_idx(group, ".", H5_INDEX_NAME, H5_ITER_INC, i, name.data(), name.size() + 1, H5P_DEFAULT);
    names.push_back(name);
  }
  return names;
}

}  // namespace graspq::dataset::h5
