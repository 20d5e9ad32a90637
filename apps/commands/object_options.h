#pragma once
/// \file
/// The object-loading options plan, rank, compare-actuation and object info share: `--repair MODE`
/// (objects::RepairMode) and `--object-size L`, the hand's scale that sets the alpha-wrap alpha and the
/// scale-sanity warnings, and the JSON record of what was done to the object.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"

namespace graspq::app {

/// Values of the object-loading options.
struct ObjectLoadArgs {
  std::string repair = "auto";  ///< auto, topology, wrap, none
  double size = 0.0;            ///< > 0: longest bounding-box edge of a mesh file scaled to this [m]
};

/// Adds `--repair auto|topology|wrap|none` and `--object-size L` (named `size_flag`) to `cmd`.
void AddObjectLoadOptions(CLI::App& cmd, ObjectLoadArgs* args, const std::string& size_flag = "--object-size");

/// Size of a hand, for alpha and the scale warnings [m].
struct HandScale {
  double span = 0.0;             ///< largest distance between two fingertips or link origins, joints at 0 (clamped to limits)
  double fingertip_width = 0.0;  ///< smallest width of a fingertip link's primitive collision shape (span / 10 if none)
};

/// The hand's span and fingertip width (see HandScale).
HandScale ComputeHandScale(const kinematics::HandModel& hand);

/// objects::LoadOptions for a mesh file: `scale`, the --repair mode, --object-size, and (if `hand` is
/// not null) the fingertip width that bounds alpha. Throws InputError naming --repair for a bad mode.
objects::LoadOptions ObjectLoadOptions(const ObjectLoadArgs& args, double scale, const HandScale* hand);

/// Loads a generated object (plan's vocabulary) or a mesh file with ObjectLoadOptions. `what` names the
/// option in messages (e.g. "--object").
objects::ObjectModel LoadObjectWithOptions(const std::string& spec, const ObjectLoadArgs& args, double scale,
                                           const HandScale* hand, const std::string& what);

/// Scale sanity: a warning (with the fix: --object-scale / --object-size) when the object's bounding
/// box is far larger than the hand's span (longest edge > 3 spans) or smaller than a fingertip
/// (longest edge < the fingertip width). Empty when plausible.
std::vector<std::string> ScaleWarnings(const objects::ObjectModel& object, const HandScale& hand);

/// {"mode", "surface", "scale", "repairs", "input_problems", "warnings", "mass_properties_from",
///  "proxy": {alpha, offset, triangles, hausdorff_input_to_proxy, hausdorff_proxy_to_input} | null,
///  "volume_input", "volume"}: what was done to the object and which surface the results use.
nlohmann::json ObjectRepairJson(const objects::ObjectModel& object);

}  // namespace graspq::app
