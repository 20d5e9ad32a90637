// `graspq hand info HAND.urdf` and `graspq hand fk HAND.urdf --q ... | --synergy ...`: hand model
// summary with a validation report, and link poses / fingertips / point Jacobians at a posture.
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "commands/hand_init.h"
#include "commands/hand_mjcf.h"
#include "commands/hand_options.h"
#include "graspq/common/error.h"
#include "graspq/kinematics/kinematics.h"
#include "io/output.h"
#include "io/number_text.h"

namespace graspq::app {
namespace {

using kinematics::HandModel;

// JSON has no infinity: unlimited values are written as null.
nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json Vec(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(Num(v[i]));
  return a;
}
nlohmann::json Rows(const Eigen::MatrixXd& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(Vec(m.row(r).transpose()));
  return a;
}
nlohmann::json Names(const HandModel& m, const std::vector<int>& links) {
  nlohmann::json a = nlohmann::json::array();
  for (int l : links) a.push_back(m.links[static_cast<size_t>(l)].name);
  return a;
}
nlohmann::json ByJoint(const HandModel& m, const Eigen::VectorXd& v) {
  nlohmann::json o = nlohmann::json::object();
  for (int k = 0; k < m.nq(); ++k) o[m.QName(k)] = Num(v[k]);
  return o;
}

const nlohmann::json kUnits = {{"length", "m"},
                               {"angle", "rad"},
                               {"torque", "N*m"},
                               {"force", "N"},
                               {"unlimited", "null"}};

kinematics::HandModel Load(const std::string& urdf, const std::string& sidecar,
                           const std::vector<std::string>& package_path) {
  return kinematics::LoadHand(urdf, HandLoadOptions(sidecar, package_path));
}

nlohmann::json ShapeJson(const kinematics::CollisionShape& s) {
  const Eigen::Quaterniond r(s.X_LG.linear());
  nlohmann::json j = {{"type", kinematics::ShapeTypeName(s.type)},
                      {"xyz", Vec(s.X_LG.translation())},
                      {"quaternion_wxyz", {r.w(), r.x(), r.y(), r.z()}},
                      {"quaternion_xyzw", {r.x(), r.y(), r.z(), r.w()}}};
  switch (s.type) {
    case kinematics::ShapeType::kBox: j["size"] = Vec(s.box_size); break;
    case kinematics::ShapeType::kCylinder: j["radius"] = s.radius; j["length"] = s.length; break;
    case kinematics::ShapeType::kSphere: j["radius"] = s.radius; break;
    case kinematics::ShapeType::kMesh:
      j["file"] = s.mesh_file;
      j["uri"] = s.mesh_uri;
      j["scale"] = Vec(s.mesh_scale);
      break;
  }
  return j;
}

nlohmann::json InfoJson(const HandModel& m) {
  nlohmann::json joints = nlohmann::json::array();
  for (const kinematics::Joint& j : m.joints) {
    nlohmann::json o = {{"name", j.name},
                        {"type", kinematics::JointTypeName(j.type)},
                        {"parent", m.links[static_cast<size_t>(j.parent_link)].name},
                        {"child", m.links[static_cast<size_t>(j.child_link)].name}};
    if (j.movable()) {
      o["axis"] = Vec(j.axis_J);
      o["lower"] = Num(j.lower);
      o["upper"] = Num(j.upper);
      o["effort"] = Num(j.effort);
      o["velocity"] = Num(j.velocity);
      o["q_index"] = j.q_index;
      o["mimic"] = j.is_mimic() ? nlohmann::json{{"joint", m.joints[static_cast<size_t>(j.mimic_joint)].name},
                                                 {"master", m.QName(j.q_index)},
                                                 {"multiplier", j.multiplier},
                                                 {"offset", j.offset}}
                                : nlohmann::json(nullptr);
    }
    joints.push_back(o);
  }
  nlohmann::json actuators = nlohmann::json::array();
  for (const kinematics::Actuator& a : m.actuators) {
    nlohmann::json ratios = nlohmann::json::object();
    for (int k = 0; k < m.nq(); ++k) {
      if (a.ratios[k] != 0.0) ratios[m.QName(k)] = a.ratios[k];
    }
    actuators.push_back({{"name", a.name},
                         {"ratios", ratios},
                         {"effort", Num(a.effort)},
                         {"closing_sign", a.closing_sign},
                         {"adaptive", a.adaptive}});
  }
  nlohmann::json fingers = nlohmann::json::array();
  for (size_t f = 0; f < m.fingers.size(); ++f) {
    const kinematics::Finger& finger = m.fingers[f];
    std::vector<int> members;
    for (size_t l = 0; l < m.links.size(); ++l) {
      if (m.links[l].finger == static_cast<int>(f)) members.push_back(static_cast<int>(l));
    }
    fingers.push_back({{"name", finger.name},
                       {"base_link", m.links[static_cast<size_t>(finger.base_link)].name},
                       {"tip_link", finger.tip_link >= 0 ? nlohmann::json(m.links[static_cast<size_t>(finger.tip_link)].name)
                                                         : nlohmann::json(nullptr)},
                       {"tip_point", Vec(finger.p_tip_L)},
                       {"pad_links", Names(m, finger.pad_links)},
                       {"links", Names(m, members)}});
  }
  nlohmann::json links = nlohmann::json::array();
  for (const kinematics::Link& l : m.links) {
    nlohmann::json shapes = nlohmann::json::array();
    for (const auto& s : l.collisions) shapes.push_back(ShapeJson(s));
    nlohmann::json visuals = nlohmann::json::array();
    for (const auto& s : l.visuals) visuals.push_back(ShapeJson(s));
    links.push_back({{"name", l.name},
                     {"parent", l.parent_link >= 0 ? nlohmann::json(m.links[static_cast<size_t>(l.parent_link)].name)
                                                   : nlohmann::json(nullptr)},
                     {"finger", l.finger >= 0 ? nlohmann::json(m.fingers[static_cast<size_t>(l.finger)].name)
                                              : nlohmann::json(nullptr)},
                     {"collisions", shapes},
                     {"visuals", visuals}});
  }
  nlohmann::json synergies = nlohmann::json::array();
  for (const kinematics::SynergyBasis& s : m.synergies) {
    nlohmann::json o = {{"name", s.name}, {"columns", s.S.cols()}, {"source", s.source}, {"q0", Vec(s.q0)}};
    if (s.explained_variance.size() > 0) {
      o["explained_variance"] = Vec(s.explained_variance);
      if (std::isfinite(s.total_variance) && s.total_variance > 0) {
        o["explained_variance_ratio"] = Vec(kinematics::ExplainedVarianceRatio(s));
      }
    }
    synergies.push_back(o);
  }
  nlohmann::json postures = nlohmann::json::array();
  for (const auto& p : m.postures) postures.push_back({{"name", p.name}, {"taxonomy", p.taxonomy}});
  nlohmann::json issues = nlohmann::json::array();
  int warnings = 0;
  for (const auto& i : kinematics::ValidateHand(m)) {
    warnings += i.severity == Severity::kWarning ? 1 : 0;
    issues.push_back({{"severity", i.severity == Severity::kWarning ? "warning" : "info"},
                      {"where", i.where},
                      {"message", i.message}});
  }
  // What `graspq hand init` could not guess (TODO lines of a drafted sidecar) is a warning until removed.
  if (!m.sidecar_path.empty()) {
    for (const std::string& todo : kinematics::DraftTodos(m.sidecar_path)) {
      ++warnings;
      issues.push_back({{"severity", "warning"}, {"where", "sidecar " + m.sidecar_path}, {"message", "TODO(hand init): " + todo}});
    }
  }
  nlohmann::json coords = nlohmann::json::array();
  for (int k = 0; k < m.nq(); ++k) coords.push_back(m.QName(k));
  return {{"hand", m.name},
          {"urdf", m.urdf_path},
          {"sidecar", m.sidecar_path.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.sidecar_path)},
          {"conventions",
           {{"units", kUnits},
            {"root_frame", m.links[0].name},
            {"q", "independent coordinates (non-fixed, non-mimic joints) in 'coordinates' order"},
            {"approach_H", Vec(m.approach_H)},
            {"palm_link", m.links[static_cast<size_t>(m.palm_link)].name}}},
          {"nq", m.nq()},
          {"coordinates", coords},
          {"lower", Vec(kinematics::LowerLimits(m))},
          {"upper", Vec(kinematics::UpperLimits(m))},
          {"effort", Vec(kinematics::EffortLimits(m))},
          {"joint_stiffness", Vec(m.joint_stiffness)},
          {"open_posture", ByJoint(m, m.open_posture)},
          {"joints", joints},
          {"actuators", actuators},
          {"actuation_synergy_matrix", Rows(kinematics::ActuationSynergyMatrix(m))},
          {"fingers", fingers},
          {"links", links},
          {"synergies", synergies},
          {"postures", postures},
          {"self_collision_pairs", m.self_collision_pairs.size()},
          {"validation", {{"ok", warnings == 0}, {"warnings", warnings}, {"issues", issues}}}};
}

std::string Fixed(const nlohmann::json& v, int precision = 4) {
  if (v.is_null()) return "inf";
  std::ostringstream o;
  o << std::fixed << std::setprecision(precision) << v.get<double>();
  return o.str();
}

std::string InfoTable(const nlohmann::json& j) {
  std::ostringstream s;
  s << "hand      " << j["hand"].get<std::string>() << "\nurdf      " << j["urdf"].get<std::string>()
    << "\nsidecar   " << (j["sidecar"].is_null() ? std::string("(none: defaults)") : j["sidecar"].get<std::string>())
    << "\nunits     m, rad, N*m, N\nnq        " << j["nq"].get<int>() << "\n\n";
  s << std::left << std::setw(22) << "joint" << std::setw(11) << "type" << std::setw(5) << "q" << std::setw(10)
    << "lower" << std::setw(10) << "upper" << std::setw(9) << "effort" << "mimic\n";
  for (const auto& jt : j["joints"]) {
    if (jt["type"] == "fixed") continue;
    s << std::setw(22) << jt["name"].get<std::string>() << std::setw(11) << jt["type"].get<std::string>()
      << std::setw(5) << jt["q_index"].get<int>() << std::setw(10) << Fixed(jt["lower"]) << std::setw(10)
      << Fixed(jt["upper"]) << std::setw(9) << Fixed(jt["effort"], 2);
    if (!jt["mimic"].is_null()) {
      s << jt["mimic"]["multiplier"].get<double>() << " * " << jt["mimic"]["master"].get<std::string>() << " + "
        << jt["mimic"]["offset"].get<double>();
    }
    s << "\n";
  }
  s << "\nactuators\n";
  for (const auto& a : j["actuators"]) {
    s << "  " << std::setw(18) << a["name"].get<std::string>() << " effort " << std::setw(6) << Fixed(a["effort"], 2)
      << " closing " << std::setw(3) << a["closing_sign"].get<double>() << (a["adaptive"].get<bool>() ? " adaptive " : " rigid    ");
    for (const auto& [k, v] : a["ratios"].items()) s << k << ":" << v.get<double>() << " ";
    s << "\n";
  }
  s << "\nfingers\n";
  for (const auto& f : j["fingers"]) {
    s << "  " << std::setw(12) << f["name"].get<std::string>() << " tip "
      << (f["tip_link"].is_null() ? std::string("-") : f["tip_link"].get<std::string>()) << ", pads";
    for (const auto& p : f["pad_links"]) s << " " << p.get<std::string>();
    s << "\n";
  }
  s << "\nsynergies\n";
  if (j["synergies"].empty()) s << "  (none)\n";
  for (const auto& b : j["synergies"]) {
    s << "  " << std::setw(14) << b["name"].get<std::string>() << b["columns"].get<int>() << " columns";
    if (b.contains("explained_variance_ratio")) {
      double acc = 0;
      int n = 0;
      for (const auto& r : b["explained_variance_ratio"]) {
        acc += r.get<double>();
        if (++n == 3) break;
      }
      s << ", first 3 explain " << Fixed(acc * 100, 1) << "%";
    }
    s << "\n";
  }
  s << "\nlinks " << j["links"].size() << ", postures " << j["postures"].size() << ", self-collision pairs "
    << j["self_collision_pairs"].get<size_t>() << "\n\nvalidation: "
    << (j["validation"]["ok"].get<bool>() ? "ok" : "warnings") << "\n";
  for (const auto& i : j["validation"]["issues"]) {
    s << "  [" << i["severity"].get<std::string>() << "] " << i["where"].get<std::string>() << ": "
      << i["message"].get<std::string>() << "\n";
  }
  return s.str();
}

Eigen::VectorXd ToVector(const std::vector<double>& v) {
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

struct FkArgs {
  std::string urdf, sidecar, q, synergy, basis, pose, out;
  std::vector<std::string> points, package_path;
  OutputFormat format = OutputFormat::kJson;
};

nlohmann::json FkJson(const FkArgs& args) {
  const HandModel m = Load(args.urdf, args.sidecar, args.package_path);
  GRASPQ_THROW_UNLESS(args.q.empty() != args.synergy.empty(), "hand fk: give exactly one of --q or --synergy");
  Eigen::VectorXd q;
  nlohmann::json input;
  if (!args.q.empty()) {
    q = ToVector(ParseList(args.q, "--q"));
    GRASPQ_THROW_UNLESS(q.size() == m.nq(), "--q: hand '", m.name, "' (", m.urdf_path, ") has nq = ", m.nq(),
                        " independent joints, got ", q.size(), " values");
    input = {{"q", Vec(q)}};
  } else {
    GRASPQ_THROW_UNLESS(!m.synergies.empty(), "--synergy: hand '", m.name, "' has no synergy basis in ",
                        m.sidecar_path.empty() ? std::string("(no sidecar)") : m.sidecar_path);
    const std::string name = args.basis.empty() ? m.synergies.front().name : args.basis;
    const kinematics::SynergyBasis& b = m.Synergy(name);
    const Eigen::VectorXd z = ToVector(ParseList(args.synergy, "--synergy"));
    GRASPQ_THROW_UNLESS(z.size() <= b.S.cols(), "--synergy: basis '", name, "' of hand '", m.name, "' has ",
                        b.S.cols(), " columns, got ", z.size(), " activations");
    q = kinematics::SynergyPosture(b, z);
    input = {{"synergy_basis", name}, {"z", Vec(z)}, {"q", Vec(q)}};
  }
  const Eigen::Isometry3d X_WH = args.pose.empty() ? Eigen::Isometry3d::Identity() : ParseWristPose(args.pose, "--pose");
  const kinematics::LinkPoses X = kinematics::ForwardKinematics(m, X_WH, q);
  nlohmann::json links = nlohmann::json::array();
  for (size_t l = 0; l < m.links.size(); ++l) {
    const Eigen::Quaterniond r(X[l].linear());
    links.push_back({{"name", m.links[l].name},
                     {"position", Vec(X[l].translation())},
                     {"quaternion_wxyz", {r.w(), r.x(), r.y(), r.z()}},
                     {"quaternion_xyzw", {r.x(), r.y(), r.z(), r.w()}},
                     {"rotation", Rows(X[l].linear())}});
  }
  nlohmann::json tips = nlohmann::json::array();
  const Eigen::Matrix3Xd tip = kinematics::FingertipPositions(m, X);
  for (size_t f = 0; f < m.fingers.size(); ++f) {
    if (m.fingers[f].tip_link < 0) continue;
    tips.push_back({{"finger", m.fingers[f].name},
                    {"link", m.links[static_cast<size_t>(m.fingers[f].tip_link)].name},
                    {"position", Vec(tip.col(static_cast<Eigen::Index>(f)))}});
  }
  nlohmann::json points = nlohmann::json::array();
  std::vector<kinematics::LinkPoint> contacts;
  for (size_t i = 0; i < args.points.size(); ++i) {
    const std::string& spec = args.points[i];
    const size_t colon = spec.find(':');
    GRASPQ_THROW_UNLESS(colon != std::string::npos && colon > 0, "--points[", i, "]: expected LINK:x,y,z, got '",
                        spec, "'");
    const int link = m.LinkIndex(spec.substr(0, colon));
    const std::vector<double> p = ParseList(spec.substr(colon + 1), "--points[" + std::to_string(i) + "]");
    GRASPQ_THROW_UNLESS(p.size() == 3, "--points[", i, "]: expected 3 coordinates after '", spec.substr(0, colon + 1),
                        "', got ", p.size());
    contacts.push_back({link, Eigen::Vector3d(p[0], p[1], p[2])});
  }
  nlohmann::json theta = nlohmann::json::object();
  const Eigen::VectorXd th = kinematics::JointPositions(m, q);
  for (size_t j = 0; j < m.joints.size(); ++j) {
    if (m.joints[j].movable()) theta[m.joints[j].name] = th[static_cast<Eigen::Index>(j)];
  }
  nlohmann::json out = {
      {"hand", m.name},
      {"conventions",
       {{"units", kUnits},
        {"frame", "world W; X_WH from --pose (default identity); hand root frame H = " + m.links[0].name},
        {"jacobian", "3 x nq per point, world components, columns in 'coordinates' order, mimic joints "
                     "included"},
        {"actuator_point_incidence", "n_a x n_points: 1 if the actuator moves the point's link"},
        {"actuation_matrix", "n_groups x n_points, the A of GWS_U: points moved by the same set of "
                             "actuators form one group (actuation_groups lists each group's actuators); "
                             "a point no actuator moves has a zero column"}}},
      {"input", input},
      {"within_limits", kinematics::WithinLimits(m, q, 1e-12)},
      {"coordinates", ByJoint(m, q)},
      {"joint_positions", theta},
      {"links", links},
      {"fingertips", tips}};
  if (!contacts.empty()) {
    const Eigen::MatrixXd J = kinematics::HandJacobian(m, X, contacts);
    std::vector<int> contact_links;
    for (const auto& c : contacts) contact_links.push_back(c.link);
    for (size_t i = 0; i < contacts.size(); ++i) {
      points.push_back({{"link", m.links[static_cast<size_t>(contacts[i].link)].name},
                        {"finger", m.FingerName(contacts[i].link)},
                        {"p_L", Vec(contacts[i].p_L)},
                        {"p_W", Vec(X[static_cast<size_t>(contacts[i].link)] * contacts[i].p_L)},
                        {"jacobian", Rows(J.middleRows(3 * static_cast<Eigen::Index>(i), 3))}});
    }
    nlohmann::json names = nlohmann::json::array();
    for (const auto& act : m.actuators) names.push_back(act.name);
    out["actuators"] = names;
    const Eigen::MatrixXd incidence =
        kinematics::ActuatorContactIncidence(m, kinematics::ActuationSynergyMatrix(m), contact_links);
    const kinematics::ActuationGroups groups = kinematics::GroupContactsByInputs(incidence);
    out["actuator_point_incidence"] = Rows(incidence);
    out["actuation_matrix"] = Rows(groups.matrix);
    nlohmann::json group_names = nlohmann::json::array();
    for (const auto& inputs : groups.inputs) {
      nlohmann::json g = nlohmann::json::array();
      for (int a : inputs) g.push_back(m.actuators[static_cast<size_t>(a)].name);
      group_names.push_back(g);
    }
    out["actuation_groups"] = group_names;
  }
  out["points"] = points;
  return out;
}

std::string FkTable(const nlohmann::json& j) {
  std::ostringstream s;
  auto v3 = [](const nlohmann::json& a) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(5) << "[" << a[0].get<double>() << ", " << a[1].get<double>() << ", "
      << a[2].get<double>() << "]";
    return o.str();
  };
  s << "hand " << j["hand"].get<std::string>() << " (m)"
    << (j["within_limits"].get<bool>() ? "" : "  WARNING: q outside the joint limits") << "\n\n";
  s << std::left << std::setw(24) << "link" << "position\n";
  for (const auto& l : j["links"]) s << std::setw(24) << l["name"].get<std::string>() << v3(l["position"]) << "\n";
  s << "\nfingertips\n";
  for (const auto& t : j["fingertips"]) s << "  " << std::setw(12) << t["finger"].get<std::string>() << v3(t["position"]) << "\n";
  if (!j["points"].empty()) {
    s << "\npoints\n";
    for (const auto& p : j["points"]) {
      s << "  " << p["link"].get<std::string>() << " " << v3(p["p_L"]) << " -> " << v3(p["p_W"]) << "\n";
      for (const auto& row : p["jacobian"]) {
        s << "    ";
        for (const auto& v : row) s << std::setw(10) << Fixed(v, 5);
        s << "\n";
      }
    }
  }
  return s.str();
}

void Emit(const CommandContext& ctx, const std::string& out_path, const std::string& text) {
  if (out_path.empty()) {
    *ctx.out << text;
  } else {
    WriteFileAtomically(out_path, text);
  }
}

}  // namespace

void RegisterHandCommand(CLI::App& app, CommandAction* selected) {
  auto* hand = app.add_subcommand("hand", "Inspect hand models (URDF + actuation sidecar)");
  hand->require_subcommand(1);

  struct InfoArgs {
    std::string urdf, sidecar, out;
    std::vector<std::string> package_path;
    OutputFormat format = OutputFormat::kJson;
  };
  auto info_args = std::make_shared<InfoArgs>();
  auto* info = hand->add_subcommand("info", "Joints, limits, actuators, synergies, links and a validation report");
  info->add_option("urdf", info_args->urdf, "Hand URDF file")->required();
  info->add_option("--sidecar", info_args->sidecar, "Actuation sidecar (default: <stem>.actuation.yaml beside the URDF)");
  info->add_option("--out", info_args->out, "Write the output to this file (atomically) instead of stdout");
  AddPackagePathOption(*info, &info_args->package_path);
  AddFormatOption(*info, &info_args->format);
  info->callback([selected, info_args]() {
    *selected = [info_args](const CommandContext& ctx) -> int {
      const HandModel m = Load(info_args->urdf, info_args->sidecar, info_args->package_path);
      CheckHandMeshes(m);
      const nlohmann::json j = InfoJson(m);
      Emit(ctx, info_args->out, info_args->format == OutputFormat::kJson ? j.dump(2) + "\n" : InfoTable(j));
      return 0;
    };
  });

  RegisterHandInitCommand(*hand, selected);
  RegisterHandMjcfCommand(*hand, selected);

  auto fk_args = std::make_shared<FkArgs>();
  auto* fk = hand->add_subcommand("fk", "Link poses and fingertip positions at a posture; --points adds Jacobians");
  fk->add_option("urdf", fk_args->urdf, "Hand URDF file")->required();
  fk->add_option("--sidecar", fk_args->sidecar, "Actuation sidecar (default: beside the URDF)");
  fk->add_option("--q", fk_args->q, "Independent joint values q1,q2,... [rad | m], in 'hand info' coordinates order");
  fk->add_option("--synergy", fk_args->synergy, "Synergy activations z1,z2,...: q = q0 + S z");
  fk->add_option("--basis", fk_args->basis, "Synergy basis for --synergy (default: the first in the sidecar)");
  fk->add_option("--pose", fk_args->pose, "Wrist pose X_WH: x,y,z,roll,pitch,yaw or x,y,z,qw,qx,qy,qz (default identity)");
  fk->add_option("--points", fk_args->points, "LINK:x,y,z point in the link frame [m]; repeatable; prints position and 3 x nq Jacobian");
  fk->add_option("--out", fk_args->out, "Write the output to this file (atomically) instead of stdout");
  AddPackagePathOption(*fk, &fk_args->package_path);
  AddFormatOption(*fk, &fk_args->format);
  fk->callback([selected, fk_args]() {
    *selected = [fk_args](const CommandContext& ctx) -> int {
      const nlohmann::json j = FkJson(*fk_args);
      Emit(ctx, fk_args->out, fk_args->format == OutputFormat::kJson ? j.dump(2) + "\n" : FkTable(j));
      return 0;
    };
  });
}

}  // namespace graspq::app
