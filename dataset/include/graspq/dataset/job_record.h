#pragma once
/// \file
/// What one job's HDF5 file holds (docs/formats/dataset.md, "Job files"), as plain arrays: the planner's
/// grasps of one (object, hand) pair, their measures with statuses and conventions, the ragged contacts, the
/// object and hand records and the run summary. Filled by the caller that planned (apps/commands/
/// dataset_record.cc) and by ReadJobFile; written by WriteJobFile.

#include <cstdint>
#include <string>
#include <vector>

namespace graspq::dataset {

/// A row-major array of doubles with its shape (e.g. {n, 4, 4}).
struct DoubleArray {
  std::vector<std::size_t> shape;
  std::vector<double> values;  ///< Product of shape entries.
  /// Throws InternalError unless values.size() is the product of the shape.
  void Check(const std::string& name) const;
  bool operator==(const DoubleArray& o) const { return shape == o.shape && values == o.values; }
};

/// One measure of every grasp (grasps/qualities/<name>): value, certified bounds when it has them, status.
struct QualityColumn {
  std::string name;                  ///< "Q_S", "Q_F", "Q_U", "Q_U_worst", "PCR", "PGR".
  std::vector<double> value;         ///< n values (units in `units`).
  std::vector<double> lower, upper;  ///< n certified bounds when `bounds` (else empty).
  std::vector<std::string> status;   ///< n status names (e.g. "force_closure").
  std::string units;                 ///< "N", "N^2", ...
  std::string conventions_json;      ///< The conventions it was computed with (force limits, ρ, cone, ...), JSON.
  bool bounds = false;               ///< The measure has certified bounds (lower/upper are written, also for n = 0).
  bool operator==(const QualityColumn& o) const {
    return name == o.name && value == o.value && lower == o.lower && upper == o.upper && status == o.status &&
           units == o.units && conventions_json == o.conventions_json && bounds == o.bounds;
  }
};

/// The outcome of a job.
enum class JobStatus {
  kDone,    ///< Planned (possibly zero grasps: see summary's status).
  kFailed,  ///< The job threw (bad mesh, planner error): `error` says why; no grasps.
};

/// "done" / "failed".
const char* JobStatusName(JobStatus status);

/// One job's file.
struct JobRecord {
  // Identity (set by RunDataset).
  std::string manifest_id;           ///< ManifestId of the manifest the job belongs to.
  std::string key;                   ///< Job key.
  std::uint64_t job_index = 0;       ///< Index in the manifest's job list.
  std::uint64_t seed = 0;            ///< The job's planner seed.
  std::uint64_t dataset_seed = 0;
  std::string shard;                 ///< "I/N" of the run that wrote it.
  JobStatus status = JobStatus::kDone;
  std::string error;                 ///< kFailed: what() of the exception.
  std::string graspq_version;
  double seconds = 0;                ///< Wall time of the job [s].

  // Object and hand.
  std::string object_file;           ///< As written in the manifest.
  double object_scale = 1.0;
  double object_size = 0.0;          ///< 0: not resized.
  std::string object_repair;         ///< Repair mode asked for.
  std::string object_record_json;    ///< What was done to the object (repairs, proxy, volumes), JSON.
  DoubleArray object_pose;           ///< {4, 4} X_WO: the object in world (the frame of every pose and point).
  std::string hand_name;             ///< HandModel::name.
  std::string hand_urdf, hand_sidecar;  ///< As written in the manifest.
  std::vector<std::string> joint_names;        ///< nq.
  std::vector<std::string> activation_labels;  ///< nz.

  // Grasps (n rows, best first).
  DoubleArray transforms;            ///< {n, 4, 4} X_WH: wrist (hand base) pose in world, homogeneous.
  DoubleArray pregrasp_transforms;   ///< {n, 4, 4} the sampled (or refined) pre-grasp wrist pose.
  DoubleArray joint_values;          ///< {n, nq} [rad or m] after closing.
  DoubleArray activation;            ///< {n, nz} pre-shape activation.
  std::vector<double> score;         ///< n objective values.
  std::vector<std::uint8_t> force_closure;  ///< n, 1 if Q_U is force closure.
  std::vector<QualityColumn> qualities;
  // Ragged contacts: grasp i's contacts are rows contact_offsets[i] .. contact_offsets[i+1]-1.
  std::vector<std::int64_t> contact_offsets;  ///< n + 1, starts at 0.
  DoubleArray contact_points;        ///< {m, 3} p_WC [m] on the object surface.
  DoubleArray contact_normals;       ///< {m, 3} n_WC inward unit normals.
  std::vector<std::string> contact_links;     ///< m hand link names.
  std::vector<double> contact_max_force;      ///< m force bounds [N].

  std::string objective;             ///< Planner objective name.
  std::string options_json;          ///< The planner options the job ran with, JSON.
  std::string summary_json;          ///< The run summary (status, samples, rejections, timings), JSON.

  /// Number of grasps (transforms.shape[0], 0 when empty).
  std::size_t grasps() const { return transforms.shape.empty() ? 0 : transforms.shape[0]; }
  /// Throws InternalError if the arrays' sizes disagree with each other.
  void Check() const;
};

}  // namespace graspq::dataset
