# graspq::dataset — grasp datasets at scale: the manifest, its jobs and their seeds, the per-job HDF5 files
# (written atomically), the resumable sharded run loop, status and merge. Planning itself is a callback
# (apps/commands/dataset_plan.cc plans with graspq::planner), so this module needs no planner headers.
# HDF5 (Debian's libhdf5, C API) stays inside src/ (hdf5_handles.h, job_file.cc, merge.cc).
graspq_add_library(dataset
  SOURCES
    src/manifest.cc
    src/jobs.cc
    src/job_record.cc
    src/job_file.cc
    src/hdf5_handles.cc
    src/dataset_index.cc
    src/run.cc
    src/status.cc
    src/merge.cc
  PUBLIC_DEPS graspq::common graspq::experiments
  PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> PkgConfig::GRASPQ_HDF5)
