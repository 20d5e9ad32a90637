// The grasp-validation protocol (grasp_simulation.h, docs/simulation.md). MuJoCo is reached only through
// MujocoSim (mujoco_model.h).
#include "graspq/simulation/grasp_simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "graspq/common/error.h"
#include "graspq/kinematics/forward_kinematics.h"

namespace graspq::simulation {
namespace {

using kinematics::HandModel;

struct TestAxis {
  const char* name;
  Eigen::Vector3d direction;
};

const std::vector<TestAxis>& ForceTests() {
  static const std::vector<TestAxis> axes = {
      {"+x", Eigen::Vector3d::UnitX()},  {"-x", -Eigen::Vector3d::UnitX()},
      {"+y", Eigen::Vector3d::UnitY()},  {"-y", -Eigen::Vector3d::UnitY()},
      {"+z", Eigen::Vector3d::UnitZ()},  {"-z", -Eigen::Vector3d::UnitZ()}};
  return axes;
}

const TestAxis* FindForceTest(const std::string& name) {
  for (const TestAxis& a : ForceTests())
    if (name == a.name) return &a;
  return nullptr;
}

double RotationAngle(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle();
}

long StepsFor(double seconds, double timestep) {
  return static_cast<long>(std::llround(seconds / timestep));
}

bool TouchesObject(const SimContact& c) { return c.body1 == kObjectBody || c.body2 == kObjectBody; }

// Largest actuation torque of each independent coordinate: Σ_a |T_ak|·effort_a (T = the exported tendon
// coefficients), or the joint's URDF effort if no actuator drives it; NaN if neither is finite.
Eigen::VectorXd MaxActuation(const HandModel& hand) {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(hand.nq());
  std::vector<bool> driven(static_cast<std::size_t>(hand.nq()), false);
  for (const kinematics::Actuator& a : hand.actuators) {
    const double n2 = a.ratios.squaredNorm();
    if (n2 == 0.0) continue;
    const double scale = a.adaptive ? 1.0 : 1.0 / n2;
    for (int k = 0; k < hand.nq(); ++k) {
      if (a.ratios[k] == 0.0) continue;
      driven[static_cast<std::size_t>(k)] = true;
      tau[k] += std::abs(scale * a.ratios[k]) * a.effort;
    }
  }
  for (int k = 0; k < hand.nq(); ++k) {
    if (driven[static_cast<std::size_t>(k)]) continue;
    tau[k] = hand.joints[static_cast<std::size_t>(hand.q_joints[static_cast<std::size_t>(k)])].effort;
  }
  return tau;
}

// The controls of the exported actuators (mjcf_export.cc order: hand actuators with non-zero ratios, then
// one motor per undriven independent joint).
Eigen::VectorXd ClosingControls(const HandModel& hand, bool close, int nu) {
  std::vector<double> u;
  for (const kinematics::Actuator& a : hand.actuators) {
    if (a.ratios.squaredNorm() == 0.0) continue;
    if (close && a.closing_sign != 0.0) {
      GRASPQ_THROW_UNLESS(std::isfinite(a.effort) && a.effort > 0, "hand '", hand.name, "': actuator '", a.name,
                          "' has no finite effort (", a.effort,
                          "); simulation closes with the sidecar's efforts: set 'effort' in ",
                          hand.sidecar_path.empty() ? std::string("the actuation sidecar") : hand.sidecar_path);
      u.push_back(a.closing_sign * a.effort);
    } else {
      u.push_back(0.0);
    }
  }
  while (static_cast<int>(u.size()) < nu) u.push_back(0.0);  // undriven joints: passive
  GRASPQ_DEMAND(static_cast<int>(u.size()) == nu, "closing controls: ", u.size(), " for ", nu, " actuators");
  return Eigen::Map<const Eigen::VectorXd>(u.data(), static_cast<Eigen::Index>(u.size()));
}

// The hand's self-collision pairs (i < j) whose geoms intersect in the current state of `sim`.
std::vector<std::pair<int, int>> IntersectingLinkPairs(const HandModel& hand, const MujocoSim& sim) {
  std::vector<std::pair<int, int>> out;
  for (const SimContact& c : sim.Contacts()) {
    if (!(c.distance < 0)) continue;
    int a = -1, b = -1;
    for (std::size_t l = 0; l < hand.links.size(); ++l) {
      if (hand.links[l].name == c.body1) a = static_cast<int>(l);
      if (hand.links[l].name == c.body2) b = static_cast<int>(l);
    }
    if (a < 0 || b < 0 || a == b) continue;
    const std::pair<int, int> p(std::min(a, b), std::max(a, b));
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Posture actuators (closing_sign 0, with a finite effort) hold their joints at the start posture: a
// stiff joint spring (k = effort / hold_error) on every joint they drive, including mimic followers (the
// Barrett spread's worm drive is not backdrivable: no force limit).
void HoldPostureJoints(const HandModel& hand, const SimulationOptions& o, const Eigen::VectorXd& theta,
                       MujocoSim* sim) {
  for (const kinematics::Actuator& a : hand.actuators) {
    if (a.closing_sign != 0.0 || a.ratios.size() != hand.nq() || !(std::isfinite(a.effort) && a.effort > 0)) continue;
    for (int k = 0; k < hand.nq(); ++k) {
      if (a.ratios[k] == 0.0) continue;
      for (std::size_t j = 0; j < hand.joints.size(); ++j) {
        const kinematics::Joint& joint = hand.joints[j];
        if (!joint.movable() || joint.q_index != k) continue;  // the coordinate's joint and its mimics
        const bool linear = joint.type == kinematics::JointType::kPrismatic;
        sim->SetJointSpring(sim->JointId(joint.name), a.effort / (linear ? o.hold_error_linear : o.hold_error_angular),
                            theta[static_cast<Eigen::Index>(j)]);
      }
    }
  }
}

}  // namespace

void SimulationOptions::Validate() const {
  auto positive = [](double v, const char* field) {
    GRASPQ_THROW_UNLESS(std::isfinite(v) && v > 0.0, "simulation option ", field,
                        ": must be positive and finite, got ", v);
  };
  auto non_negative = [](double v, const char* field) {
    GRASPQ_THROW_UNLESS(std::isfinite(v) && v >= 0.0, "simulation option ", field,
                        ": must be >= 0 and finite, got ", v);
  };
  non_negative(friction, "friction");
  GRASPQ_THROW_UNLESS(condim == 3 || condim == 4, "simulation option condim: expected 3 or 4, got ", condim);
  non_negative(torsional_friction, "torsional_friction");
  positive(timestep, "timestep");
  positive(hand_density, "hand_density");
  positive(closing_speed_linear, "closing_speed_linear");
  positive(closing_speed_angular, "closing_speed_angular");
  positive(hold_error_angular, "hold_error_angular");
  positive(hold_error_linear, "hold_error_linear");
  positive(armature_acceleration_linear, "armature_acceleration_linear");
  positive(armature_acceleration_angular, "armature_acceleration_angular");
  non_negative(close_time, "close_time");
  non_negative(settle_time, "settle_time");
  positive(test_time, "test_time");
  non_negative(force_factor, "force_factor");
  positive(max_displacement, "max_displacement");
  positive(max_rotation, "max_rotation");
  GRASPQ_THROW_UNLESS(gravity.allFinite(), "simulation option gravity: not finite");
  GRASPQ_THROW_UNLESS(!tests.empty(), "simulation option tests: empty (give at least one of +x,-x,+y,-y,+z,-z,gravity)");
  for (const std::string& t : tests) {
    GRASPQ_THROW_UNLESS(t == "gravity" || FindForceTest(t) != nullptr, "simulation option tests: unknown test '", t,
                        "' (expected +x, -x, +y, -y, +z, -z or gravity)");
  }
  MjcfOptions m;  // the solver fields are checked where they are written
  m.solver.integrator = integrator;
  m.solver.cone = cone;
  m.solver.solver = solver;
  m.solver.iterations = iterations;
  m.solver.tolerance = tolerance;
  m.contact.solref = solref;
  m.contact.solimp = solimp;
  m.Validate();
}

MjcfOptions SimulationMjcfOptions(const HandModel& hand, const SimulationOptions& o) {
  o.Validate();
  MjcfOptions m;
  m.density = o.hand_density;
  m.timestep = o.timestep;
  m.gravity = Eigen::Vector3d::Zero();  // closing runs without gravity; tests set it
  m.contact.friction = o.friction;
  m.contact.condim = o.condim;
  m.contact.torsional_friction = o.torsional_friction;
  m.contact.solref = o.solref;
  m.contact.solimp = o.solimp;
  m.solver.integrator = o.integrator;
  m.solver.cone = o.cone;
  m.solver.solver = o.solver;
  m.solver.iterations = o.iterations;
  m.solver.tolerance = o.tolerance;
  // MuJoCo's default buffers (njmax 500, nconmax 100): its stack grows with njmax² and was the main cost
  // of a grasp at njmax 2000 (bench_simulation: 11x slower). A full buffer is reported as a warning.
  m.solver.njmax = 0;
  m.solver.nconmax = 0;
  m.solver.multiccd = o.multiccd;
  const Eigen::VectorXd tau = MaxActuation(hand);
  m.joint_damping_q = Eigen::VectorXd::Zero(hand.nq());
  m.joint_armature_q = Eigen::VectorXd::Zero(hand.nq());
  for (int k = 0; k < hand.nq(); ++k) {
    const kinematics::Joint& j = hand.joints[static_cast<std::size_t>(hand.q_joints[static_cast<std::size_t>(k)])];
    const bool prismatic = j.type == kinematics::JointType::kPrismatic;
    const double speed = prismatic ? o.closing_speed_linear : o.closing_speed_angular;
    const double accel = prismatic ? o.armature_acceleration_linear : o.armature_acceleration_angular;
    const double t = std::isfinite(tau[k]) && tau[k] > 0 ? tau[k] : 1.0;  // 1 N·m | N without a finite effort
    m.joint_damping_q[k] = t / speed;
    m.joint_armature_q[k] = t / accel;
  }
  return m;
}

SimulationResult SimulateGrasp(const HandModel& hand, const SimulationObject& object,
                               const std::vector<SimulationObstacle>& obstacles, const GraspConfiguration& grasp,
                               const SimulationOptions& options, const MjcfCompiler& compiler) {
  const auto t0 = std::chrono::steady_clock::now();
  const MjcfOptions mjcf = SimulationMjcfOptions(hand, options);
  GRASPQ_THROW_UNLESS(grasp.q_start.size() == hand.nq() && grasp.q_start.allFinite(), "grasp start posture: expected ",
                      hand.nq(), " finite joint values (hand '", hand.name, "'), got ", grasp.q_start.size());
  GRASPQ_THROW_UNLESS(grasp.X_WH.matrix().allFinite(), "grasp wrist pose: not finite");
  // 1. The start posture (mimic joints on their masters). Link pairs that already intersect there are not
  // collided, as the planner's closing ignores self-collisions present in the pre-shape: otherwise MuJoCo
  // would push them apart at once (with the Barrett-like spread, by centimetres: the object is thrown).
  const Eigen::VectorXd theta = kinematics::JointPositions(hand, grasp.q_start);
  auto start = [&](const HandModel& h) {
    auto sim = std::make_unique<MujocoSim>(compiler.Compile(GraspSceneMjcf(h, grasp.X_WH, object, obstacles, mjcf)));
    for (std::size_t j = 0; j < h.joints.size(); ++j) {
      if (h.joints[j].movable()) sim->SetJointPosition(sim->JointId(h.joints[j].name), theta[static_cast<Eigen::Index>(j)]);
    }
    sim->Forward();
    return sim;
  };
  std::unique_ptr<MujocoSim> owned = start(hand);
  const std::vector<std::pair<int, int>> overlapping = IntersectingLinkPairs(hand, *owned);
  if (!overlapping.empty()) {
    HandModel relaxed = hand;
    auto& pairs = relaxed.self_collision_pairs;
    pairs.erase(std::remove_if(pairs.begin(), pairs.end(),
                               [&](const std::pair<int, int>& p) {
                                 return std::find(overlapping.begin(), overlapping.end(), p) != overlapping.end();
                               }),
                pairs.end());
    owned = start(relaxed);
  }
  MujocoSim& sim = *owned;
  const int body = sim.BodyId(kObjectBody);
  SimulationResult r;
  for (const auto& [a, b] : overlapping) {
    r.start_self_collisions.push_back(hand.links[static_cast<std::size_t>(a)].name + "/" +
                                      hand.links[static_cast<std::size_t>(b)].name);
  }
  r.object_mass = sim.BodyMass(body);
  r.weight = r.object_mass * options.gravity.norm();
  const Eigen::Vector3d p_start = sim.BodyCenterOfMass(body);
  const Eigen::Matrix3d R_start = sim.BodyPose(body).linear();

  // 2. Close and settle, gravity off.
  r.actuator_names = sim.ActuatorNames();
  r.controls = ClosingControls(hand, options.close, sim.nu());
  sim.SetControls(r.controls);
  if (options.hold_posture) HoldPostureJoints(hand, options, theta, &sim);
  sim.SetGravity(Eigen::Vector3d::Zero());
  sim.Step(StepsFor(options.close_time + options.settle_time, options.timestep));
  r.warnings = sim.Warnings();
  r.X_WO_settled = sim.BodyPose(body);
  const Eigen::Vector3d p_settled = sim.BodyCenterOfMass(body);
  const Eigen::Matrix3d R_settled = r.X_WO_settled.linear();
  r.settle_displacement = (p_settled - p_start).norm();
  r.settle_rotation = RotationAngle(R_settled * R_start.transpose());
  for (const SimContact& c : sim.Contacts())
    if (TouchesObject(c)) r.contacts.push_back(c);
  r.actuator_forces = sim.ActuatorForces();
  r.joint_torques = sim.JointActuatorForces();
  r.joint_positions = sim.JointPositions();
  const MjDataPtr settled = sim.Save();

  // 3. The tests, each from the settled state.
  if (!options.obstacles_in_tests) {
    for (std::size_t i = 0; i < obstacles.size(); ++i)
      sim.SetBodyCollisions(sim.BodyId(ObstacleBodyName(static_cast<int>(i))), false);
  }
  const long test_steps = StepsFor(options.test_time, options.timestep);
  r.success = true;
  for (const std::string& name : options.tests) {
    sim.Restore(settled);
    SimulationTest t;
    t.name = name;
    if (name == "gravity") {
      t.gravity_W = options.gravity;
    } else {
      t.force_W = options.force_factor * r.weight * FindForceTest(name)->direction;
    }
    sim.SetGravity(t.gravity_W);
    sim.SetExternalForce(body, t.force_W);
    sim.Step(test_steps);
    t.displacement = (sim.BodyCenterOfMass(body) - p_settled).norm();
    t.rotation = RotationAngle(sim.BodyPose(body).linear() * R_settled.transpose());
    t.success = std::isfinite(t.displacement) && std::isfinite(t.rotation) &&
                t.displacement < options.max_displacement && t.rotation < options.max_rotation;
    for (const SimContact& c : sim.Contacts()) t.object_contacts_at_end += TouchesObject(c) ? 1 : 0;
    t.warnings = sim.Warnings();
    r.success = r.success && t.success;
    r.tests.push_back(t);
  }
  r.steps = sim.steps();
  r.simulated_seconds = static_cast<double>(r.steps) * options.timestep;
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace graspq::simulation
