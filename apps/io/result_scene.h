#pragma once
/// \file
/// From graspq's result documents to a scene (graspq::scene): the output of `graspq plan` (hand
/// configurations with contacts and measures), of `graspq rank` (its hand-configuration candidates) and
/// a grasp document as `graspq score` reads it (contacts only). Used by `graspq view` and by
/// `plan --scene`. The hand and object are reloaded from the paths/specs the document records (relative
/// paths tried as given, then beside the document).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/scene/grasp_scene.h"

namespace graspq::app {

/// The documents `graspq view` accepts.
enum class ResultKind {
  kPlan,   ///< {"command": "plan", "problem", "grasps": [...]}
  kRank,   ///< {"graspq": {"command": "rank"}, "candidates": [...]}
  kGrasp,  ///< a grasp document (docs/formats/grasp.md): {"contacts": [...], ...}
};

/// Which document `doc` is. Throws InputError "<source>: not a graspq plan result, rank result or grasp
/// document (expected ...)" otherwise.
ResultKind DetectResultKind(const nlohmann::json& doc, const std::string& source);

/// What to draw.
struct ViewOptions {
  std::string grasp = "0";    ///< A grasp index (0-based, in the document's order) or "all".
  bool pregrasp = false;      ///< Also draw the hand at the pre-grasp (plan results).
  double object_scale = 1.0;  ///< Mesh-file object: file units to metres, as given to plan/rank.
  std::string base_dir;       ///< Where relative hand/object paths are tried second ("" = none).
};

/// The selected indices: {N} or all of 0..count-1. Throws InputError "--grasp N: out of range: <source>
/// has <count> grasps (valid: 0..count-1 or all)" or for a malformed value.
std::vector<int> SelectGrasps(const std::string& grasp, int count, const std::string& source);

/// A scene input with the models it points to (owned here).
struct ResultScene {
  std::unique_ptr<kinematics::HandModel> hand;
  std::unique_ptr<objects::ObjectModel> object;
  scene::SceneInput input;  ///< Points into hand and object.
  std::vector<std::string> warnings;
  int grasp_count = 0;  ///< Grasps in the document.
};

/// Loads the models and builds the scene input for the selected grasps of any accepted document. Throws
/// InputError naming the source and field for malformed documents, missing files, a mismatching object.
ResultScene LoadResultScene(const nlohmann::json& doc, const std::string& source, const ViewOptions& options);

/// The scene input of a plan result `doc` (as `graspq plan` writes it) for already loaded models.
scene::SceneInput PlanSceneInput(const nlohmann::json& doc, const kinematics::HandModel& hand,
                                 const objects::ObjectModel& object, const std::vector<int>& grasps, bool pregrasp,
                                 const std::string& source);

/// Writes the scene to `path`: a glTF binary if it ends in .glb, the self-contained viewer page if it ends
/// in .html (atomically, apps/io/output.h). Throws InputError for another extension or if the viewer is
/// not built in (HTML).
void WriteSceneFile(const std::string& path, const scene::SceneInput& input, const std::string& title,
                    const std::string& source);

/// LoadResultScene + WriteSceneFile: the one call a command needs for a `--scene FILE` option on its own
/// JSON result (e.g. `graspq rank`: WriteResultSceneFile(path, doc, source, {"all"}) draws every
/// hand-configuration candidate; contact-set candidates are skipped). Warnings are dropped.
void WriteResultSceneFile(const std::string& path, const nlohmann::json& doc, const std::string& source,
                          const ViewOptions& options);

/// Throws InputError unless `path` ends in .glb or .html (to fail before long work).
void CheckSceneFileName(const std::string& path, const std::string& option);

}  // namespace graspq::app
