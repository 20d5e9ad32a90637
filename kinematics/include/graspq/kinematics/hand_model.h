#pragma once
/// \file
/// The immutable description of a robotic hand: kinematic tree (from URDF), joint and effort limits, mimic
/// couplings, collision geometry, actuators, fingers, synergy bases and named postures (from the actuation
/// sidecar, docs/formats/actuation.md). Built by graspq::kinematics::LoadHand (urdf_loader.h); every other
/// function of the module takes it by const reference. Plain struct in the spirit of Pinocchio's Model:
/// treat it as read-only after loading (the indices inside it are mutually consistent).
///
/// Frames (docs/hands.md): H = the hand root frame = the frame of links[0] (the palm); L = a link frame;
/// J = a joint frame; W = world. X_AB is the pose of frame B in frame A. SI units: m, rad, N, N·m.
///
/// Joint coordinates: q (size nq) holds the *independent* coordinates only: one per non-fixed joint that
/// is not a URDF <mimic> joint, in `q_joints` order (the sidecar's `joint_order`, else URDF document
/// order). Every non-fixed joint j has the affine coupling θ_j = multiplier·q[q_index] + offset (identity
/// for independent joints; mimic chains are resolved to their independent master). JointPositions()
/// (forward_kinematics.h) gives the full θ vector.

#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspq::kinematics {

/// URDF joint types supported (floating and planar joints are rejected by the loader).
enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };

/// "fixed", "revolute", "continuous", "prismatic".
const char* JointTypeName(JointType type);

/// Collision primitive types. A capsule is written in URDF as a cylinder plus two spheres.
enum class ShapeType { kBox, kCylinder, kSphere, kMesh };

/// "box", "cylinder", "sphere", "mesh".
const char* ShapeTypeName(ShapeType type);

/// One collision element of a link (URDF <collision>), in its own frame G.
struct CollisionShape {
  ShapeType type = ShapeType::kBox;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  ///< Pose of the shape frame G in the link frame.
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();      ///< kBox: full edge lengths along G's x, y, z [m].
  double radius = 0.0;   ///< kCylinder, kSphere: radius [m].
  double length = 0.0;   ///< kCylinder: length along G's z, centred on G's origin [m].
  /// kMesh: absolute path, package://, file:// and relative URIs resolved (resource_uri.h); the file
  /// exists when loaded with LoadOptions::check_mesh_files. Read by the planner (objects/mesh_io.h:
  /// OBJ, STL, OFF, PLY, COLLADA .dae); the kinematics module never opens it.
  std::string mesh_file;
  std::string mesh_uri;  ///< kMesh: the URI as written in the URDF (for messages and exports).
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();  ///< kMesh: per-axis scale (URDF <mesh scale>).
  std::string name;      ///< The URDF collision (or visual) name (may be empty).
  /// Where the element is, for error messages: "FILE.urdf:LINE: link 'L' <collision>" (or <visual>).
  std::string source;
};

/// A rigid link of the hand.
struct Link {
  std::string name;
  int parent_joint = -1;          ///< Index into HandModel::joints of the joint whose child this is; -1 for the root.
  int parent_link = -1;           ///< Index into HandModel::links of the parent link; -1 for the root.
  std::vector<int> child_joints;  ///< Indices into HandModel::joints, URDF document order.
  std::vector<CollisionShape> collisions;  ///< Collision geometry in this link's frame (may be empty).
  /// Visual geometry (URDF <visual>), same representation, kept for viewers; not used by the planner.
  std::vector<CollisionShape> visuals;
  int finger = -1;                ///< Index into HandModel::fingers, -1 for the palm and links of no finger.
};

/// A URDF joint. The child link frame is C = P · X_PJ · M(θ), with M(θ) = rotation about axis_J by θ
/// (revolute/continuous), translation θ·axis_J (prismatic) or identity (fixed).
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;  ///< Index into HandModel::links.
  int child_link = -1;   ///< Index into HandModel::links.
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< URDF <origin>: joint frame in the parent link frame.
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();       ///< Unit motion axis in the joint (= child) frame.
  double lower = 0.0;     ///< Position limit [rad or m]; -inf for continuous joints.
  double upper = 0.0;     ///< Position limit [rad or m]; +inf for continuous joints.
  double effort = 0.0;    ///< URDF effort: max |torque| [N·m] (revolute) or |force| [N] (prismatic); +inf if absent.
  double velocity = 0.0;  ///< URDF velocity limit [rad/s or m/s]; +inf if absent.
  /// Coupling to the independent coordinates: θ = multiplier · q[q_index] + offset. q_index = -1 for
  /// fixed joints. For independent joints multiplier = 1, offset = 0; for mimic joints the URDF
  /// (multiplier, offset) composed along the mimic chain down to the independent master.
  int q_index = -1;
  double multiplier = 1.0;
  double offset = 0.0;
  int mimic_joint = -1;  ///< The direct URDF <mimic joint=...> master (index into joints); -1 if not a mimic joint.
  /// True for revolute, continuous and prismatic joints.
  bool movable() const { return type != JointType::kFixed; }
  /// True if the joint is a URDF <mimic> joint.
  bool is_mimic() const { return mimic_joint >= 0; }
};

/// A named actuator (motor/tendon) driving independent joints through fixed transmission ratios:
/// q̇ = ratios · u̇ for its input u (underactuated fingers: one actuator, several joints).
struct Actuator {
  std::string name;
  Eigen::VectorXd ratios;  ///< nq: transmission ratio per independent joint (0 for joints it does not drive).
  double effort = 0.0;     ///< Max actuator force/torque in input units [N·m per unit of u]; +inf if not given.
  /// +1 or -1: the sign of u̇ that closes the hand; 0: a posture actuator (spread, scissor, abduction)
  /// that does not take part in closing.
  double closing_sign = 1.0;
  /// Adaptive (differential, compliant) transmission: when one driven joint is blocked the other driven
  /// joints keep closing (Robotiq/tendon/Barrett-breakaway behaviour). If false a blocked joint stops the
  /// whole actuator (rigid linkage).
  bool adaptive = true;
};

/// A finger: a subtree of links starting at base_link.
struct Finger {
  std::string name;
  int base_link = -1;  ///< First link of the finger: it and all its descendants belong to this finger.
  int tip_link = -1;   ///< Link carrying the fingertip point; -1 if none is declared.
  Eigen::Vector3d p_tip_L = Eigen::Vector3d::Zero();  ///< Fingertip point in tip_link's frame [m].
  std::vector<int> pad_links;  ///< Links meant to touch objects (phalanx pads, fingertip), indices into links.
};

/// A postural synergy basis: q = q0 + S(:, 0:nz) · z.
struct SynergyBasis {
  std::string name;
  Eigen::VectorXd q0;  ///< nq reference posture [rad | m] (the mean posture for PCA bases).
  Eigen::MatrixXd S;   ///< nq × nz_max, columns ordered by importance (orthonormal for PCA bases).
  /// nz_max variances of the posture set along each column [rad²] (PCA eigenvalues, sample covariance
  /// with 1/(n−1)); empty when unknown (user matrices).
  Eigen::VectorXd explained_variance;
  /// Total variance of the posture set (trace of its covariance) [rad²]; NaN when unknown.
  double total_variance = std::numeric_limits<double>::quiet_NaN();
  std::string source;  ///< Free text: where the basis came from.
};

/// A named hand posture (e.g. one grasp of a grasp taxonomy).
struct Posture {
  std::string name;
  std::string taxonomy;  ///< E.g. "Feix et al. 2016, #11 Power Sphere".
  Eigen::VectorXd q;     ///< nq.
};

/// The hand. Built by LoadHand(); see the file comment for the conventions.
struct HandModel {
  std::string name;          ///< URDF robot name.
  std::string urdf_path;     ///< File it was loaded from.
  std::string sidecar_path;  ///< Actuation sidecar it was loaded with; empty if none (defaults used).
  std::vector<Link> links;   ///< Topological order: links[0] is the root (palm, frame H); parents before children.
  std::vector<Joint> joints; ///< All URDF joints (fixed ones too), URDF document order.
  std::vector<int> q_joints; ///< nq indices into joints: the independent coordinates, in q order.
  std::vector<Actuator> actuators;    ///< n_a actuators; default without sidecar: one per independent joint.
  std::vector<Finger> fingers;        ///< Declared fingers; default without sidecar: one per root branch.
  std::vector<SynergyBasis> synergies;
  std::vector<Posture> postures;
  Eigen::VectorXd joint_stiffness;    ///< nq joint stiffness Kq diagonal [N·m/rad | N/m].
  Eigen::VectorXd open_posture;       ///< nq default open posture (within limits).
  int palm_link = 0;                  ///< Link whose geometry is the palm (usually the root).
  /// Approach direction in frame H (unit): the palm normal, pointing from the palm towards the object.
  Eigen::Vector3d approach_H = Eigen::Vector3d::UnitZ();
  /// Link pairs (i < j, both with collision geometry) to test for self-collision: all pairs except
  /// "adjacent" ones (one is the nearest geometry-carrying ancestor of the other) and the sidecar's
  /// collision_ignore pairs.
  std::vector<std::pair<int, int>> self_collision_pairs;

  /// Number of independent coordinates.
  int nq() const { return static_cast<int>(q_joints.size()); }
  /// Number of actuators.
  int na() const { return static_cast<int>(actuators.size()); }
  /// Index of the link called `name` in links. Throws InputError naming the hand and the link if unknown.
  int LinkIndex(const std::string& name) const;
  /// Index of the joint called `name` in joints. Throws InputError if unknown.
  int JointIndex(const std::string& name) const;
  /// Index in q of the independent joint `name`. Throws InputError if unknown, fixed or a mimic joint.
  int QIndex(const std::string& joint_name) const;
  /// Index of the finger `name` in fingers. Throws InputError if unknown.
  int FingerIndex(const std::string& name) const;
  /// Name of the independent coordinate k (its joint's name). Precondition 0 ≤ k < nq.
  const std::string& QName(int k) const { return joints[q_joints[k]].name; }
  /// Synergy basis called `name`. Throws InputError listing the available names if unknown.
  const SynergyBasis& Synergy(const std::string& name) const;
  /// Finger label of a link ("" for the palm / no finger).
  std::string FingerName(int link) const;
};

/// nq lower position limits of the independent joints [rad | m] (-inf for continuous joints).
Eigen::VectorXd LowerLimits(const HandModel& model);
/// nq upper position limits of the independent joints [rad | m] (+inf for continuous joints).
Eigen::VectorXd UpperLimits(const HandModel& model);
/// nq joint torque/force limits from URDF `effort` of the independent joints [N·m | N] (+inf if absent).
Eigen::VectorXd EffortLimits(const HandModel& model);
/// n_a actuator effort limits (Actuator::effort).
Eigen::VectorXd ActuatorEffortLimits(const HandModel& model);
/// True if lower ≤ q ≤ upper componentwise (with tolerance `tol`). Throws InputError if q.size() != nq.
bool WithinLimits(const HandModel& model, const Eigen::VectorXd& q, double tol = 0.0);
/// q clamped into the joint limits. Throws InputError if q.size() != nq.
Eigen::VectorXd ClampToLimits(const HandModel& model, const Eigen::VectorXd& q);
/// Throws InputError naming `what` (e.g. "--q") if q.size() != nq or an entry is not finite.
void CheckJointVector(const HandModel& model, const Eigen::VectorXd& q, const std::string& what);

/// True if `ancestor` is `link` or lies on the path from `link` to the root.
bool IsAncestorOrSelf(const HandModel& model, int ancestor, int link);

}  // namespace graspq::kinematics
