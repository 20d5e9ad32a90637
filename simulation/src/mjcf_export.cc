// MJCF text of a HandModel: the mapping is documented in mjcf_export.h and docs/simulation.md.
#include "graspq/simulation/mjcf_export.h"

#include <cmath>
#include <locale>
#include <map>
#include <set>
#include <sstream>
#include <utility>

#include "graspq/common/error.h"
#include "mjcf_mesh.h"

namespace graspq::simulation {
namespace {

using kinematics::CollisionShape;
using kinematics::HandModel;
using kinematics::Joint;
using kinematics::JointType;
using kinematics::ShapeType;

// 17 significant digits: reads back to the same double (MuJoCo parses with strtod).
std::string Num(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << v;
  return s.str();
}

std::string Vec(const Eigen::Vector3d& v) {
  return Num(v.x()) + " " + Num(v.y()) + " " + Num(v.z());
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// pos="..." quat="w x y z" of a pose.
std::string PoseAttributes(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return "pos=\"" + Vec(X.translation()) + "\" quat=\"" + Num(q.w()) + " " + Num(q.x()) + " " +
         Num(q.y()) + " " + Num(q.z()) + "\"";
}

// Lines of the document with the element each one comes from.
class Writer {
 public:
  void Line(int depth, const std::string& text, const std::string& origin = "") {
    xml_ += std::string(static_cast<size_t>(2 * depth), ' ') + text + "\n";
    origins_.push_back(origin);
  }
  MjcfDocument Finish(const std::string& hand_name) {
    MjcfDocument doc;
    doc.hand_name = hand_name;
    doc.xml = std::move(xml_);
    doc.origins = std::move(origins_);
    return doc;
  }

 private:
  std::string xml_;
  std::vector<std::string> origins_;
};

class Exporter {
 public:
  Exporter(const HandModel& hand, const MjcfOptions& options) : hand_(hand), options_(options) {
    urdf_ = " (" + hand.urdf_path + ")";
    sidecar_ = " (" +
               (hand.sidecar_path.empty() ? std::string("default actuators") : hand.sidecar_path) +
               ")";
  }

  MjcfDocument Run() {
    w_.Line(0, "<mujoco model=\"" + Escape(hand_.name) + "\">",
            "hand '" + hand_.name + "'" + urdf_);
    w_.Line(1,
            "<compiler angle=\"radian\" inertiafromgeom=\"auto\" fusestatic=\"false\" "
            "discardvisual=\"false\"/>");
    const MjcfSolver& so = options_.solver;
    w_.Line(1, "<option timestep=\"" + Num(options_.timestep) + "\" gravity=\"" +
                   Vec(options_.gravity) + "\" integrator=\"" + so.integrator + "\" cone=\"" +
                   so.cone + "\" solver=\"" + so.solver + "\" iterations=\"" +
                   std::to_string(so.iterations) + "\" tolerance=\"" + Num(so.tolerance) + "\"" +
                   (so.multiccd ? ">" : "/>"),
            "solver options (MjcfOptions::solver)");
    if (so.multiccd) {
      w_.Line(2, "<flag multiccd=\"enable\"/>", "multi-point convex collisions (MjcfOptions::solver)");
      w_.Line(1, "</option>");
    }
    if (so.njmax > 0 || so.nconmax > 0) {
      w_.Line(1,
              "<size" + (so.njmax > 0 ? " njmax=\"" + std::to_string(so.njmax) + "\"" : "") +
                  (so.nconmax > 0 ? " nconmax=\"" + std::to_string(so.nconmax) + "\"" : "") + "/>",
              "buffer sizes (MjcfOptions::solver)");
    }
    const MjcfContact& c = options_.contact;
    w_.Line(1, "<default>");
    w_.Line(2,
            "<geom density=\"" + Num(options_.density) + "\" friction=\"" + Num(c.friction) + " " +
                Num(c.torsional_friction) + " " + Num(c.rolling_friction) + "\" condim=\"" +
                std::to_string(c.condim) + "\" solref=\"" + Num(c.solref[0]) + " " + Num(c.solref[1]) +
                "\" solimp=\"" + Vec(c.solimp) + "\"/>",
            "contact parameters (MjcfOptions::contact)");
    w_.Line(2, "<equality solref=\"" + Num(c.solref[0]) + " " + Num(c.solref[1]) + "\" solimp=\"" +
                   Vec(c.solimp) + "\"/>",
            "equality softness (MjcfOptions::contact)");
    w_.Line(2, "<joint damping=\"" + Num(options_.joint_damping) + "\" armature=\"" +
                   Num(options_.joint_armature) + "\"/>");
    w_.Line(1, "</default>");
    Assets();
    w_.Line(1, "<worldbody>");
    Body(0, 2);
    for (const MjcfElement& e : options_.extra_bodies) w_.Line(2 + e.depth, e.text, e.origin);
    w_.Line(1, "</worldbody>");
    Excludes();
    Equalities();
    Actuation();
    w_.Line(0, "</mujoco>");
    return w_.Finish(hand_.name);
  }

 private:
  static std::string MeshKey(const CollisionShape& s) {
    return s.mesh_file + "|" + Vec(s.mesh_scale);
  }

  void Assets() {
    bool open = false;
    for (const kinematics::Link& link : hand_.links) {
      for (const CollisionShape& s : link.collisions) {
        if (s.type != ShapeType::kMesh || mesh_names_.count(MeshKey(s))) continue;
        const internal::InlineMesh mesh = internal::ReadInlineMesh(s);
        const std::string name = "mesh_" + std::to_string(mesh_names_.size());
        mesh_names_[MeshKey(s)] = name;
        std::string vertex, face;
        for (const Eigen::Vector3d& v : mesh.vertices)
          vertex += (vertex.empty() ? "" : " ") + Vec(v);
        for (const auto& f : mesh.faces) {
          face += (face.empty() ? "" : " ") + std::to_string(f[0]) + " " + std::to_string(f[1]) +
                  " " + std::to_string(f[2]);
        }
        if (!open) w_.Line(1, "<asset>");
        open = true;
        w_.Line(2, "<mesh name=\"" + name + "\" vertex=\"" + vertex + "\" face=\"" + face + "\"/>",
                "mesh '" + s.mesh_uri + "' (" + s.mesh_file + ", scale " + Vec(s.mesh_scale) +
                    ") of " + s.source);
      }
    }
    for (const MjcfElement& e : options_.extra_assets) {
      if (!open) w_.Line(1, "<asset>");
      open = true;
      w_.Line(2 + e.depth, e.text, e.origin);
    }
    if (open) w_.Line(1, "</asset>");
  }

  void Geom(const std::string& link_name, size_t k, const CollisionShape& s, int depth) {
    std::string g = "<geom name=\"" + Escape(link_name + ":collision:" + std::to_string(k)) + "\" ";
    switch (s.type) {
      case ShapeType::kBox:
        g += "type=\"box\" size=\"" + Vec(s.box_size / 2.0) + "\"";
        break;
      case ShapeType::kCylinder:
        g += "type=\"cylinder\" size=\"" + Num(s.radius) + " " + Num(s.length / 2.0) + "\"";
        break;
      case ShapeType::kSphere:
        g += "type=\"sphere\" size=\"" + Num(s.radius) + "\"";
        break;
      case ShapeType::kMesh:
        g += "type=\"mesh\" mesh=\"" + mesh_names_.at(MeshKey(s)) + "\"";
        break;
    }
    w_.Line(depth, g + " " + PoseAttributes(s.X_LG) + "/>",
            "link '" + link_name + "' <collision> " + kinematics::ShapeTypeName(s.type) + " (" +
                s.source + ")");
  }

  void JointElement(const Joint& j, int depth) {
    std::string e = "<joint name=\"" + Escape(j.name) + "\" type=\"" +
                    (j.type == JointType::kPrismatic ? "slide" : "hinge") +
                    "\" pos=\"0 0 0\" axis=\"" + Vec(j.axis_J) + "\" ref=\"0\"";
    if (j.type == JointType::kContinuous) {
      e += " limited=\"false\"";
    } else {
      e += " limited=\"true\" range=\"" + Num(j.lower) + " " + Num(j.upper) + "\"";
    }
    if (options_.joint_damping_q.size() > 0) {
      const double d = options_.joint_damping_q[j.q_index];
      e += " damping=\"" + Num(j.is_mimic() ? j.multiplier * j.multiplier * d : d) + "\"";
    }
    if (options_.joint_armature_q.size() > 0) {
      const double a = options_.joint_armature_q[j.q_index];
      e += " armature=\"" + Num(j.is_mimic() ? j.multiplier * j.multiplier * a : a) + "\"";
    }
    w_.Line(depth, e + "/>",
            "joint '" + j.name + "' (" + kinematics::JointTypeName(j.type) + ")" + urdf_);
  }

  void Body(int l, int depth) {
    const kinematics::Link& link = hand_.links[static_cast<size_t>(l)];
    const Eigen::Isometry3d X =
        l == 0 ? options_.X_WH : hand_.joints[static_cast<size_t>(link.parent_joint)].X_PJ;
    w_.Line(depth, "<body name=\"" + Escape(link.name) + "\" " + PoseAttributes(X) + ">",
            "link '" + link.name + "'" + urdf_);
    if (l != 0) {
      const Joint& j = hand_.joints[static_cast<size_t>(link.parent_joint)];
      if (j.movable()) JointElement(j, depth + 1);
    }
    if (link.collisions.empty()) {
      const std::string I = Num(options_.massless_link_inertia);
      w_.Line(depth + 1,
              "<inertial pos=\"0 0 0\" mass=\"" + Num(options_.massless_link_mass) +
                  "\" diaginertia=\"" + I + " " + I + " " + I + "\"/>",
              "link '" + link.name + "' (no collision geometry: MjcfOptions::massless_link_mass)");
    }
    for (size_t k = 0; k < link.collisions.size(); ++k)
      Geom(link.name, k, link.collisions[k], depth + 1);
    for (int cj : link.child_joints)
      Body(hand_.joints[static_cast<size_t>(cj)].child_link, depth + 1);
    w_.Line(depth, "</body>");
  }

  void Excludes() {
    const std::set<std::pair<int, int>> pairs(hand_.self_collision_pairs.begin(),
                                              hand_.self_collision_pairs.end());
    const int nl = static_cast<int>(hand_.links.size());
    bool open = false;
    for (int a = 0; a < nl; ++a) {
      if (hand_.links[static_cast<size_t>(a)].collisions.empty()) continue;
      for (int b = a + 1; b < nl; ++b) {
        if (hand_.links[static_cast<size_t>(b)].collisions.empty() || pairs.count({a, b})) continue;
        if (!open) w_.Line(1, "<contact>");
        open = true;
        const std::string& na = hand_.links[static_cast<size_t>(a)].name;
        const std::string& nb = hand_.links[static_cast<size_t>(b)].name;
        w_.Line(2, "<exclude body1=\"" + Escape(na) + "\" body2=\"" + Escape(nb) + "\"/>",
                "links '" + na + "' and '" + nb + "' (not a self-collision pair of the hand)");
      }
    }
    if (open) w_.Line(1, "</contact>");
  }

  // θ_joint1 = a0 + a1·θ_joint2.
  void Coupling(const std::string& name, const std::string& joint1, const std::string& joint2,
                double a0, double a1, const std::string& origin) {
    if (!equality_open_) w_.Line(1, "<equality>");
    equality_open_ = true;
    w_.Line(2,
            "<joint name=\"" + Escape(name) + "\" joint1=\"" + Escape(joint1) + "\" joint2=\"" +
                Escape(joint2) + "\" polycoef=\"" + Num(a0) + " " + Num(a1) + " 0 0 0\"/>",
            origin);
  }

  void Equalities() {
    for (const Joint& j : hand_.joints) {
      if (!j.is_mimic()) continue;
      const std::string& master = hand_.QName(j.q_index);
      Coupling("mimic:" + j.name, j.name, master, j.offset, j.multiplier,
               "mimic joint '" + j.name + "' = " + Num(j.multiplier) + " * '" + master + "' + " +
                   Num(j.offset) + urdf_);
    }
    Eigen::VectorXd ref =
        options_.linkage_reference.size() == 0 ? hand_.open_posture : options_.linkage_reference;
    for (const kinematics::Actuator& a : hand_.actuators) {
      if (a.adaptive) continue;
      int lead = -1;
      for (int k = 0; k < hand_.nq(); ++k) {
        if (a.ratios[k] == 0.0) continue;
        if (lead < 0) {
          lead = k;
          continue;
        }
        const double c = a.ratios[k] / a.ratios[lead];
        Coupling("linkage:" + a.name + ":" + hand_.QName(k), hand_.QName(k), hand_.QName(lead),
                 ref[k] - c * ref[lead], c,
                 "rigid linkage of actuator '" + a.name + "': joint '" + hand_.QName(k) + "'" +
                     sidecar_);
      }
    }
    if (equality_open_) w_.Line(1, "</equality>");
  }

  static std::string Limits(double effort) {
    if (!std::isfinite(effort)) return " ctrllimited=\"false\" forcelimited=\"false\"";
    const std::string r = Num(-effort) + " " + Num(effort);
    return " ctrllimited=\"true\" ctrlrange=\"" + r + "\" forcelimited=\"true\" forcerange=\"" + r +
           "\"";
  }

  void Actuation() {
    std::vector<bool> driven(static_cast<size_t>(hand_.nq()), false);
    bool any_tendon = false;
    for (const kinematics::Actuator& a : hand_.actuators) {
      const double scale = a.adaptive ? 1.0 : 1.0 / a.ratios.squaredNorm();
      if (a.ratios.squaredNorm() == 0.0) continue;
      if (!any_tendon) w_.Line(1, "<tendon>");
      any_tendon = true;
      w_.Line(2, "<fixed name=\"" + Escape(a.name) + "\">",
              "tendon of actuator '" + a.name + "'" + sidecar_);
      for (int k = 0; k < hand_.nq(); ++k) {
        if (a.ratios[k] == 0.0) continue;
        driven[static_cast<size_t>(k)] = true;
        w_.Line(3,
                "<joint joint=\"" + Escape(hand_.QName(k)) + "\" coef=\"" +
                    Num(scale * a.ratios[k]) + "\"/>",
                "actuator '" + a.name + "' ratio of joint '" + hand_.QName(k) + "'" + sidecar_);
      }
      w_.Line(2, "</fixed>");
    }
    if (any_tendon) w_.Line(1, "</tendon>");
    bool open = false;
    auto open_section = [&]() {
      if (!open) w_.Line(1, "<actuator>");
      open = true;
    };
    for (const kinematics::Actuator& a : hand_.actuators) {
      if (a.ratios.squaredNorm() == 0.0) continue;
      open_section();
      w_.Line(2,
              "<motor name=\"" + Escape(a.name) + "\" tendon=\"" + Escape(a.name) +
                  "\" gear=\"1\"" + Limits(a.effort) + "/>",
              "actuator '" + a.name + "'" + sidecar_);
    }
    for (int k = 0; k < hand_.nq(); ++k) {
      if (driven[static_cast<size_t>(k)]) continue;
      const Joint& j = hand_.joints[static_cast<size_t>(hand_.q_joints[static_cast<size_t>(k)])];
      open_section();
      w_.Line(2,
              "<motor name=\"" + Escape("joint:" + j.name) + "\" joint=\"" + Escape(j.name) +
                  "\" gear=\"1\"" + Limits(j.effort) + "/>",
              "joint '" + j.name + "' (driven by no actuator: its URDF effort)" + urdf_);
    }
    if (open) w_.Line(1, "</actuator>");
  }

  const HandModel& hand_;
  const MjcfOptions& options_;
  std::string urdf_, sidecar_;
  Writer w_;
  std::map<std::string, std::string> mesh_names_;
  bool equality_open_ = false;
};

}  // namespace

void MjcfOptions::Validate() const {
  auto positive = [](double v, const char* field) {
    GRASPQ_THROW_UNLESS(std::isfinite(v) && v > 0.0, "MjcfOptions.", field,
                        ": must be positive and finite, got ", v);
  };
  auto non_negative = [](double v, const char* field) {
    GRASPQ_THROW_UNLESS(std::isfinite(v) && v >= 0.0, "MjcfOptions.", field,
                        ": must be >= 0 and finite, got ", v);
  };
  positive(density, "density");
  positive(massless_link_mass, "massless_link_mass");
  positive(massless_link_inertia, "massless_link_inertia");
  positive(timestep, "timestep");
  non_negative(joint_damping, "joint_damping");
  non_negative(joint_armature, "joint_armature");
  GRASPQ_THROW_UNLESS(gravity.allFinite(),
                      "MjcfOptions.gravity: not finite: ", gravity.transpose());
  GRASPQ_THROW_UNLESS(X_WH.matrix().allFinite(), "MjcfOptions.X_WH: not finite");
  GRASPQ_THROW_UNLESS(linkage_reference.allFinite(), "MjcfOptions.linkage_reference: not finite");
  GRASPQ_THROW_UNLESS(joint_damping_q.allFinite() && (joint_damping_q.array() >= 0.0).all(),
                      "MjcfOptions.joint_damping_q: must be >= 0 and finite");
  GRASPQ_THROW_UNLESS(joint_armature_q.allFinite() && (joint_armature_q.array() >= 0.0).all(),
                      "MjcfOptions.joint_armature_q: must be >= 0 and finite");
  GRASPQ_THROW_UNLESS(contact.solref.allFinite() && contact.solref[0] > 0 && contact.solref[1] > 0,
                      "MjcfOptions.contact.solref: must be positive, got ", contact.solref.transpose());
  GRASPQ_THROW_UNLESS(contact.solimp.allFinite() && contact.solimp[0] > 0 && contact.solimp[0] <= contact.solimp[1] &&
                          contact.solimp[1] < 1 && contact.solimp[2] > 0,
                      "MjcfOptions.contact.solimp: need 0 < d_min <= d_max < 1 and width > 0, got ",
                      contact.solimp.transpose());
  non_negative(contact.friction, "contact.friction");
  non_negative(contact.torsional_friction, "contact.torsional_friction");
  non_negative(contact.rolling_friction, "contact.rolling_friction");
  GRASPQ_THROW_UNLESS(contact.condim == 1 || contact.condim == 3 || contact.condim == 4 ||
                          contact.condim == 6,
                      "MjcfOptions.contact.condim: expected 1, 3, 4 or 6, got ", contact.condim);
  auto one_of = [](const std::string& v, const std::vector<std::string>& allowed, const char* field) {
    bool ok = false;
    for (const std::string& a : allowed) ok = ok || v == a;
    GRASPQ_THROW_UNLESS(ok, "MjcfOptions.solver.", field, ": unknown value '", v, "'");
  };
  one_of(solver.integrator, {"Euler", "RK4", "implicit"}, "integrator");
  one_of(solver.cone, {"pyramidal", "elliptic"}, "cone");
  one_of(solver.solver, {"PGS", "CG", "Newton"}, "solver");
  GRASPQ_THROW_UNLESS(solver.iterations > 0, "MjcfOptions.solver.iterations: must be > 0, got ",
                      solver.iterations);
  non_negative(solver.tolerance, "solver.tolerance");
  GRASPQ_THROW_UNLESS(solver.njmax >= 0 && solver.nconmax >= 0,
                      "MjcfOptions.solver: njmax and nconmax must be >= 0");
}

std::string MjcfDocument::OriginOfLine(int line) const {
  if (line < 1 || line > static_cast<int>(origins.size())) return "";
  return origins[static_cast<size_t>(line - 1)];
}

MjcfDocument ExportMjcf(const kinematics::HandModel& hand, const MjcfOptions& options) {
  options.Validate();
  GRASPQ_THROW_UNLESS(
      options.linkage_reference.size() == 0 || options.linkage_reference.size() == hand.nq(),
      "MjcfOptions.linkage_reference: expected ", hand.nq(), " values (hand '", hand.name,
      "'), got ", options.linkage_reference.size());
  GRASPQ_THROW_UNLESS(
      options.joint_damping_q.size() == 0 || options.joint_damping_q.size() == hand.nq(),
      "MjcfOptions.joint_damping_q: expected ", hand.nq(), " values (hand '", hand.name, "'), got ",
      options.joint_damping_q.size());
  GRASPQ_THROW_UNLESS(
      options.joint_armature_q.size() == 0 || options.joint_armature_q.size() == hand.nq(),
      "MjcfOptions.joint_armature_q: expected ", hand.nq(), " values (hand '", hand.name, "'), got ",
      options.joint_armature_q.size());
  return Exporter(hand, options).Run();
}

}  // namespace graspq::simulation
