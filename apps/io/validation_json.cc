#include "io/validation_json.h"

#include "graspq/quality/force_limits.h"

namespace graspq::app {

using nlohmann::json;

json ValidationConventionsJson(const planner::PlannerOptions& o) {
  const planner::ScoringOptions& s = o.scoring;
  json paper = {
      {"model", "paper"},
      {"description",
       "Sec. III-C scalars: each contact's f_max is its realizable normal force from the joint "
       "torque limits, default_max_force where none bounds it, palm_max_force on the palm"},
      {"default_max_force", s.default_max_force},
      {"palm_max_force", s.palm_max_force}};
  json statics = {
      {"model", "statics"},
      {"description",
       "the hand's statics (hand actuators' efforts, one-sided joint stops at the joints the "
       "closing left at a limit or blocked, link force cap); the grasp model rebuilt from "
       "the planned closing with ScoringOptions::force_limits = statics"},
      {"link_force_cap", s.link_force_cap},
      {"joint_stops", s.joint_stops}};
  return {
      {"friction", s.friction},
      {"contact_model", "hard_finger"},
      {"force_bound", quality::ToString(s.force_bound)},
      {"cone", {{"model", quality::ToString(s.cone.model)}, {"edges", s.cone.edges}}},
      {"reference_point", "object centre of mass"},
      {"torque_scale",
       "object torque radius: largest distance from the centre of mass to the surface [m]; moments "
       "are divided by it, so every wrench component is in N"},
      {"not_force_closure", "0 (not force closure, degenerate or undecided ε-measures)"},
      {"force_limits",
       {{"q_s", paper},
        {"q_f", paper},
        {"q_u", paper},
        {"q_f_statics", statics},
        {"q_u_statics", statics},
        {"pcr", "contact stiffness and joint stiffness of the robustness model; no force bound"},
        {"pgr", "as pcr"},
        {"q_unit", "every contact's normal force bounded by 1 (GraspIt!'s unit-force epsilon)"}}},
      {"q_unit",
       "GraspIt! epsilon: Q over GWS_S (convex hull of the union of the contacts' 8-edge linear "
       "cones with "
       "unit normal force), same contacts, reference point and torque scale as the other measures; "
       "dimensionless"},
      {"pcr", {{"method", quality::PcrMethodName(s.pcr.method)}, {"min_force", s.min_force}}},
      {"pgr",
       {{"max_evaluations", s.pgr_max_evaluations},
        {"note",
         "PCR evaluations of the search are capped: with status evaluation_budget the PGR is the "
         "best "
         "found (a lower bound)"}}},
      {"planner",
       {{"objective", planner::ObjectiveName(o.objective)},
        {"grasps_per_object", o.grasps},
        {"max_samples", o.max_samples},
        {"time_limit", o.time_limit},
        {"seed", o.seed},
        {"refinement", o.refinement.enabled},
        {"approach_check", o.approach.enabled},
        {"placement", planner::PlacementModeName(o.placement)},
        {"distinct_distance", o.distinct_distance}}},
  };
}

json ValidationStatisticsJson(const experiments::ValidationStatistics& s) {
  json measures = json::array();
  for (const experiments::MeasureStatistics& m : s.measures) {
    json per_object = json::object();
    for (std::size_t i = 0; i < s.objects.size(); ++i)
      per_object[s.objects[i]] = m.spearman_object[i];
    json top = json::array();
    for (std::size_t i = 0; i < s.top_k.size(); ++i) {
      top.push_back({{"k", s.top_k[i]},
                     {"success_rate", m.top_k_success[i]},
                     {"held_fraction", m.top_k_held[i]}});
    }
    measures.push_back({{"measure", m.measure},
                        {"spearman", m.spearman},
                        {"spearman_per_object", per_object},
                        {"top_k", top}});
  }
  return {
      {"counts",
       {{"grasps", s.rows},
        {"usable", s.usable},
        {"failures", s.rows - s.usable},
        {"successes", s.successes},
        {"success_rate", s.success_rate},
        {"object_success_rate", s.object_success_rate},
        {"mean_held_fraction", s.mean_held_fraction}}},
      {"spearman_against", "held_fraction (ties averaged), over the usable grasps"},
      {"top_k_rule",
       "per object, the k grasps with the highest value (ties at the k-th value pro rata), success "
       "rate averaged over the objects"},
      {"measures", measures}};
}

}  // namespace graspq::app
