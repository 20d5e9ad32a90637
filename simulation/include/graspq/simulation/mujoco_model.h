#pragma once
/// \file
/// Compiling generated MJCF with MuJoCo (2.2, Debian libmujoco-dev) into an owned mjModel. The
/// MuJoCo headers stay in src/mujoco_model.cc; callers that step the model include
/// <mujoco/mujoco.h> themselves.

#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "graspq/simulation/mjcf_export.h"

struct mjModel_;  // MuJoCo's mjModel (typedef struct mjModel_ mjModel)
struct mjData_;   // MuJoCo's mjData

namespace graspq::simulation {

/// Frees an mjModel with mj_deleteModel.
struct MjModelDeleter {
  void operator()(mjModel_* m) const;
};
/// Frees an mjData with mj_deleteData.
struct MjDataDeleter {
  void operator()(mjData_* d) const;
};
using MjModelPtr = std::unique_ptr<mjModel_, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData_, MjDataDeleter>;

/// Compiles `doc.xml` with mj_loadXML from an in-memory virtual file system (nothing is written to
/// disk). Not synchronised: threads that compile concurrently share one MjcfCompiler instead.
/// \throws InputError "MuJoCo could not compile the MJCF of hand 'H': <MuJoCo's message>
///         [; generated element at line N: <doc.OriginOfLine(N)>]" if MuJoCo rejects the model;
///         the element is named whenever MuJoCo reports a line.
MjModelPtr CompileMjcf(const MjcfDocument& doc);

/// Serialises MuJoCo model compilation. mj_loadXML is not documented as thread-safe and keeps
/// process-wide state (the last parsed model, for mj_saveLastXML; docs/simulation.md, "Thread
/// safety"), so every thread that compiles models must go through the same MjcfCompiler: the owner
/// (e.g. `graspq simulate`) creates one and passes it down. Stepping compiled models needs no lock
/// (each thread its own mjData).
class MjcfCompiler {
 public:
  /// CompileMjcf(doc) under this compiler's mutex. Thread-safe. Same throws as CompileMjcf.
  MjModelPtr Compile(const MjcfDocument& doc) const;

 private:
  mutable std::mutex mutex_;
};

/// One contact of a simulated state.
struct SimContact {
  std::string body1, body2;  ///< MuJoCo body names of the two geoms (geom1's, geom2's)
  std::string geom1, geom2;  ///< MuJoCo geom names ("" if unnamed)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< contact point (mid-point), world [m]
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  ///< contact normal, from geom1 to geom2, world
  double normal_force = 0.0;  ///< normal force [N] (mj_contactForce, ≥ 0)
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  ///< force on geom2 by geom1 (normal + friction), world [N]
  double distance = 0.0;  ///< signed distance (negative: penetration) [m]
};

/// A compiled model with its state: the thin stepping interface graspq's protocol needs, so that
/// MuJoCo's headers stay in src/mujoco_model.cc. Owns the mjModel and mjData (freed by RAII).
/// Not thread-safe; one per thread.
class MujocoSim {
 public:
  /// Takes `model`, makes its data and runs mj_forward. Throws InternalError if model is null.
  explicit MujocoSim(MjModelPtr model);
  ~MujocoSim();
  MujocoSim(MujocoSim&&) noexcept;
  MujocoSim& operator=(MujocoSim&&) noexcept;
  MujocoSim(const MujocoSim&) = delete;
  MujocoSim& operator=(const MujocoSim&) = delete;

  /// Ids by name; throw InternalError if there is no such element (names come from graspq's own MJCF).
  int BodyId(const std::string& name) const;
  int JointId(const std::string& name) const;
  /// Position of a hinge or slide joint (qpos) [rad | m]; takes effect at the next Forward/Step.
  void SetJointPosition(int joint, double value);
  /// mj_forward: positions, contacts and forces of the current state.
  void Forward();
  /// Number of actuators and their names, in MuJoCo's order.
  int nu() const;
  std::vector<std::string> ActuatorNames() const;
  /// ctrl (nu values).
  void SetControls(const Eigen::VectorXd& ctrl);
  /// Gravity of the model (opt.gravity) [m/s²].
  void SetGravity(const Eigen::Vector3d& g_W);
  /// External force on a body at its centre of mass (xfrc_applied), world frame [N]; the others are 0.
  void SetExternalForce(int body, const Eigen::Vector3d& f_W);
  /// Enables or disables the collisions of every geom of `body` (contype/conaffinity).
  void SetBodyCollisions(int body, bool enabled);
  /// A passive spring on a hinge or slide joint (jnt_stiffness, qpos_spring): torque −k·(q − reference).
  void SetJointSpring(int joint, double stiffness, double reference);
  /// `n` mj_step calls.
  void Step(long n);
  /// Pose of a body frame in world (xpos, xmat), and its centre of mass in world (xipos).
  Eigen::Isometry3d BodyPose(int body) const;
  Eigen::Vector3d BodyCenterOfMass(int body) const;
  /// Total mass of a body (body_mass) [kg].
  double BodyMass(int body) const;
  /// Every active contact of the current state.
  std::vector<SimContact> Contacts() const;
  /// actuator_force (nu): force of each actuator in its own units [N | N·m].
  Eigen::VectorXd ActuatorForces() const;
  /// (joint name, qfrc_actuator) for every hinge and slide joint: the actuation torque/force each
  /// joint receives through tendons and motors [N·m | N].
  std::vector<std::pair<std::string, double>> JointActuatorForces() const;
  /// (joint name, qpos) for every hinge and slide joint.
  std::vector<std::pair<std::string, double>> JointPositions() const;
  /// MuJoCo's warnings raised so far (d->warning), "NAME (count)", e.g. "mjWARN_BADQACC (1)".
  std::vector<std::string> Warnings() const;
  /// Steps taken since construction (including steps of states later restored) and simulated time [s].
  long steps() const { return steps_; }
  double time() const;
  double timestep() const;

  /// An exact copy of the current state (mj_copyData), and its restoration: stepping a restored state
  /// repeats exactly what stepping the original did.
  MjDataPtr Save() const;
  void Restore(const MjDataPtr& state);

 private:
  MjModelPtr model_;
  MjDataPtr data_;
  long steps_ = 0;
};

/// mj_makeData for `model` (never null: throws InternalError if MuJoCo cannot allocate).
MjDataPtr MakeData(const mjModel_& model);

/// MuJoCo's version string (mj_versionString), e.g. "2.2.2".
std::string MujocoVersion();

}  // namespace graspq::simulation
