// A planning run as a dataset job record (commands/dataset_record.h).
#include "commands/dataset_record.h"

#include <algorithm>

#include "commands/object_options.h"
#include "graspq/quality/robustness.h"
#include "graspq/quality/uncertainty.h"
#include "io/grasp_json.h"

namespace graspq::app {
namespace {

using dataset::DoubleArray;
using dataset::QualityColumn;

void AppendPose(const Eigen::Isometry3d& X, std::vector<double>* out) {
  const Eigen::Matrix4d m = X.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out->push_back(m(r, c));
  }
}

QualityColumn EpsilonColumn(const std::string& name, const std::vector<planner::PlannedGrasp>& grasps,
                            quality::EpsilonResult planner::GraspMeasures::*field) {
  QualityColumn q;
  q.name = name;
  q.units = "N";
  q.bounds = true;
  nlohmann::json conventions = nlohmann::json::array();
  for (const auto& g : grasps) {
    const quality::EpsilonResult& r = g.measures.*field;
    q.value.push_back(r.value);
    q.lower.push_back(r.lower);
    q.upper.push_back(r.upper);
    q.status.push_back(quality::ToString(r.status));
    conventions.push_back(ConventionsToJson(r.conventions));
  }
  q.conventions_json = conventions.dump();
  return q;
}

// The optional measures: a column when the objective computes the measure (so that a job with zero grasps has
// the same layout), and only if every grasp has it.
template <typename Get>
bool EveryGraspHas(const std::vector<planner::PlannedGrasp>& grasps, bool objective_computes, Get get) {
  return objective_computes &&
         std::all_of(grasps.begin(), grasps.end(), [&](const auto& g) { return get(g).has_value(); });
}

std::vector<QualityColumn> Qualities(const PlanJsonInput& in) {
  const auto& grasps = in.result.grasps;
  std::vector<QualityColumn> cols = {EpsilonColumn("Q_S", grasps, &planner::GraspMeasures::q_s),
                                     EpsilonColumn("Q_F", grasps, &planner::GraspMeasures::q_f),
                                     EpsilonColumn("Q_U", grasps, &planner::GraspMeasures::q_u)};
  if (EveryGraspHas(grasps, in.options.objective == planner::Objective::kRobustQU,
                    [](const auto& g) { return g.measures.q_u_worst; })) {
    QualityColumn q{"Q_U_worst", {}, {}, {}, {}, "N", "", true};
    nlohmann::json conventions = nlohmann::json::array();
    for (const auto& g : grasps) {
      const quality::WorstCaseResult& w = *g.measures.q_u_worst;
      q.value.push_back(w.lower);
      q.lower.push_back(w.lower);
      q.upper.push_back(w.upper);
      q.status.push_back(quality::ToString(w.status));
      conventions.push_back(ConventionsToJson(w.conventions));
    }
    q.conventions_json = conventions.dump();
    cols.push_back(q);
  }
  const bool robust = planner::NeedsRobustness(in.options.objective);
  const nlohmann::json robustness_conventions = {
      {"friction", in.options.scoring.friction},
      {"pcr_method", quality::PcrMethodName(in.options.scoring.pcr.method)},
      {"pgr_max_evaluations", in.options.scoring.pgr_max_evaluations},
      {"force_limits", quality::ToString(in.options.scoring.force_limits)},
      {"definition", "docs/robustness.md (PCR eq. (18), PGR eq. (19))"}};
  if (EveryGraspHas(grasps, robust, [](const auto& g) { return g.measures.pcr; })) {
    QualityColumn q{"PCR", {}, {}, {}, {}, "", robustness_conventions.dump()};
    for (const auto& g : grasps) {
      q.value.push_back(g.measures.pcr->value);
      q.status.push_back(quality::PcrStatusName(g.measures.pcr->status));
      q.units = g.measures.pcr->method == quality::PcrMethod::kExact ? "N" : "N^2";
    }
    cols.push_back(q);
  }
  if (EveryGraspHas(grasps, robust, [](const auto& g) { return g.measures.pgr; })) {
    QualityColumn q{"PGR", {}, {}, {}, {}, "N", robustness_conventions.dump(), true};
    for (const auto& g : grasps) {
      q.value.push_back(g.measures.pgr->value);
      q.lower.push_back(g.measures.pgr->value);
      q.upper.push_back(g.measures.pgr->upper_bound);
      q.status.push_back(quality::PgrStatusName(g.measures.pgr->status));
    }
    cols.push_back(q);
  }
  std::sort(cols.begin(), cols.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return cols;
}

}  // namespace

dataset::JobRecord MakeJobRecord(const PlanJsonInput& in, const dataset::ObjectEntry& object,
                                 const dataset::HandEntry& hand_entry) {
  const kinematics::HandModel& hand = in.hand;
  const auto& grasps = in.result.grasps;
  const std::size_t n = grasps.size();
  const auto nq = static_cast<std::size_t>(hand.nq());
  const std::size_t nz = in.result.activation_labels.size();
  dataset::JobRecord r;
  r.object_file = object.path_as_written;
  r.object_scale = object.scale;
  r.object_size = object.size;
  r.object_repair = object.repair;
  r.object_record_json = ObjectRepairJson(in.object).dump();
  r.object_pose.shape = {4, 4};
  AppendPose(in.scene.X_WO, &r.object_pose.values);
  r.hand_name = hand.name;
  r.hand_urdf = hand_entry.urdf_as_written;
  r.hand_sidecar = hand_entry.sidecar_as_written;
  for (int k = 0; k < hand.nq(); ++k) r.joint_names.push_back(hand.QName(k));
  r.activation_labels = in.result.activation_labels;
  r.objective = planner::ObjectiveName(in.options.objective);

  r.transforms.shape = {n, 4, 4};
  r.pregrasp_transforms.shape = {n, 4, 4};
  r.joint_values.shape = {n, nq};
  r.activation.shape = {n, nz};
  r.contact_offsets.push_back(0);
  for (const auto& g : grasps) {
    AppendPose(g.X_WH, &r.transforms.values);
    AppendPose(g.sample.X_WH, &r.pregrasp_transforms.values);
    for (Eigen::Index k = 0; k < g.q.size(); ++k) r.joint_values.values.push_back(g.q[k]);
    for (Eigen::Index k = 0; k < g.sample.activation.size(); ++k) r.activation.values.push_back(g.sample.activation[k]);
    r.score.push_back(g.score);
    r.force_closure.push_back(g.force_closure ? 1 : 0);
    for (std::size_t j = 0; j < g.contacts.size(); ++j) {
      const auto& c = g.contacts[j];
      r.contact_points.values.insert(r.contact_points.values.end(), {c.p_W.x(), c.p_W.y(), c.p_W.z()});
      r.contact_normals.values.insert(r.contact_normals.values.end(), {c.n_W.x(), c.n_W.y(), c.n_W.z()});
      r.contact_links.push_back(hand.links[static_cast<std::size_t>(c.link)].name);
      r.contact_max_force.push_back(g.model.grasp.contacts[j].max_force);
    }
    r.contact_offsets.push_back(r.contact_offsets.back() + static_cast<std::int64_t>(g.contacts.size()));
  }
  const auto m = static_cast<std::size_t>(r.contact_offsets.back());
  r.contact_points.shape = {m, 3};
  r.contact_normals.shape = {m, 3};
  r.qualities = Qualities(in);

  const nlohmann::json doc = PlanResultToJson(in);
  r.options_json = nlohmann::json{{"options", doc["options"]}, {"conventions", doc["conventions"]},
                                  {"problem", doc["problem"]}}.dump();
  r.summary_json = nlohmann::json{{"status", doc["status"]}, {"message", doc["message"]}, {"result", doc["result"]},
                                  {"failures", doc["failures"]}, {"summary", doc["summary"]}}.dump();
  return r;
}

}  // namespace graspq::app
