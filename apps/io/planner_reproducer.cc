#include "io/planner_reproducer.h"

#include "commands/tool_frame.h"
#include "graspq/common/error.h"
#include "io/plan_json.h"
#include "io/reproducer.h"

namespace graspq::app {

nlohmann::json PlannerFailuresJson(const std::vector<planner::CandidateFailure>& failures) {
  nlohmann::json list = nlohmann::json::array();
  for (const planner::CandidateFailure& f : failures) {
    list.push_back({{"candidate", f.candidate},
                    {"phase", f.phase},
                    {"status", planner::kRejectNumericalFailure},
                    {"error", f.message},
                    {"X_WH", PoseJsonBothOrders(f.sample.X_WH)},
                    {"activation", std::vector<double>(f.sample.activation.data(),
                                                       f.sample.activation.data() + f.sample.activation.size())}});
  }
  return list;
}

void WritePlannerReproducers(const std::vector<planner::CandidateFailure>& failures,
                             const planner::ScoringOptions& scoring, const std::string& dir,
                             const std::string& prefix, nlohmann::json* items) {
  GRASPQ_DEMAND(items->is_array() && items->size() == failures.size(), "one JSON item per failure");
  std::size_t files = 0;
  for (std::size_t k = 0; k < failures.size() && files < kMaxReproducerFiles; ++k) {
    const planner::CandidateFailure& f = failures[k];
    if (!f.model) continue;
    const std::string path = WriteReproducerFile(
        ScoreableGraspJson(*f.model, scoring), dir,
        prefix + "failure_" + std::to_string(k) + "_candidate_" + std::to_string(f.candidate) + ".grasp.json");
    if (path.empty()) continue;
    ++files;
    (*items)[k]["reproducer"] = path;
    (*items)[k]["reproduce"] = "graspq score '" + path + "'";
  }
}

}  // namespace graspq::app
