#pragma once
// Private: RAII handles over HDF5's C API and the few typed reads and writes the job files need. Every
// failure throws InputError naming the file and the object (HDF5's own error printing is switched off).
#include <hdf5.h>

#include <cstdint>
#include <string>
#include <vector>

#include "graspq/dataset/job_record.h"

namespace graspq::dataset::h5 {

/// Turns off HDF5's automatic error stack printing (the library never prints); call before any HDF5 use.
void Quiet();

/// An owned hid_t closed with `close` (H5Fclose, H5Gclose, ...).
class Handle {
 public:
  Handle() = default;
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() { Reset(); }
  Handle(Handle&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = -1; }
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      Reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = -1;
    }
    return *this;
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }
  /// Closes now; returns false if closing failed (e.g. a flush error on a file).
  bool Reset() {
    bool ok = true;
    if (id_ >= 0 && close_ != nullptr) ok = close_(id_) >= 0;
    id_ = -1;
    return ok;
  }

 private:
  hid_t id_ = -1;
  herr_t (*close_)(hid_t) = nullptr;
};

/// Where errors are reported: "<file>: <object path>".
struct Where {
  std::string file;
  std::string path;
  std::string Text() const { return file + ": " + path; }
};

Handle CreateFile(const std::string& path);  ///< Truncates.
Handle OpenFileReadOnly(const std::string& path);
Handle CreateGroup(hid_t parent, const std::string& name, const Where& w);
Handle OpenGroup(hid_t parent, const std::string& name, const Where& w);
bool Exists(hid_t parent, const std::string& name);

void WriteAttr(hid_t obj, const std::string& name, const std::string& value, const Where& w);
void WriteAttr(hid_t obj, const std::string& name, double value, const Where& w);
void WriteAttr(hid_t obj, const std::string& name, std::uint64_t value, const Where& w);
std::string ReadStringAttr(hid_t obj, const std::string& name, const Where& w);
double ReadDoubleAttr(hid_t obj, const std::string& name, const Where& w);
std::uint64_t ReadUintAttr(hid_t obj, const std::string& name, const Where& w);

void WriteDoubles(hid_t parent, const std::string& name, const DoubleArray& a, const Where& w);
void WriteDoubles(hid_t parent, const std::string& name, const std::vector<double>& v, const Where& w);
void WriteInt64s(hid_t parent, const std::string& name, const std::vector<std::int64_t>& v, const Where& w);
void WriteUint8s(hid_t parent, const std::string& name, const std::vector<std::uint8_t>& v, const Where& w);
void WriteStrings(hid_t parent, const std::string& name, const std::vector<std::string>& v, const Where& w);

DoubleArray ReadDoubles(hid_t parent, const std::string& name, const Where& w);
std::vector<double> ReadDoubleVector(hid_t parent, const std::string& name, const Where& w);
std::vector<std::int64_t> ReadInt64s(hid_t parent, const std::string& name, const Where& w);
std::vector<std::uint8_t> ReadUint8s(hid_t parent, const std::string& name, const Where& w);
std::vector<std::string> ReadStrings(hid_t parent, const std::string& name, const Where& w);

/// Names of the members of a group, in HDF5's name order.
std::vector<std::string> MemberNames(hid_t group, const Where& w);

}  // namespace graspq::dataset::h5
