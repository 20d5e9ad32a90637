#include "commands/object_options.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspq/common/error.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/objects/validation.h"
#include "io/cli_checks.h"

namespace graspq::app {

void AddObjectLoadOptions(CLI::App& cmd, ObjectLoadArgs* args, const std::string& size_flag) {
  cmd.add_option("--repair", args->repair,
                 "Mesh repair: auto (default: repair, else an alpha-wrap proxy), topology (no geometry change), "
                 "wrap (always the proxy), none (refuse any defect)")
      ->check(CLI::IsMember({"auto", "topology", "wrap", "none"}));
  cmd.add_option(size_flag, args->size,
                 "Scale a mesh file so that its longest bounding-box edge is L metres (overrides the scale)")
      ->check(app::Positive());
}

HandScale ComputeHandScale(const kinematics::HandModel& hand) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(hand.nq());
  for (int k = 0; k < hand.nq(); ++k) {
    const auto& j = hand.joints[hand.q_joints[k]];
    q[k] = std::clamp(0.0, std::isfinite(j.lower) ? j.lower : -1e300, std::isfinite(j.upper) ? j.upper : 1e300);
  }
  const kinematics::LinkPoses X_WL = kinematics::ForwardKinematics(hand, Eigen::Isometry3d::Identity(), q);
  std::vector<Eigen::Vector3d> points;
  for (const auto& X : X_WL) points.push_back(X.translation());
  const Eigen::Matrix3Xd tips = kinematics::FingertipPositions(hand, X_WL);
  for (int i = 0; i < tips.cols(); ++i) {
    if (tips.col(i).allFinite()) points.push_back(tips.col(i));
  }
  HandScale s;
  for (std::size_t a = 0; a < points.size(); ++a) {
    for (std::size_t b = a + 1; b < points.size(); ++b) s.span = std::max(s.span, (points[a] - points[b]).norm());
  }
  double width = std::numeric_limits<double>::infinity();
  for (const auto& f : hand.fingers) {
    if (f.tip_link < 0) continue;
    for (const auto& c : hand.links[f.tip_link].collisions) {
      if (c.type == kinematics::ShapeType::kSphere || c.type == kinematics::ShapeType::kCylinder) {
        width = std::min(width, 2 * c.radius);
      } else if (c.type == kinematics::ShapeType::kBox) {
        width = std::min(width, c.box_size.minCoeff());
      }
    }
  }
  s.fingertip_width = std::isfinite(width) && width > 0 ? width : s.span / 10;
  return s;
}

objects::LoadOptions ObjectLoadOptions(const ObjectLoadArgs& args, double scale, const HandScale* hand) {
  objects::LoadOptions o;
  o.scale = scale;
  o.size = args.size;
  o.repair.mode = objects::ParseRepairMode(args.repair, "--repair");
  if (hand != nullptr) o.repair.hand_fingertip_width = hand->fingertip_width;
  return o;
}

objects::ObjectModel LoadObjectWithOptions(const std::string& spec, const ObjectLoadArgs& args, double scale,
                                           const HandScale* hand, const std::string& what) {
  return experiments::LoadObjectSpec(spec, ObjectLoadOptions(args, scale, hand), what);
}

std::vector<std::string> ScaleWarnings(const objects::ObjectModel& object, const HandScale& hand) {
  std::vector<std::string> out;
  const double longest = object.bounding_box().sizes().maxCoeff();
  const double scale = object.report().scale;
  if (hand.span > 0 && longest > 3 * hand.span) {
    out.push_back(::graspq::internal::Concat(
        "object '", object.name(), "' is ", longest, " m long, ", longest / hand.span,
        " times the hand's span of ", hand.span, " m: is the mesh in other units? Pass --object-scale (e.g. ",
        scale * 0.001, " for millimetres) or --object-size L"));
  } else if (hand.fingertip_width > 0 && longest < hand.fingertip_width) {
    out.push_back(::graspq::internal::Concat("object '", object.name(), "' is ", longest,
                                             " m long, smaller than the hand's fingertip (", hand.fingertip_width,
                                             " m): is the mesh in other units? Check --object-scale (now ", scale,
                                             ") or pass --object-size L"));
  }
  return out;
}

nlohmann::json ObjectRepairJson(const objects::ObjectModel& object) {
  const objects::MeshReport& r = object.report();
  const objects::RepairReport& rr = r.repair;
  nlohmann::json repairs = nlohmann::json::array();
  for (const auto& x : r.repairs) repairs.push_back({{"kind", x.kind}, {"count", x.count}});
  nlohmann::json j = {{"mode", objects::RepairModeName(rr.mode)},
                      {"surface", objects::SurfaceSourceName(rr.surface)},
                      {"scale", r.scale},
                      {"repairs", repairs},
                      {"input_problems", rr.input_problems},
                      {"warnings", r.warnings},
                      {"volume_input", rr.input_volume},
                      {"volume", rr.volume}};
  j["mass_properties_from"] =
      rr.surface == objects::SurfaceSource::kProxy
          ? "alpha-wrap proxy (encloses the input at the offset: volume slightly above the input's)"
          : std::string("mesh (") + objects::SurfaceSourceName(rr.surface) + ")";
  if (rr.wrapped) {
    j["proxy"] = {{"alpha", rr.alpha},
                  {"offset", rr.offset},
                  {"triangles", rr.proxy_triangles},
                  {"hausdorff_input_to_proxy", rr.hausdorff_input_to_proxy},
                  {"hausdorff_proxy_to_input", rr.hausdorff_proxy_to_input},
                  {"method", "CGAL Alpha_wrap_3; one-sided Hausdorff by CGAL PMP sampling (10000 points + vertices)"}};
  } else {
    j["proxy"] = nullptr;
  }
  return j;
}

}  // namespace graspq::app
