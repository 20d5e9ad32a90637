#include "commands/tool_frame.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "io/number_text.h"

namespace graspq::app {

const char* const kQuaternionConvention =
    "quaternion_wxyz = [w, x, y, z] (Eigen, SynGrasp); quaternion_xyzw = [x, y, z, w] (ROS geometry_msgs, tf2); "
    "same rotation, w >= 0";

nlohmann::json PoseJsonBothOrders(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < 4; ++r) rows.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  return {{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
          {"quaternion_xyzw", {q.x(), q.y(), q.z(), q.w()}},
          {"matrix", rows}};
}

ToolFrame ParseToolFrame(const kinematics::HandModel& hand, const std::string& spec) {
  ToolFrame t;
  t.spec = spec;
  const std::size_t colon = spec.find(':');
  const std::string link = spec.substr(0, colon);
  std::string names;
  for (const auto& l : hand.links) names += (names.empty() ? "" : ", ") + l.name;
  t.link = -1;
  for (std::size_t l = 0; l < hand.links.size(); ++l) {
    if (hand.links[l].name == link) t.link = static_cast<int>(l);
  }
  GRASPQ_THROW_UNLESS(t.link >= 0, "--tcp '", spec, "': '", link, "' is not a link of hand ", hand.name, " (links: ",
                      names, ")");
  if (colon != std::string::npos) {
    const std::optional<std::vector<double>> v = ParseNumberList(spec.substr(colon + 1), ',');
    GRASPQ_THROW_UNLESS(v && v->size() == 3, "--tcp '", spec, "': the offset must be x,y,z in metres");
    t.p_L = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
  }
  return t;
}

Eigen::Isometry3d ToolPose(const kinematics::HandModel& hand, const ToolFrame& tool, const Eigen::Isometry3d& X_WH,
                           const Eigen::VectorXd& q) {
  const kinematics::LinkPoses X = kinematics::ForwardKinematics(hand, X_WH, q);
  Eigen::Isometry3d X_WT = X[static_cast<std::size_t>(tool.link)];
  X_WT.translation() = X_WT * tool.p_L;
  return X_WT;
}

void AddPoseConventions(const kinematics::HandModel& hand, const ToolFrame* tool,
                        const std::vector<Eigen::Isometry3d>& X_WH, const std::vector<Eigen::VectorXd>& q,
                        nlohmann::json* doc) {
  nlohmann::json& c = (*doc)["conventions"];
  c["quaternion"] = kQuaternionConvention;
  c["wrist_pose"] = "pose of the hand root link '" + hand.links[0].name + "' (frame H) in W";
  if (tool == nullptr) return;
  c["tool_frame"] = {{"spec", tool->spec},
                     {"link", hand.links[static_cast<std::size_t>(tool->link)].name},
                     {"offset_m", {tool->p_L.x(), tool->p_L.y(), tool->p_L.z()}},
                     {"tcp_pose", "pose of the tool frame (link orientation, origin at the offset) in W at the "
                                  "grasp's joint values"}};
  nlohmann::json& grasps = (*doc)["grasps"];
  GRASPQ_DEMAND(grasps.size() == X_WH.size() && X_WH.size() == q.size(), "one pose per grasp");
  for (std::size_t i = 0; i < X_WH.size(); ++i) grasps[i]["tcp_pose"] = PoseJsonBothOrders(ToolPose(hand, *tool, X_WH[i], q[i]));
}

}  // namespace graspq::app
