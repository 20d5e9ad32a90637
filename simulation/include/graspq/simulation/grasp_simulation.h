#pragma once
/// \file
/// Physical validation of one grasp in MuJoCo (issue 19; protocol in docs/simulation.md):
///  1. the hand is welded at the grasp's wrist pose X_WH with its joints at the start posture (the open
///     posture: the pre-grasp), the object is a free body at X_WO, the scene's obstacles are static;
///  2. close: every closing actuator (closing_sign ≠ 0) is a force motor at closing_sign × its effort
///     (the sidecar's), posture actuators and undriven joints get 0; gravity off; close_time + settle_time;
///  3. from that settled state, each test (a force k·m·|g| on the object's centre of mass along ±x, ±y, ±z
///     of the world frame, or gravity) runs for test_time, restarting from the settled state each time;
///     obstacles do not collide during the tests unless obstacles_in_tests;
///  4. a test succeeds when the object's centre of mass moved less than max_displacement and the object
///     turned less than max_rotation, relative to the settled state.
/// Deterministic: same inputs, same result (apart from wall_seconds).

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/kinematics/hand_model.h"
#include "graspq/simulation/grasp_scene.h"
#include "graspq/simulation/mujoco_model.h"

namespace graspq::simulation {

/// The protocol's parameters. Defaults are `graspq simulate`'s.
struct SimulationOptions {
  double friction = 0.5;         ///< contact friction μ of every geom (the grasp's μ); ≥ 0
  int condim = 3;                ///< 3 (friction cone) or 4 (+ torsional friction: soft finger)
  double torsional_friction = 0.005;  ///< condim 4: MuJoCo's torsional coefficient [m]; ≥ 0
  double timestep = 0.002;       ///< [s]; > 0
  std::string integrator = "Euler";   ///< MuJoCo integrator (Euler, RK4, implicit)
  std::string cone = "elliptic";      ///< friction cone (elliptic or pyramidal)
  std::string solver = "Newton";      ///< PGS, CG or Newton
  int iterations = 100;          ///< solver iterations; > 0
  /// MuJoCo's multi-point convex collision detection: a mesh object touching a flat pad gets several
  /// contact points (a contact patch) instead of one, about which it could pivot.
  bool multiccd = true;
  double tolerance = 1e-10;      ///< solver tolerance; ≥ 0
  double hand_density = 1000.0;  ///< density of the hand's links [kg/m³]; > 0
  /// Joint damping: a joint driven at its largest actuation torque τ_max (Σ |ratio|·effort of its
  /// actuators, or its URDF effort) closes at about this speed: damping = τ_max / speed.
  double closing_speed_linear = 0.1;   ///< prismatic joints [m/s]; > 0
  double closing_speed_angular = 1.0;  ///< revolute joints [rad/s]; > 0
  /// Armature (reflected actuator inertia) of each joint: τ_max / this acceleration, so that a joint driven
  /// at τ_max accelerates at most this fast. Without it graspq's light links (inertia from their geoms)
  /// see accelerations of 10⁴ m/s² under their efforts, and MuJoCo's soft constraints (which give way in
  /// proportion to the acceleration they resist) let the mimic coupling and the contacts give way by cm.
  double armature_acceleration_linear = 100.0;    ///< prismatic joints [m/s²]; > 0
  double armature_acceleration_angular = 1000.0;  ///< revolute joints [rad/s²]; > 0
  /// Contact and equality softness: solref = (time constant, damping ratio), solimp = (d_min, d_max, width).
  /// The default time constant is 2 timesteps (the stiffest MuJoCo advises).
  Eigen::Vector2d solref = Eigen::Vector2d(0.004, 1.0);
  Eigen::Vector3d solimp = Eigen::Vector3d(0.95, 0.99, 0.001);
  bool close = true;             ///< false: the hand stays open (no actuation: the open-hand test)
  /// Posture actuators (closing_sign 0, e.g. a Barrett spread, a scissor) hold their start value, as the
  /// non-backdrivable spread of a Barrett hand does: a position servo on their motor, kp = effort /
  /// hold_error, kd = effort / closing speed, |u| ≤ effort. false: they are passive (0).
  bool hold_posture = true;
  double hold_error_angular = 0.01;  ///< [rad] deviation at which a holding servo reaches its effort; > 0
  double hold_error_linear = 0.001;  ///< [m] the same for prismatic joints; > 0
  double close_time = 0.4;       ///< [s] closing with gravity off; ≥ 0
  double settle_time = 0.2;      ///< [s] more, actuators on, gravity off; ≥ 0
  double test_time = 0.5;        ///< [s] of each test; > 0
  double force_factor = 1.0;     ///< k: the test force is k × the object's weight m·|gravity|; ≥ 0
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  ///< [m/s²] (the weight and the gravity test)
  double max_displacement = 0.02;  ///< success threshold on the centre-of-mass displacement [m]; > 0
  double max_rotation = 0.2617993877991494;  ///< success threshold on the rotation [rad] (15°); > 0
  bool obstacles_in_tests = false;  ///< keep the table/obstacles colliding during the tests
  /// The tests, in order: "+x", "-x", "+y", "-y", "+z", "-z" (force along a world axis) or "gravity".
  std::vector<std::string> tests = {"+x", "-x", "+y", "-y", "+z", "-z"};
  /// Throws InputError naming the field (and value) if invalid.
  void Validate() const;
};

/// The hand configuration to start from.
struct GraspConfiguration {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  ///< wrist (hand root) pose in world
  Eigen::VectorXd q_start;  ///< nq start posture (the open posture for the pre-grasp)
};

/// One test of the protocol.
struct SimulationTest {
  std::string name;                                  ///< "+x" ... or "gravity"
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  ///< external force on the object [N] (0 for gravity)
  Eigen::Vector3d gravity_W = Eigen::Vector3d::Zero();  ///< gravity during the test [m/s²]
  double displacement = 0.0;  ///< |p_WCm(end) − p_WCm(settled)| [m]
  double rotation = 0.0;      ///< angle of R_WO(end) R_WO(settled)ᵀ [rad]
  bool success = false;       ///< displacement < max_displacement and rotation < max_rotation
  int object_contacts_at_end = 0;  ///< contacts touching the object at the end
  std::vector<std::string> warnings;  ///< MuJoCo warnings so far (the closing phase's included)
};

/// The result of SimulateGrasp.
struct SimulationResult {
  bool success = false;  ///< every test succeeded (and there was at least one)
  std::vector<SimulationTest> tests;
  double object_mass = 0.0;  ///< as MuJoCo has it [kg]
  double weight = 0.0;       ///< m·|gravity| [N]
  Eigen::Isometry3d X_WO_settled = Eigen::Isometry3d::Identity();  ///< object pose after closing
  double settle_displacement = 0.0;  ///< centre-of-mass motion from X_WO to the settled pose [m]
  double settle_rotation = 0.0;      ///< rotation from X_WO to the settled pose [rad]
  /// The settled state's contacts that touch the object (body1 or body2 is kObjectBody).
  std::vector<SimContact> contacts;
  std::vector<std::string> actuator_names;  ///< MuJoCo actuators (hand actuators, then joint motors)
  Eigen::VectorXd controls;                 ///< their control during closing and tests [N | N·m]
  Eigen::VectorXd actuator_forces;          ///< settled actuator_force
  std::vector<std::pair<std::string, double>> joint_torques;    ///< settled qfrc_actuator per joint
  std::vector<std::pair<std::string, double>> joint_positions;  ///< settled qpos per joint
  std::vector<std::string> warnings;  ///< MuJoCo warnings raised while closing
  /// Link pairs ("a/b") that intersect at the start posture and were therefore not collided (as the
  /// planner ignores self-collisions present in the pre-shape).
  std::vector<std::string> start_self_collisions;
  long steps = 0;                     ///< mj_step calls in all (closing + every test)
  double simulated_seconds = 0.0;     ///< steps × timestep
  double wall_seconds = 0.0;          ///< wall-clock time of compilation and stepping (not deterministic)
};

/// The MJCF options SimulateGrasp uses for `hand` (contact, solver, per-joint damping from the efforts).
/// \throws InputError if `options` is invalid or a closing actuator has no finite effort.
MjcfOptions SimulationMjcfOptions(const kinematics::HandModel& hand, const SimulationOptions& options);

/// Runs the protocol (file comment) for one grasp. `compiler` serialises model compilation between
/// threads (share one); everything else is per call, so calls on different threads are independent.
/// \throws InputError for invalid options / object / obstacles, a q_start of the wrong size, a closing
///         actuator without a finite effort, or a model MuJoCo rejects (naming the generated element).
SimulationResult SimulateGrasp(const kinematics::HandModel& hand, const SimulationObject& object,
                               const std::vector<SimulationObstacle>& obstacles,
                               const GraspConfiguration& grasp, const SimulationOptions& options,
                               const MjcfCompiler& compiler);

}  // namespace graspq::simulation
