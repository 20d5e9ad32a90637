// The `graspq simulate` report (apps/io/simulation_json.h).
#include "io/simulation_json.h"

#include <iomanip>
#include <sstream>

#include "commands/tool_frame.h"
#include "graspq/common/version.h"
#include "graspq/simulation/mujoco_model.h"

namespace graspq::app {
namespace {

using nlohmann::json;

json Vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json Named(const std::vector<std::pair<std::string, double>>& values) {
  json out = json::object();
  for (const auto& [name, v] : values) out[name] = v;
  return out;
}

json ContactJson(const simulation::SimContact& c) {
  const bool object_first = c.body1 == simulation::kObjectBody;
  // Reported from the object's side: the other body, the normal into the object, the force on the object.
  const Eigen::Vector3d n_into_object = object_first ? -c.n_W : c.n_W;
  const Eigen::Vector3d f_on_object = object_first ? -c.f_W : c.f_W;
  return {{"body", object_first ? c.body2 : c.body1},
          {"geom", object_first ? c.geom2 : c.geom1},
          {"position", Vec3(c.p_W)},
          {"normal_into_object", Vec3(n_into_object)},
          {"normal_force_N", c.normal_force},
          {"force_on_object_N", Vec3(f_on_object)},
          {"distance_m", c.distance}};
}

}  // namespace

json SimulationConventionsJson(const simulation::SimulationOptions& o) {
  return {
      {"engine", "MuJoCo " + simulation::MujocoVersion()},
      {"units", {{"length", "m"}, {"angle", "rad"}, {"force", "N"}, {"torque", "N*m"}, {"time", "s"}}},
      {"frames", "world W of the plan; test directions are world axes; forces act at the object's centre of mass"},
      {"timestep_s", o.timestep},
      {"integrator", o.integrator},
      {"solver", o.solver},
      {"iterations", o.iterations},
      {"tolerance", o.tolerance},
      {"cone", o.cone},
      {"multiccd", o.multiccd},
      {"solref", {o.solref[0], o.solref[1]}},
      {"solimp", {o.solimp[0], o.solimp[1], o.solimp[2]}},
      {"joint_armature", "per joint: max actuation torque / armature acceleration"},
      {"armature_acceleration", {{"linear_m_s2", o.armature_acceleration_linear},
                                 {"angular_rad_s2", o.armature_acceleration_angular}}},
      {"friction", o.friction},
      {"condim", o.condim},
      {"torsional_friction_m", o.condim == 4 ? json(o.torsional_friction) : json(nullptr)},
      {"friction_combination", "every geom has this friction (MuJoCo takes the maximum of the two geoms')"},
      {"object_collision", "convex hull of graspq's repaired surface (MuJoCo collides mesh hulls)"},
      {"object_mass_properties", "graspq's (ObjectModel: density 1000 kg/m^3 unless the plan said otherwise)"},
      {"hand_density_kg_m3", o.hand_density},
      {"hand_base", "welded at the grasp's wrist_pose"},
      {"start_posture", o.close ? "the hand's open posture (pre-grasp) at the wrist pose" : "open posture, hand not closed"},
      {"closing",
       o.close ? (o.hold_posture
                      ? "force-controlled motors: every closing actuator at closing_sign x its sidecar effort; posture "
                        "actuators (closing_sign 0) hold their joints at the start posture (joint springs k = effort / "
                        "hold_error, no force limit: non-backdrivable, as a Barrett spread); undriven joints passive (0)"
                      : "force-controlled motors: every closing actuator at closing_sign x its sidecar effort; posture "
                        "actuators and undriven joints passive (0)")
               : "none: every control 0 (open-hand test)"},
      {"hand_closed", o.close},
      {"joint_damping", "per joint: max actuation torque / closing speed"},
      {"closing_speed", {{"linear_m_s", o.closing_speed_linear}, {"angular_rad_s", o.closing_speed_angular}}},
      {"posture_actuators", o.hold_posture ? "held" : "passive"},
      {"hold_error", {{"linear_m", o.hold_error_linear}, {"angular_rad", o.hold_error_angular}}},
      {"start_self_collisions", "hand link pairs that intersect at the start posture are not collided (the planner "
                                "ignores self-collisions present in the pre-shape); listed per grasp"},
      {"close_time_s", o.close_time},
      {"settle_time_s", o.settle_time},
      {"gravity_while_closing", false},
      {"test_time_s", o.test_time},
      {"tests", o.tests},
      {"force_factor_k", o.force_factor},
      {"test_force", "k x object weight (m |g|) along the test's world axis; gravity off (test 'gravity': gravity "
                     "on, no force)"},
      {"gravity_m_s2", Vec3(o.gravity)},
      {"obstacles_in_tests", o.obstacles_in_tests},
      {"restart", "every test starts from the same settled state (exact copy of MuJoCo's mjData)"},
      {"success",
       "per test: centre-of-mass displacement < max_displacement and rotation < max_rotation, relative to the "
       "settled state; a grasp succeeds when every test does"},
      {"max_displacement_m", o.max_displacement},
      {"max_rotation_rad", o.max_rotation},
  };
}

json SimulatedGraspJson(const PlannedHandConfiguration& g, const simulation::SimulationResult& r) {
  json tests = json::array();
  for (const simulation::SimulationTest& t : r.tests) {
    tests.push_back({{"name", t.name},
                     {"force_N", Vec3(t.force_W)},
                     {"gravity_m_s2", Vec3(t.gravity_W)},
                     {"displacement_m", t.displacement},
                     {"rotation_rad", t.rotation},
                     {"success", t.success},
                     {"object_contacts_at_end", t.object_contacts_at_end},
                     {"warnings", t.warnings}});
  }
  json contacts = json::array();
  for (const simulation::SimContact& c : r.contacts) contacts.push_back(ContactJson(c));
  json actuators = json::array();
  for (std::size_t i = 0; i < r.actuator_names.size(); ++i) {
    actuators.push_back({{"name", r.actuator_names[i]},
                         {"control", r.controls[static_cast<Eigen::Index>(i)]},
                         {"force", r.actuator_forces[static_cast<Eigen::Index>(i)]}});
  }
  int passed = 0;
  for (const auto& t : r.tests) passed += t.success ? 1 : 0;
  return {{"index", g.index},
          {"rank", g.rank},
          {"planned_measures", g.measures},
          {"success", r.success},
          {"tests_passed", passed},
          {"tests", tests},
          {"object_mass_kg", r.object_mass},
          {"object_weight_N", r.weight},
          {"settled",
           {{"object_pose", PoseJsonBothOrders(r.X_WO_settled)},
            {"displacement_from_plan_m", r.settle_displacement},
            {"rotation_from_plan_rad", r.settle_rotation},
            {"contacts", contacts},
            {"actuators", actuators},
            {"joint_actuation", Named(r.joint_torques)},
            {"joint_positions", Named(r.joint_positions)}}},
          {"warnings", r.warnings},
          {"start_self_collisions", r.start_self_collisions},
          {"steps", r.steps},
          {"simulated_time_s", r.simulated_seconds},
          {"timings_s", {{"wall", r.wall_seconds}}}};
}

json SimulationReportJson(const SimulationProblem& p, const simulation::SimulationOptions& o,
                          const std::vector<simulation::SimulationResult>& results, double total_seconds) {
  json grasps = json::array();
  int succeeded = 0;
  long steps = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    grasps.push_back(SimulatedGraspJson(p.grasps[i], results[i]));
    succeeded += results[i].success ? 1 : 0;
    steps += results[i].steps;
  }
  return {{"graspq_version", kVersion},
          {"command", "simulate"},
          {"source", p.source},
          {"conventions", SimulationConventionsJson(o)},
          {"grasps", grasps},
          {"summary",
           {{"simulated", results.size()},
            {"succeeded", succeeded},
            {"steps", steps},
            {"timings_s", {{"total", total_seconds}}}}}};
}

std::string SimulationReportTable(const json& report) {
  std::ostringstream t;
  t << "graspq simulate: " << report["source"]["file"].get<std::string>() << " ("
    << report["conventions"]["engine"].get<std::string>() << ", friction "
    << report["conventions"]["friction"].get<double>() << ", k " << report["conventions"]["force_factor_k"].get<double>()
    << ")\n";
  t << " grasp  rank  success  tests";
  for (const auto& name : report["conventions"]["tests"]) t << std::setw(9) << name.get<std::string>();
  t << "   [displacement, mm]\n";
  for (const auto& g : report["grasps"]) {
    t << std::setw(6) << g["index"].get<int>() << std::setw(6) << g["rank"].dump() << std::setw(9)
      << (g["success"].get<bool>() ? "yes" : "no") << std::setw(4) << g["tests_passed"].get<int>() << "/"
      << g["tests"].size() << " ";
    for (const auto& test : g["tests"]) {
      std::ostringstream cell;
      cell << std::fixed << std::setprecision(2) << 1000 * test["displacement_m"].get<double>()
           << (test["success"].get<bool>() ? "" : "!");
      t << std::setw(9) << cell.str();
    }
    t << "\n";
  }
  t << "succeeded " << report["summary"]["succeeded"].get<int>() << " of " << report["summary"]["simulated"].get<int>()
    << " ('!': test failed)\n";
  return t.str();
}

}  // namespace graspq::app
