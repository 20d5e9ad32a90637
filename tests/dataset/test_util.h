#pragma once
// Shared helpers of the dataset tests: writing a manifest file, a synthetic job record.
#include <fstream>
#include <string>

#include "graspq/dataset/job_record.h"
#include "scratch_dir.h"

namespace graspq::dataset::testing {

/// Writes `text` to ScratchDir()/name and returns the path.
inline std::string WriteScratch(const std::string& name, const std::string& text) {
  const std::string path = test_support::ScratchDir() + name;
  std::ofstream(path) << text;
  return path;
}

/// A manifest over bundled files (absolute paths), with `extra` spliced into the top-level object.
inline std::string ManifestText(const std::string& objects, const std::string& hands, const std::string& extra = "") {
  return std::string("{\"graspq_dataset\": 1, \"seed\": 5, \"objects\": [") + objects + "], \"hands\": [" + hands +
         "]" + extra + "}";
}

inline std::string Obj(const std::string& file) { return "{\"path\": \"" GRASPQ_DATA_DIR "/objects/" + file + "\"}"; }
inline std::string Hand(const std::string& h) {
  return "{\"urdf\": \"" GRASPQ_DATA_DIR "/hands/" + h + "/" + h + ".urdf\"}";
}

/// A consistent record with `n` grasps of a hand with 2 joints and 1 activation, 2 contacts each; values
/// derived from `salt` so that two records differ.
inline JobRecord SyntheticRecord(std::size_t n, double salt = 0) {
  JobRecord r;
  r.manifest_id = "0123456789abcdef";
  r.key = "obj__hand";
  r.object_file = "obj.obj";
  r.object_repair = "auto";
  r.object_record_json = "{}";
  r.object_pose = {{4, 4}, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.1, 0, 0, 0, 1}};
  r.hand_name = "hand";
  r.joint_names = {"j1", "j2"};
  r.activation_labels = {"z1"};
  r.transforms.shape = {n, 4, 4};
  r.pregrasp_transforms.shape = {n, 4, 4};
  r.joint_values.shape = {n, 2};
  r.activation.shape = {n, 1};
  r.contact_offsets = {0};
  QualityColumn q{"Q_U", {}, {}, {}, {}, "N", "[]", true};
  QualityColumn p{"PCR", {}, {}, {}, {}, "N", "{}"};
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 16; ++k) {
      r.transforms.values.push_back(salt + static_cast<double>(i * 16 + static_cast<std::size_t>(k)) / 7.0);
      r.pregrasp_transforms.values.push_back(-salt - static_cast<double>(k));
    }
    r.joint_values.values.insert(r.joint_values.values.end(), {0.1 * static_cast<double>(i), 0.2 + salt});
    r.activation.values.push_back(0.5);
    r.score.push_back(1.0 + static_cast<double>(i));
    r.force_closure.push_back(i % 2 == 0 ? 1 : 0);
    q.value.push_back(0.25 * static_cast<double>(i));
    q.lower.push_back(0.25 * static_cast<double>(i));
    q.upper.push_back(0.3 * static_cast<double>(i));
    q.status.push_back(i % 2 == 0 ? "force_closure" : "not_force_closure");
    p.value.push_back(salt);
    p.status.push_back("optimal");
    for (int c = 0; c < 2; ++c) {
      r.contact_points.values.insert(r.contact_points.values.end(), {1.0 * c, 2.0, 3.0 + salt});
      r.contact_normals.values.insert(r.contact_normals.values.end(), {0.0, 0.0, 1.0});
      r.contact_links.push_back(c == 0 ? "left" : "right");
      r.contact_max_force.push_back(10.0);
    }
    r.contact_offsets.push_back(r.contact_offsets.back() + 2);
  }
  r.contact_points.shape = {2 * n, 3};
  r.contact_normals.shape = {2 * n, 3};
  r.qualities = {p, q};  // name order, as HDF5 lists them
  r.objective = "qu";
  r.options_json = "{\"grasps\":2}";
  r.summary_json = "{\"samples\":64}";
  return r;
}

}  // namespace graspq::dataset::testing
