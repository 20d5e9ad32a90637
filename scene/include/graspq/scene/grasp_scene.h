#pragma once
/// \file
/// Builds the scene of one or more grasps (scene.h): the object at X_WO, the table and other obstacles,
/// the hand's links at the grasp posture (and optionally at the pre-grasp), the approach path, the
/// contacts coloured by finger, their inward normals, their friction cones drawn to scale and the
/// weakest wrench direction. One scene::View per grasp; meshes are shared between views.
///
/// What each node is, is recorded in its extras: "graspq_kind" is one of "object", "obstacle", "hand",
/// "link", "pregrasp_link", "approach_path", "contact", "normal", "cone", "weakest_force",
/// "weakest_moment"; contacts and cones carry their numbers (point, normal, friction, max_force, link,
/// finger, actuator). docs/formats/scene.md lists them.
///
/// Friction cones: the cone of the forces a contact can apply, { f : |f_t| ≤ μ f_n, f_n ≤ f_max }, is
/// drawn mirrored to the outside of the object (apex at the contact point, axis along the outward
/// normal −n) so that it is not hidden inside the object. Its height is f_max · cone_scale and its base
/// radius μ · f_max · cone_scale [m], cone_scale [m/N] being one number for the whole scene.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/objects/object_model.h"
#include "graspq/scene/scene.h"

namespace graspq::scene {

/// One contact to draw (world frame W).
struct ContactGlyph {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   ///< Contact point [m].
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();  ///< Unit inward normal (into the object).
  double friction = 0.5;                           ///< μ (Coulomb), ≥ 0.
  double max_force = 1.0;                          ///< f_max [N], > 0 (cone height), finite.
  std::string link;                                ///< Hand link label ("" if unknown).
  std::string finger;                              ///< Finger label: contacts are coloured by it.
  std::string actuator;                            ///< Actuator label ("" if unknown).
};

/// One grasp to show.
struct GraspGlyphs {
  std::string name = "grasp";                        ///< The view's name (grasp selector label).
  std::optional<kinematics::HandState> state;        ///< Hand at the grasp (needs SceneInput::hand).
  std::optional<kinematics::HandState> pregrasp;     ///< Hand at the pre-grasp, drawn translucent.
  std::vector<Eigen::Vector3d> approach_path_W;      ///< Wrist positions along the approach [m].
  std::vector<ContactGlyph> contacts;
  /// Unit weakest wrench direction (f [N], m / torque_radius [N]) at p_W_reference, if known.
  std::optional<Eigen::Matrix<double, 6, 1>> weakest_direction;
  Eigen::Vector3d p_W_reference = Eigen::Vector3d::Zero();  ///< Torque reference point [m].
  nlohmann::json extras = nlohmann::json::object();  ///< The grasp's numbers (measures, conventions).
};

/// An obstacle: a half-space { p : n·p ≤ offset } (drawn as a square slab around the object) or a box.
struct ObstacleGlyph {
  enum class Type { kHalfspace, kBox };
  Type type = Type::kHalfspace;
  std::string name = "table";
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();     ///< kHalfspace: unit outward normal.
  double offset = 0.0;                                     ///< kHalfspace [m].
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          ///< kBox: full edge lengths [m].
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  ///< kBox: pose of its centre.
};

/// Sizes of the glyphs.
struct SceneStyle {
  /// Friction-cone height per newton [m/N]; 0: chosen so that the largest f_max is drawn
  /// 0.4 · length_scale long.
  double cone_scale = 0.0;
  /// Characteristic length [m] for glyph sizes; 0: the object's torque radius (0.05 m without object).
  double length_scale = 0.0;
  /// Throws InputError if a value is negative or not finite.
  void Validate() const;
};

/// Everything BuildGraspScene draws. The pointers are borrowed for the call only.
struct SceneInput {
  const kinematics::HandModel* hand = nullptr;    ///< Null for contact-only grasps.
  const objects::ObjectModel* object = nullptr;   ///< Null if the object is unknown.
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< Object pose in W.
  std::string object_label;                       ///< Shown name of the object (e.g. the file name).
  std::vector<ObstacleGlyph> obstacles;
  std::vector<GraspGlyphs> grasps;                ///< At least one.
  SceneStyle style;
};

/// Builds the scene. Scene::extras records the glyph conventions (cone_scale_m_per_N, length_scale_m,
/// frames, units). Throws InputError if there is no grasp, a grasp has a hand state but there is no hand,
/// a hand state has the wrong size, a contact's numbers are invalid (non-finite, zero normal, μ < 0,
/// f_max ≤ 0) or a link mesh file cannot be read.
Scene BuildGraspScene(const SceneInput& input);

/// The finger colour palette: colour k of the contacts of the k-th finger (in order of first appearance);
/// contacts without a finger label are grey.
Eigen::Vector4d FingerColour(int k);

/// Colours of the object, hand and table (the viewer tests look for them in screenshots).
inline const Eigen::Vector4d kObjectColour{0.25, 0.50, 0.90, 1.0};
inline const Eigen::Vector4d kHandColour{0.95, 0.55, 0.15, 1.0};
inline const Eigen::Vector4d kTableColour{0.72, 0.70, 0.66, 1.0};

}  // namespace graspq::scene
