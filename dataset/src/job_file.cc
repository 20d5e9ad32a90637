// One job's HDF5 file (graspq/dataset/job_file.h). The layout is a table: each group's members are written
// and read by the same two functions, so the writer and the reader cannot drift apart.
#include "graspq/dataset/job_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "graspq/common/error.h"
#include "hdf5_handles.h"

namespace graspq::dataset {
namespace {

using h5::Handle;
using h5::Where;

Where At(const std::string& file, const std::string& path) { return {file, path}; }

void WriteQualities(hid_t grasps, const JobRecord& r, const std::string& file) {
  Handle q = h5::CreateGroup(grasps, "qualities", At(file, "/grasps"));
  for (const QualityColumn& c : r.qualities) {
    const Where w = At(file, "/grasps/qualities/" + c.name);
    Handle g = h5::CreateGroup(q.get(), c.name, At(file, "/grasps/qualities"));
    h5::WriteDoubles(g.get(), "value", c.value, w);
    if (c.bounds) {
      h5::WriteDoubles(g.get(), "lower", c.lower, w);
      h5::WriteDoubles(g.get(), "upper", c.upper, w);
    }
    h5::WriteStrings(g.get(), "status", c.status, w);
    h5::WriteAttr(g.get(), "units", c.units, w);
    h5::WriteAttr(g.get(), "conventions", c.conventions_json, w);
  }
}

std::vector<QualityColumn> ReadQualities(hid_t grasps, const std::string& file) {
  const Where w = At(file, "/grasps/qualities");
  Handle q = h5::OpenGroup(grasps, "qualities", At(file, "/grasps"));
  std::vector<QualityColumn> out;
  for (const std::string& name : h5::MemberNames(q.get(), w)) {
    const Where wq = At(file, w.path + "/" + name);
    Handle g = h5::OpenGroup(q.get(), name, w);
    QualityColumn c;
    c.name = name;
    c.value = h5::ReadDoubleVector(g.get(), "value", wq);
    c.bounds = h5::Exists(g.get(), "lower");
    if (c.bounds) {
      c.lower = h5::ReadDoubleVector(g.get(), "lower", wq);
      c.upper = h5::ReadDoubleVector(g.get(), "upper", wq);
    }
    c.status = h5::ReadStrings(g.get(), "status", wq);
    c.units = h5::ReadStringAttr(g.get(), "units", wq);
    c.conventions_json = h5::ReadStringAttr(g.get(), "conventions", wq);
    out.push_back(std::move(c));
  }
  return out;
}

void WriteAll(hid_t f, const JobRecord& r, const std::string& file) {
  const Where root = At(file, "/");
  h5::WriteAttr(f, "format", std::string(kJobFileFormat), root);
  h5::WriteAttr(f, "format_version", kJobFileVersion, root);
  h5::WriteAttr(f, "graspq_version", r.graspq_version, root);
  h5::WriteAttr(f, "manifest_id", r.manifest_id, root);
  h5::WriteAttr(f, "job_key", r.key, root);
  h5::WriteAttr(f, "job_index", r.job_index, root);
  h5::WriteAttr(f, "seed", r.seed, root);
  h5::WriteAttr(f, "dataset_seed", r.dataset_seed, root);
  h5::WriteAttr(f, "shard", r.shard, root);
  h5::WriteAttr(f, "status", std::string(JobStatusName(r.status)), root);
  h5::WriteAttr(f, "error", r.error, root);
  h5::WriteAttr(f, "seconds", r.seconds, root);
  h5::WriteAttr(f, "objective", r.objective, root);

  {
    const Where w = At(file, "/object");
    Handle g = h5::CreateGroup(f, "object", root);
    h5::WriteAttr(g.get(), "file", r.object_file, w);
    h5::WriteAttr(g.get(), "scale", r.object_scale, w);
    h5::WriteAttr(g.get(), "size", r.object_size, w);
    h5::WriteAttr(g.get(), "repair", r.object_repair, w);
    h5::WriteAttr(g.get(), "record", r.object_record_json, w);
    h5::WriteDoubles(g.get(), "pose", r.object_pose, w);
  }
  {
    const Where w = At(file, "/hand");
    Handle g = h5::CreateGroup(f, "hand", root);
    h5::WriteAttr(g.get(), "name", r.hand_name, w);
    h5::WriteAttr(g.get(), "urdf", r.hand_urdf, w);
    h5::WriteAttr(g.get(), "sidecar", r.hand_sidecar, w);
    h5::WriteStrings(g.get(), "joint_names", r.joint_names, w);
    h5::WriteStrings(g.get(), "activation_labels", r.activation_labels, w);
  }
  {
    const Where w = At(file, "/grasps");
    Handle g = h5::CreateGroup(f, "grasps", root);
    h5::WriteDoubles(g.get(), "transforms", r.transforms, w);
    h5::WriteDoubles(g.get(), "pregrasp_transforms", r.pregrasp_transforms, w);
    h5::WriteDoubles(g.get(), "joint_values", r.joint_values, w);
    h5::WriteDoubles(g.get(), "activation", r.activation, w);
    h5::WriteDoubles(g.get(), "score", r.score, w);
    h5::WriteUint8s(g.get(), "force_closure", r.force_closure, w);
    WriteQualities(g.get(), r, file);
    const Where wc = At(file, "/grasps/contacts");
    Handle c = h5::CreateGroup(g.get(), "contacts", w);
    h5::WriteInt64s(c.get(), "offsets", r.contact_offsets, wc);
    h5::WriteDoubles(c.get(), "points", r.contact_points, wc);
    h5::WriteDoubles(c.get(), "normals", r.contact_normals, wc);
    h5::WriteStrings(c.get(), "links", r.contact_links, wc);
    h5::WriteDoubles(c.get(), "max_force", r.contact_max_force, wc);
  }
  {
    const Where w = At(file, "/run");
    Handle g = h5::CreateGroup(f, "run", root);
    h5::WriteAttr(g.get(), "options", r.options_json, w);
    h5::WriteAttr(g.get(), "summary", r.summary_json, w);
  }
}

JobRecord ReadAll(hid_t f, const std::string& file) {
  const Where root = At(file, "/");
  JobRecord r;
  const std::string format = h5::ReadStringAttr(f, "format", root);
  GRASPQ_THROW_UNLESS(format == kJobFileFormat, file, ": not a graspq dataset job file (format '", format, "')");
  const std::uint64_t version = h5::ReadUintAttr(f, "format_version", root);
  GRASPQ_THROW_UNLESS(version == kJobFileVersion, file, ": job file format version ", version, ", this graspq reads ",
                      kJobFileVersion);
  r.graspq_version = h5::ReadStringAttr(f, "graspq_version", root);
  r.manifest_id = h5::ReadStringAttr(f, "manifest_id", root);
  r.key = h5::ReadStringAttr(f, "job_key", root);
  r.job_index = h5::ReadUintAttr(f, "job_index", root);
  r.seed = h5::ReadUintAttr(f, "seed", root);
  r.dataset_seed = h5::ReadUintAttr(f, "dataset_seed", root);
  r.shard = h5::ReadStringAttr(f, "shard", root);
  const std::string status = h5::ReadStringAttr(f, "status", root);
  GRASPQ_THROW_UNLESS(status == "done" || status == "failed", file, ": status '", status, "'");
  r.status = status == "done" ? JobStatus::kDone : JobStatus::kFailed;
  r.error = h5::ReadStringAttr(f, "error", root);
  r.seconds = h5::ReadDoubleAttr(f, "seconds", root);
  r.objective = h5::ReadStringAttr(f, "objective", root);
  {
    const Where w = At(file, "/object");
    Handle g = h5::OpenGroup(f, "object", root);
    r.object_file = h5::ReadStringAttr(g.get(), "file", w);
    r.object_scale = h5::ReadDoubleAttr(g.get(), "scale", w);
    r.object_size = h5::ReadDoubleAttr(g.get(), "size", w);
    r.object_repair = h5::ReadStringAttr(g.get(), "repair", w);
    r.object_record_json = h5::ReadStringAttr(g.get(), "record", w);
    r.object_pose = h5::ReadDoubles(g.get(), "pose", w);
  }
  {
    const Where w = At(file, "/hand");
    Handle g = h5::OpenGroup(f, "hand", root);
    r.hand_name = h5::ReadStringAttr(g.get(), "name", w);
    r.hand_urdf = h5::ReadStringAttr(g.get(), "urdf", w);
    r.hand_sidecar = h5::ReadStringAttr(g.get(), "sidecar", w);
    r.joint_names = h5::ReadStrings(g.get(), "joint_names", w);
    r.activation_labels = h5::ReadStrings(g.get(), "activation_labels", w);
  }
  {
    const Where w = At(file, "/grasps");
    Handle g = h5::OpenGroup(f, "grasps", root);
    r.transforms = h5::ReadDoubles(g.get(), "transforms", w);
    r.pregrasp_transforms = h5::ReadDoubles(g.get(), "pregrasp_transforms", w);
    r.joint_values = h5::ReadDoubles(g.get(), "joint_values", w);
    r.activation = h5::ReadDoubles(g.get(), "activation", w);
    r.score = h5::ReadDoubleVector(g.get(), "score", w);
    r.force_closure = h5::ReadUint8s(g.get(), "force_closure", w);
    r.qualities = ReadQualities(g.get(), file);
    const Where wc = At(file, "/grasps/contacts");
    Handle c = h5::OpenGroup(g.get(), "contacts", w);
    r.contact_offsets = h5::ReadInt64s(c.get(), "offsets", wc);
    r.contact_points = h5::ReadDoubles(c.get(), "points", wc);
    r.contact_normals = h5::ReadDoubles(c.get(), "normals", wc);
    r.contact_links = h5::ReadStrings(c.get(), "links", wc);
    r.contact_max_force = h5::ReadDoubleVector(c.get(), "max_force", wc);
  }
  {
    const Where w = At(file, "/run");
    Handle g = h5::OpenGroup(f, "run", root);
    r.options_json = h5::ReadStringAttr(g.get(), "options", w);
    r.summary_json = h5::ReadStringAttr(g.get(), "summary", w);
  }
  try {
    r.Check();
  } catch (const InternalError& e) {
    throw InputError(file + ": inconsistent job file: " + e.what());
  }
  return r;
}

void SyncFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

std::string TempPrefix(const std::string& file_name) { return "." + file_name + ".tmp-"; }

void WriteJobFile(const std::string& path, const JobRecord& record) {
  record.Check();
  const std::filesystem::path target(path);
  const std::string tmp =
      (target.parent_path() / (TempPrefix(target.filename().string()) + std::to_string(::getpid()))).string();
  try {
    Handle f = h5::CreateFile(tmp);
    WriteAll(f.get(), record, path);
    GRASPQ_THROW_UNLESS(f.Reset(), path, ": cannot flush the HDF5 file (disk full?)");
    SyncFile(tmp);
    GRASPQ_THROW_UNLESS(std::rename(tmp.c_str(), path.c_str()) == 0, path, ": cannot rename the temporary file ",
                        tmp, " into place");
  } catch (...) {
    std::remove(tmp.c_str());
    throw;
  }
}

JobRecord ReadJobFile(const std::string& path) {
  Handle f = h5::OpenFileReadOnly(path);
  return ReadAll(f.get(), path);
}

JobRecord ReadMergedJob(const std::string& merged_path, const std::string& key) {
  Handle f = h5::OpenFileReadOnly(merged_path);
  Handle jobs = h5::OpenGroup(f.get(), "jobs", At(merged_path, "/"));
  Handle g = h5::OpenGroup(jobs.get(), key, At(merged_path, "/jobs"));
  return ReadAll(g.get(), merged_path + ": /jobs/" + key);
}

}  // namespace graspq::dataset
