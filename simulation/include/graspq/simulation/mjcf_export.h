#pragma once
/// \file
/// MJCF (MuJoCo XML) export of a graspq hand: the text of a MuJoCo model whose kinematics are the
/// HandModel's (docs/simulation.md lists what is and is not mapped). Pure text generation: no
/// MuJoCo header or library here; mujoco_model.h compiles the text.
///
/// Mapping (frames as in hand_model.h):
///  - link L → <body name=L>, pos/quat = the parent joint's X_PJ (the root body: X_WH), so that
///    MuJoCo's body frame is graspq's link frame at every posture; a body without collision
///    geometry gets a small explicit <inertial> (MjcfOptions::massless_link_*), the others take
///    their inertia from their geoms at MjcfOptions::density.
///  - revolute / continuous / prismatic joint → <joint type=hinge|slide> at the body origin with
///    axis_J, ref 0 (MuJoCo qpos = graspq θ), range = [lower, upper] (continuous: unlimited).
///  - URDF mimic joint → its own MuJoCo joint plus <equality><joint joint1=mimic joint2=master
///    polycoef="offset multiplier 0 0 0"> with the master = its independent coordinate's joint and
///    the chain-composed (multiplier, offset) of Joint (θ_mimic = multiplier·θ_master + offset).
///  - collision box / cylinder / sphere → MuJoCo primitives (half sizes); mesh → an inline <mesh
///    vertex face> asset built from the file (objects/mesh_io.h: OBJ, STL, OFF, PLY, DAE; <mesh
///    scale> applied, polygons fan-triangulated), so the MJCF is one self-contained file. MuJoCo
///    collides the convex hull of a mesh. Visual elements are not exported.
///  - adaptive actuator a → <tendon><fixed> with coef = ratios_a (joint torque τ = ratios·f, the
///    transmission graspq's statics use) and a <motor tendon> with ctrlrange = forcerange = ±effort
///    (unlimited if the effort is infinite); positive control · closing_sign closes.
///  - non-adaptive (rigid linkage) actuator → tendon coef = ratios/|ratios|² (graspq's statics)
///    and, if it drives several joints, <equality><joint> couplings q_k − ref_k = (r_k/r_l)(q_l − ref_l) to
///    its first driven joint l about MjcfOptions::linkage_reference (default: the open posture).
///  - an independent joint no actuator drives → a <motor joint> with ±its URDF effort.
///  - self-collision: <contact><exclude> for every pair of geometry-carrying links that is not in
///    HandModel::self_collision_pairs (so MuJoCo collides exactly graspq's pairs).
/// Not mapped: URDF inertials (HandModel does not keep them), joint effort limits of actuated
/// joints and velocity limits (MuJoCo 2.2 has no per-joint force limit), joint stiffness Kq,
/// synergy bases.

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"

namespace graspq::simulation {

/// One generated MJCF line added to a section by the caller (e.g. the object and the table of a
/// grasp scene), with the graspq element it comes from (for MuJoCo's error messages).
struct MjcfElement {
  std::string text;    ///< the XML element, e.g. "<geom type=\"plane\" .../>"
  int depth = 0;       ///< extra indentation below the section
  std::string origin;  ///< e.g. "object 'box:0.05x0.05x0.05' (free body)"
};

/// Contact parameters written into <default><geom> (so every geom of the model has them: MuJoCo
/// combines two geoms' friction by the maximum, so the contact friction is `friction`).
struct MjcfContact {
  double friction = 1.0;              ///< sliding friction coefficient μ; ≥ 0 (MuJoCo's default 1)
  double torsional_friction = 0.005;  ///< torsional friction (condim ≥ 4) [m]; ≥ 0
  double rolling_friction = 0.0001;   ///< rolling friction (condim 6) [m]; ≥ 0
  int condim = 3;                     ///< 1, 3, 4 or 6 (3: pyramid/elliptic cone, 4: + torsion)
  /// Constraint softness of every contact and equality (MuJoCo's solref = (time constant [s], damping
  /// ratio) and solimp = (d_min, d_max, width [m])); the defaults are MuJoCo's.
  Eigen::Vector2d solref = Eigen::Vector2d(0.02, 1.0);
  Eigen::Vector3d solimp = Eigen::Vector3d(0.9, 0.95, 0.001);
};

/// Solver parameters written into <option> and <size>.
struct MjcfSolver {
  std::string integrator = "Euler";  ///< Euler (implicit in joint damping), RK4 or implicit
  std::string cone = "pyramidal";    ///< pyramidal or elliptic friction cone
  std::string solver = "Newton";     ///< PGS, CG or Newton
  int iterations = 100;              ///< solver iterations; > 0
  double tolerance = 1e-8;           ///< solver tolerance; ≥ 0
  int njmax = 0;                     ///< <size njmax> (constraint rows); 0: MuJoCo's default
  int nconmax = 0;                   ///< <size nconmax> (contacts); 0: MuJoCo's default
  /// <flag multiccd="enable">: several contact points between convex geoms (meshes) instead of one.
  /// One point per mesh–geom pair lets a grasped mesh pivot about the line through the contacts.
  bool multiccd = false;
};

/// How the hand is written.
struct MjcfOptions {
  /// Pose of the (welded) root body in world.
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  double density = 1000.0;              ///< Geom density for link inertia [kg/m³]; > 0.
  double massless_link_mass = 1e-3;     ///< Mass of a link without collision geometry [kg]; > 0.
  double massless_link_inertia = 1e-9;  ///< Its principal moments of inertia [kg·m²]; > 0.
  double joint_damping = 0.0;   ///< Viscous damping of every joint [N·m·s/rad | N·s/m]; ≥ 0.
  double joint_armature = 0.0;  ///< Armature (reflected rotor inertia) of every joint; ≥ 0.
  /// nq damping per independent coordinate (overrides joint_damping when not empty; a mimic joint
  /// gets multiplier² × its master's, the damping that dissipates the same power) [N·m·s/rad | N·s/m].
  Eigen::VectorXd joint_damping_q;
  /// nq armature per independent coordinate (overrides joint_armature when not empty; mimic joints:
  /// multiplier² × the master's) [kg·m² | kg].
  Eigen::VectorXd joint_armature_q;
  double timestep = 0.002;      ///< <option timestep> [s]; > 0.
  MjcfContact contact;          ///< friction and condim of every geom.
  MjcfSolver solver;            ///< integrator, cone, solver, iterations.
  /// Lines appended to <asset> and to <worldbody> after the hand (a grasp scene's object and table).
  std::vector<MjcfElement> extra_assets, extra_bodies;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< <option gravity> in world [m/s²].
  /// nq posture about which rigid-linkage (non-adaptive) couplings are written; empty = the open
  /// posture.
  Eigen::VectorXd linkage_reference;
  /// Throws InputError naming the field if a value is out of range or not finite.
  void Validate() const;
};

/// The generated text and, per line, which graspq element produced it (for MuJoCo's error messages,
/// which name the XML line).
struct MjcfDocument {
  std::string hand_name;  ///< HandModel::name.
  std::string xml;        ///< The MJCF text.
  /// origins[i] describes line i + 1 of `xml`, e.g. "joint 'finger_1_j2' (hand.urdf)" or
  /// "link 'palm' <collision> (hand.urdf:12: link 'palm' <collision>)"; empty for structural lines.
  std::vector<std::string> origins;
  /// Description of the element generated at 1-based `line` ("" if none or out of range).
  std::string OriginOfLine(int line) const;
};

/// MJCF of `hand`. Reads the mesh files of mesh collision elements.
/// \throws InputError if the options are invalid (or linkage_reference has not nq entries), a mesh
///         file cannot be read (naming the URDF element), or a mesh has fewer than 4 points.
MjcfDocument ExportMjcf(const kinematics::HandModel& hand, const MjcfOptions& options = {});

}  // namespace graspq::simulation
