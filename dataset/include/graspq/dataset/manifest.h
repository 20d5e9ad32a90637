#pragma once
/// \file
/// The dataset manifest (docs/formats/dataset.md): which objects, which hands, which planner options, which
/// dataset seed. Parsing checks everything a run needs before any work starts: unknown keys, missing files,
/// empty globs, bad values and duplicate jobs are InputErrors naming the manifest file and the entry.

#include <cstdint>
#include <string>
#include <vector>

namespace graspq::dataset {

/// The manifest format version this build reads and writes ("graspq_dataset": 1).
inline constexpr int kManifestVersion = 1;

/// One object of the dataset, after glob expansion (one entry per file).
struct ObjectEntry {
  std::string name;        ///< Job-key part: the entry's "name", else the file stem (sanitised to [A-Za-z0-9._-]).
  std::string path;        ///< Mesh file, resolved against the manifest's directory.
  std::string path_as_written;  ///< The path (or the glob match relative to the manifest) as in the manifest.
  double scale = 1.0;      ///< File units to metres (> 0).
  double size = 0.0;       ///< > 0: the longest bounding-box edge is scaled to this [m] (wins over scale).
  std::string repair = "auto";  ///< objects::RepairMode name: auto, topology, wrap, none.
  std::string where;       ///< "objects[2]" (+ " (glob match 'x.obj')"): names the entry in messages.
};

/// One hand of the dataset.
struct HandEntry {
  std::string name;        ///< Job-key part: the entry's "name", else the URDF file stem.
  std::string urdf;        ///< URDF, resolved against the manifest's directory.
  std::string sidecar;     ///< Actuation sidecar ("" = <urdf stem>.actuation.yaml beside the URDF).
  std::string urdf_as_written, sidecar_as_written;
  std::string where;       ///< "hands[1]".
};

/// A parsed manifest.
struct Manifest {
  std::string file;        ///< The manifest's path as given.
  std::string name;        ///< Optional "name" (free text).
  std::uint64_t seed = 0;  ///< Dataset seed: every job's seed derives from it and the job key (jobs.h).
  std::vector<ObjectEntry> objects;
  std::vector<HandEntry> hands;
  /// The "planner" object as JSON text (canonical: sorted keys, no spaces). Its keys are checked by the
  /// caller that turns them into planner options (apps/commands/dataset_request.h), before any work.
  std::string planner_json = "{}";
};

/// Reads and checks a manifest (JSON). Relative paths are resolved against the manifest's directory;
/// "glob" entries expand to their matches, sorted by path. Throws InputError naming the file and the entry
/// ("small.json: objects[1].scale: expected a positive number, got -1") for: unreadable file, bad JSON, a
/// missing or unknown key, a wrong type or value, a missing object or hand file, a glob with no match,
/// an entry with both "path" and "glob", and two entries that give the same job key (both named).
Manifest ParseManifest(const std::string& path);

/// Same from JSON text; `file` names it in messages and its directory resolves relative paths.
Manifest ParseManifestText(const std::string& text, const std::string& file);

}  // namespace graspq::dataset
