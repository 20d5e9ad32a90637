#pragma once
/// \file
/// One job's HDF5 file (layout in docs/formats/dataset.md): written atomically (a temporary file beside the
/// target, closed and fsync'ed, then renamed), so that a killed job leaves no partial file under the
/// target name; read back with every array checked.

#include <string>

#include "graspq/dataset/job_record.h"

namespace graspq::dataset {

/// The "format" attribute of a job file and its version.
inline constexpr const char* kJobFileFormat = "graspq-dataset-job";
inline constexpr std::uint64_t kJobFileVersion = 1;

/// Writes `record` to `path` atomically. Throws InternalError if the record's arrays disagree, InputError
/// naming the path if the file cannot be written (nothing is left at `path` then; the temporary is removed).
void WriteJobFile(const std::string& path, const JobRecord& record);

/// Reads a job file. Throws InputError naming the file and the object ("x.h5: /grasps/transforms: missing")
/// if it is not an HDF5 file, not a job file of this version, truncated or inconsistent.
JobRecord ReadJobFile(const std::string& path);

/// The temporary-file prefix WriteJobFile uses for `path` (".<name>.tmp-"): status reports such leftovers
/// of killed jobs, and a rerun removes them.
std::string TempPrefix(const std::string& file_name);

}  // namespace graspq::dataset

namespace graspq::dataset {

/// Reads job `key` of a merged dataset file (merge.h: /jobs/<key>), checked like ReadJobFile. Throws
/// InputError naming the file and the job if it is not there or does not read.
JobRecord ReadMergedJob(const std::string& merged_path, const std::string& key);

}  // namespace graspq::dataset
