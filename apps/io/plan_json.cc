// The `graspq plan` JSON document (apps/io/plan_json.h).
#include "io/plan_json.h"

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "commands/object_options.h"
#include "commands/tool_frame.h"
#include "graspq/common/version.h"
#include "io/grasp_json.h"
#include "io/uncertainty_json.h"
#include "io/planner_reproducer.h"
#include "io/reproducer.h"

namespace graspq::app {
namespace {

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json Vec(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Num(v[i]));
  return a;
}
nlohmann::json Vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Rows(const Eigen::MatrixXd& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(Vec(m.row(r).transpose()));
  return a;
}
nlohmann::json PoseJson(const Eigen::Isometry3d& X) { return PoseJsonBothOrders(X); }

const char* ContactModelName(quality::ContactModel m) {
  return m == quality::ContactModel::kSoftFinger ? "soft_finger" : "hard_finger";
}

nlohmann::json EpsilonJson(const quality::EpsilonResult& r) {
  nlohmann::json j = QualityResultToJson(r);  // the same form as `graspq score`
  j["force_closure"] = r.status == quality::EpsilonStatus::kForceClosure;
  return j;
}

nlohmann::json MeasuresJson(const planner::GraspMeasures& m, const planner::ScoringOptions& scoring) {
  nlohmann::json j = {{"Q_S", EpsilonJson(m.q_s)}, {"Q_F", EpsilonJson(m.q_f)}, {"Q_U", EpsilonJson(m.q_u)}};
  if (m.q_u_worst) j["Q_U"]["worst_case"] = WorstCaseToJson(*m.q_u_worst, planner::WorstCaseOptionsOf(scoring));
  if (m.pcr) {
    j["PCR"] = {{"value", m.pcr->value},
                {"status", quality::PcrStatusName(m.pcr->status)},
                {"method", quality::PcrMethodName(m.pcr->method)},
                {"min_margin_N", m.pcr->min_margin},
                {"gap_N", Num(m.pcr->gap)}};
  }
  if (m.pgr) {
    j["PGR"] = {{"value", m.pgr->value},
                {"status", quality::PgrStatusName(m.pgr->status)},
                {"evaluated", m.pgr->evaluated},
                {"total", m.pgr->total},
                {"upper_bound", Num(m.pgr->upper_bound)}};
  }
  return j;
}


nlohmann::json GraspJson(const PlanJsonInput& in, const planner::PlannedGrasp& g) {
  const auto& hand = in.hand;
  nlohmann::json joints = nlohmann::json::object();
  for (int k = 0; k < hand.nq(); ++k) joints[hand.QName(k)] = g.q[k];
  nlohmann::json hc = nlohmann::json::array();
  for (std::size_t j = 0; j < g.contacts.size(); ++j) {
    const auto& c = g.contacts[j];
    hc.push_back({{"point", Vec3(c.p_W)},
                  {"normal", Vec3(c.n_W)},
                  {"link", hand.links[static_cast<std::size_t>(c.link)].name},
                  {"finger", hand.FingerName(c.link)},
                  {"actuator", g.model.contact_actuators[j]},
                  {"max_force", g.model.grasp.contacts[j].max_force},
                  {"gap", c.gap},
                  {"object_face", c.face}});
  }
  nlohmann::json path = nlohmann::json::array();
  for (const auto& X : g.approach.path) {
    const Eigen::Quaterniond q(X.linear());
    path.push_back({X.translation().x(), X.translation().y(), X.translation().z(), q.w(), q.x(), q.y(), q.z()});
  }
  nlohmann::json j;
  j["rank"] = g.rank;
  j["objective"] = planner::ObjectiveName(in.options.objective);
  j["score"] = g.score;
  j["force_closure"] = g.force_closure;
  j["refined"] = g.refined;
  j["candidate"] = g.candidate;
  j["wrist_pose"] = PoseJson(g.X_WH);
  j["pregrasp_pose"] = PoseJson(g.sample.X_WH);
  j["joint_values"] = joints;
  j["q"] = Vec(g.q);
  j["q_preshape"] = Vec(g.q_preshape);
  j["activation"] = Vec(g.sample.activation);
  j["hand_contacts"] = hc;
  j["measures"] = MeasuresJson(g.measures, in.options.scoring);
  j["approach"] = {{"status", planner::ApproachStatusName(g.approach.status)},
                   {"success", g.approach.success},
                   {"checked", g.approach.status != planner::ApproachStatus::kNotChecked},
                   {"start_pose", PoseJson(g.approach.X_WH_start)},
                   {"backoff_direction", {g.approach.backoff_W.x(), g.approach.backoff_W.y(), g.approach.backoff_W.z()}},
                   {"backoff_tilt_deg", g.approach.backoff_tilt_deg},
                   {"path_length", g.approach.path_length},
                   {"iterations", g.approach.iterations},
                   {"seconds", g.approach.seconds},
                   {"path_xyz_wxyz", path}};
  j["actuation_rows"] = g.model.actuator_labels;
  // Issue 22: the force-limit model of the measures, and where the actuator efforts came from.
  j["force_limits"] = {{"model", quality::ToString(g.model.grasp.force_limits)},
                       {"transmission", g.model.statics_transmission},
                       {"actuator_effort_source", g.model.actuator_effort_source},
                       {"joint_stops", {{"used", g.model.statics_stops_used},
                                        {"dropped", g.model.statics_stops_dropped}}}};
  j["timings_s"] = {{"quality", g.times.quality}};
  // Feed this to `graspq score` (e.g. jq '.grasps[0].grasp' plan.json | graspq score -).
  j["grasp"] = ScoreableGraspJson(g.model, in.options.scoring, g.measures.q_u_worst.has_value());
  return j;
}

}  // namespace

nlohmann::json ScoreableGraspJson(const planner::GraspModel& m, const planner::ScoringOptions& o,
                                  bool with_uncertainty) {
  nlohmann::json j = GraspToJson(m.grasp);
  if (with_uncertainty) {  // robust_qu: the contact uncertainty and worst-case options the planner used
    const quality::WorstCaseOptions wo = planner::WorstCaseOptionsOf(o);
    j["uncertainty"] = {{"samples", wo.samples}, {"seed", wo.seed}, {"icr", wo.icr}};
    if (wo.object_pose.Active()) {
      j["uncertainty"]["object_pose"] = {{"translation", wo.object_pose.translation},
                                         {"rotation", wo.object_pose.rotation}};
    }
    const auto u = planner::ContactUncertaintyOf(m, o);
    for (std::size_t i = 0; i < u.size(); ++i) {
      j["contacts"][i]["uncertainty"] = {{"position", u[i].position}, {"normal_angle", u[i].normal_angle}};
    }
  }
  j["hand_jacobian"] = Rows(m.hand_jacobian);
  j["synergies"] = Rows(m.robustness.synergies);
  j["joint_stiffness"] = Vec(m.robustness.joint_stiffness.diagonal());
  j["contact_stiffness"] = {{"tangential", m.robustness.contact_stiffness.tangential},
                            {"normal", m.robustness.contact_stiffness.normal}};
  j["min_force"] = m.robustness.min_force;
  if (!m.robustness.pgr_groups.empty()) j["pgr_groups"] = m.robustness.pgr_groups;  // one PGR state per link
  j["pcr_method"] = quality::PcrMethodName(o.pcr.method);
  j["pgr_budget"] = {{"max_evaluations", o.pgr_max_evaluations}};
  return j;
}

nlohmann::json ObstaclesJson(const std::vector<planner::Obstacle>& obstacles) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& ob : obstacles) {
    if (ob.type == planner::Obstacle::Type::kHalfspace) {
      out.push_back({{"name", ob.name}, {"type", "halfspace"}, {"normal", Vec3(ob.normal_W)}, {"offset", ob.offset}});
    } else {
      out.push_back({{"name", ob.name}, {"type", "box"}, {"size", Vec3(ob.size)}, {"pose", PoseJson(ob.X_WB)}});
    }
  }
  return out;
}

nlohmann::json PlanResultToJson(const PlanJsonInput& in) {
  const auto& r = in.result;
  const auto& s = r.summary;
  const auto& o = in.options;
  nlohmann::json grasps = nlohmann::json::array();
  for (const auto& g : r.grasps) grasps.push_back(GraspJson(in, g));
  const nlohmann::json obstacles = ObstaclesJson(in.scene.obstacles);
  std::size_t fc = 0;
  for (const auto& g : r.grasps) fc += g.force_closure ? 1 : 0;
  std::string message;
  if (r.status == planner::PlanStatus::kNoGraspFound) {
    message = std::string("no grasp with a positive ") + planner::ObjectiveName(o.objective) +
              " (no force-closure grasp for Q) in " + std::to_string(s.samples) + " samples; see summary.rejections";
  } else {
    message = std::to_string(r.grasps.size()) + " grasp(s) found, " + std::to_string(fc) + " force closure (Q_U > 0)";
  }
  nlohmann::json rejections = nlohmann::json::object();
  for (const auto& [k, v] : s.rejections) rejections[k] = v;
  const Eigen::Vector3d p_WCm = in.scene.X_WO * in.object.mass_properties().p_OCm;
  return {
      {"graspq_version", kVersion},
      {"command", "plan"},
      {"status", planner::PlanStatusName(r.status)},
      {"result", CompletionName(!r.failures.empty())},  // failures stay local (docs/planner.md)
      {"failures", PlannerFailuresJson(r.failures)},
      {"message", message},
      {"problem",
       {{"working_directory", std::filesystem::current_path().string()},
        {"hand",
         {{"name", in.hand.name},
          {"urdf", in.hand_arg},
          {"sidecar", in.hand.sidecar_path},
          {"package_path", in.package_path}}},
        {"object",
         {{"name", in.object.name()},
          {"argument", in.object_arg},
          {"triangles", in.object.triangle_count()},
          {"center_of_mass_W", Vec3(p_WCm)},
          {"torque_radius", in.object.torque_radius()},
          // What was done to the mesh and which surface the planner used (commands/object_options.h).
          {"repair", ObjectRepairJson(in.object)},
          {"scale_warnings", ScaleWarnings(in.object, ComputeHandScale(in.hand))}}},
        {"X_WO", PoseJson(in.scene.X_WO)},
        {"obstacles", obstacles},
        {"objective", planner::ObjectiveName(o.objective)}}},
      {"options",
       {{"grasps", o.grasps},
        {"time_limit_s", o.time_limit},
        {"max_samples", o.max_samples},
        {"seed", o.seed},
        {"threads", s.threads},
        {"batch_size", o.batch_size},
        {"approach_ratio", o.sampler.approach_ratio},
        {"opposition_ratio", o.sampler.opposition_ratio},
        {"opposition_cone_rad", planner::SamplerOptionsFor(o).opposition_cone},
        {"local_search",
         {{"ratio", o.local_search.ratio},
          {"elites", o.local_search.elites},
          {"position_radius_m", o.local_search.position_radius},
          {"angle_radius_rad", o.local_search.angle_radius},
          {"activation_fraction", o.local_search.activation_fraction}}},
        {"placement", planner::PlacementModeName(o.placement)},
        {"preshape", {{"kind", r.preshape_kind}, {"basis", r.preshape_basis}, {"labels", r.activation_labels}}},
        {"closing",
         {{"step_rad", o.closing.step},
          {"linear_step_m", o.closing.linear_step},
          {"contact_tolerance_m", o.closing.contact_tolerance},
          {"patch_tolerance_m", o.closing.patch_tolerance},
          {"max_contacts_per_link", o.closing.max_contacts_per_link},
          {"wrist_compliance", o.closing.wrist_compliance},
          {"adaptive", planner::AdaptiveClosingName(o.closing.adaptive)},
          {"friction", planner::ClosingOptionsFor(o).friction}}},
        {"refinement",
         {{"enabled", o.refinement.enabled},
          {"algorithm", planner::RefineAlgorithmName(o.refinement.nlopt.algorithm)},
          {"max_evaluations", o.refinement.nlopt.max_evaluations}}},
        {"distinct_distance_m", o.distinct_distance},
        {"approach_check", o.approach.enabled}}},
      {"conventions",
       {{"units", {{"length", "m"}, {"angle", "rad"}, {"force", "N"}, {"torque", "N*m"}}},
        {"frames", "world W; the object rests at X_WO; wrist pose = hand root frame H in W"},
        {"reference_point", "object centre of mass (world), given explicitly per grasp"},
        {"torque_radius", "object torque radius (largest distance centre of mass - surface), per grasp"},
        {"friction", o.scoring.friction},
        {"contact_model", ContactModelName(o.scoring.contact_model)},
        {"force_bound", quality::ToString(o.scoring.force_bound)},
        {"cone", {{"model", quality::ToString(o.scoring.cone.model)}, {"edges", o.scoring.cone.edges}}},
        {"force_limits", quality::ToString(o.scoring.force_limits)},
        {"link_force_cap_N", o.scoring.link_force_cap},
        {"statics_actuation", planner::StaticsActuationName(o.scoring.statics_actuation)},
        {"joint_stops", o.scoring.joint_stops ? "one-sided reactions at joints on a position limit" : "none"},
        {"max_force", o.scoring.force_limits == quality::ForceLimitModel::kStatics
                          ? "statics: the hand's statics set (joint and actuator efforts); per-link caps"
                          : "realizable normal force from the joint torque limits (per finger)"},
        {"default_max_force_N", o.scoring.default_max_force},
        {"palm_max_force_N", o.scoring.palm_max_force},
        {"normal", "inward (into the object)"},
        {"uncertainty",
         o.objective == planner::Objective::kRobustQU
             ? nlohmann::json{{"position_m", o.scoring.uncertainty_position},
                              {"normal_angle_floor_rad", o.scoring.uncertainty_normal_angle},
                              {"object_pose", {{"translation_m", o.scoring.uncertainty_object_pose.translation},
                                               {"rotation_rad", o.scoring.uncertainty_object_pose.rotation}}},
                              {"normal_angle", "per contact: the largest angle between its normal and the normals of "
                                               "its link's other patch points, at least the floor"},
                              {"bound", "certified worst case of Q_U = Q_U lower bound - support shift "
                                        "(docs/measures.md, Quality under uncertainty)"}}
             : nlohmann::json(nullptr)}}},
      {"grasps", grasps},
      {"summary",
       {{"samples", s.samples},
        {"approach_samples", s.approach_samples},
        {"opposition_samples", s.opposition_samples},
        {"local_samples", s.local_samples},
        {"accepted", s.accepted},
        {"numerical_failures", s.numerical_failures},
        {"rejections", rejections},
        {"batches", s.batches},
        {"stop_reason", s.stop_reason},
        {"refined", s.refined},
        {"refine_improved", s.refine_improved},
        {"refine_evaluations", s.refine_evaluations},
        {"refine_time_limited", s.refine_time_limited},
        {"evaluations_per_second", s.evaluations_per_second},
        {"force_closure", s.force_closure},
        {"distinct_force_closure", s.distinct_force_closure},
        {"distinct_force_closure_per_second", s.distinct_force_closure_per_second},
        {"collision_checks", s.collision_checks},
        {"seed", s.seed},
        {"threads", s.threads},
        {"hand_reach_m", s.reach},
        {"timings_s",
         {{"total", s.total_seconds},
          {"sampling", s.sampling_seconds},
          {"refinement", s.refine_seconds},
          {"measures", s.measures_seconds},
          {"approach", s.approach_seconds},
          {"sampling_thread_sum", s.times.sampling},
          {"preshape_check_thread_sum", s.times.preshape},
          {"closing_thread_sum", s.times.closing},
          {"kinematics_thread_sum", s.times.kinematics},
          {"quality_thread_sum", s.times.quality}}},
        {"versions", s.versions}}}};
}

std::string PlanResultTable(const nlohmann::json& doc) {
  std::ostringstream t;
  t << std::fixed;
  const auto& sum = doc["summary"];
  t << "graspq plan: " << doc["problem"]["hand"]["name"].get<std::string>() << " on "
    << doc["problem"]["object"]["name"].get<std::string>() << ", objective "
    << doc["problem"]["objective"].get<std::string>() << "\n";
  t << "status: " << doc["status"].get<std::string>() << " - " << doc["message"].get<std::string>() << "\n";
  t << "samples " << sum["samples"].get<std::uint64_t>() << " (" << std::setprecision(0)
    << sum["evaluations_per_second"].get<double>() << "/s), accepted " << sum["accepted"].get<std::uint64_t>()
    << ", distinct force closure " << sum["distinct_force_closure"].get<std::uint64_t>() << " ("
    << std::setprecision(1) << sum["distinct_force_closure_per_second"].get<double>() << "/s)"
    << ", stopped by " << sum["stop_reason"].get<std::string>() << ", seed " << sum["seed"].get<std::uint64_t>()
    << ", " << sum["threads"].get<int>() << " thread(s), " << std::setprecision(2)
    << sum["timings_s"]["total"].get<double>() << " s\n";
  t << "rejections:";
  for (const auto& [k, v] : sum["rejections"].items()) t << " " << k << "=" << v.get<std::uint64_t>();
  t << "\n\n";
  t << " rank     score      Q_S      Q_F      Q_U    FC  contacts  approach            wrist position [m]\n";
  for (const auto& g : doc["grasps"]) {
    const auto& m = g["measures"];
    const auto& p = g["wrist_pose"]["position"];
    t << std::setw(5) << g["rank"].get<int>() << std::setprecision(4) << std::setw(10) << g["score"].get<double>()
      << std::setw(9) << m["Q_S"]["value"].get<double>() << std::setw(9) << m["Q_F"]["value"].get<double>()
      << std::setw(9) << m["Q_U"]["value"].get<double>() << std::setw(6)
      << (g["force_closure"].get<bool>() ? "yes" : "no") << std::setw(10) << g["hand_contacts"].size() << "  "
      << std::left << std::setw(18) << g["approach"]["status"].get<std::string>() << std::right
      << std::setprecision(3) << "  (" << p[0].get<double>() << ", " << p[1].get<double>() << ", "
      << p[2].get<double>() << ")\n";
    if (m.contains("PGR")) t << "        PCR " << m["PCR"]["value"].get<double>() << "  PGR " << m["PGR"]["value"].get<double>() << "\n";
  }
  if (doc["grasps"].empty()) t << "  (none)\n";
  t << "\nQ in N (moments divided by the torque radius); contacts on the object surface, inward normals.\n";
  return t.str();
}

}  // namespace graspq::app
