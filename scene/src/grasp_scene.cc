#include "graspq/scene/grasp_scene.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "graspq/common/error.h"
#include "graspq/scene/tessellate.h"

namespace graspq::scene {
namespace {

using nlohmann::json;

json Vec3Json(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

/// Rotation taking +z to the unit vector d.
Eigen::Matrix3d RotationZTo(const Eigen::Vector3d& d) {
  return Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), d.normalized()).toRotationMatrix();
}

Eigen::Isometry3d Pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

void ValidateContact(const ContactGlyph& c, const std::string& where) {
  GRASPQ_THROW_UNLESS(Finite(c.p_W), where, ": point is not finite");
  GRASPQ_THROW_UNLESS(Finite(c.n_W) && c.n_W.norm() > 1e-12, where, ": normal is zero or not finite");
  GRASPQ_THROW_UNLESS(std::isfinite(c.friction) && c.friction >= 0, where, ": friction must be >= 0, got ", c.friction);
  GRASPQ_THROW_UNLESS(std::isfinite(c.max_force) && c.max_force > 0, where,
                      ": max_force must be a finite number > 0, got ", c.max_force);
}

/// Builds nodes into one Scene, sharing link meshes and materials.
class Builder {
 public:
  explicit Builder(const SceneInput& in) : in_(in) {}

  Scene Build() {
    GRASPQ_THROW_UNLESS(!in_.grasps.empty(), "scene: no grasp to show");
    in_.style.Validate();
    length_ = in_.style.length_scale > 0 ? in_.style.length_scale
              : in_.object != nullptr    ? in_.object->torque_radius()
                                         : 0.05;
    double f_max = 0;
    for (std::size_t g = 0; g < in_.grasps.size(); ++g) {
      for (std::size_t i = 0; i < in_.grasps[g].contacts.size(); ++i) {
        const auto& c = in_.grasps[g].contacts[i];
        ValidateContact(c, "grasp " + std::to_string(g) + " contact " + std::to_string(i));
        f_max = std::max(f_max, c.max_force);
      }
    }
    cone_scale_ = in_.style.cone_scale > 0 ? in_.style.cone_scale : f_max > 0 ? 0.4 * length_ / f_max : 0.0;

    hand_material_ = s_.AddMaterial({"hand", kHandColour, 0.1, 0.6, false});
    pregrasp_material_ = s_.AddMaterial({"hand (pre-grasp)", {kHandColour[0], kHandColour[1], kHandColour[2], 0.25}, 0.0, 0.8, true});
    path_material_ = s_.AddMaterial({"approach path", {0.2, 0.2, 0.2, 1.0}, 0.0, 1.0, false});
    force_material_ = s_.AddMaterial({"weakest force", {0.85, 0.05, 0.05, 1.0}, 0.0, 0.5, false});
    moment_material_ = s_.AddMaterial({"weakest moment", {0.45, 0.05, 0.65, 1.0}, 0.0, 0.5, false});
    if (in_.object != nullptr) {
      Mesh m = FromTriangleMesh(in_.object->mesh());
      m.name = "object";
      m.material = s_.AddMaterial({"object", kObjectColour, 0.0, 0.55, false});
      object_mesh_ = s_.AddMesh(std::move(m));
    }
    const int table_material = in_.obstacles.empty() ? -1 : s_.AddMaterial({"table", kTableColour, 0.0, 0.9, false});
    for (const auto& ob : in_.obstacles) obstacle_meshes_.push_back(ObstacleMesh(ob, table_material));

    for (std::size_t g = 0; g < in_.grasps.size(); ++g) AddView(in_.grasps[g], static_cast<int>(g));
    s_.extras = {{"generator", "graspq scene"},
                 {"units", {{"length", "m"}, {"force", "N"}}},
                 {"frames",
                  "node poses in graspq's world W (z up) below the root 'graspq world (z-up)', which maps W to "
                  "glTF's +Y-up frame: (x, y, z)_W -> (x, z, -y)"},
                 {"cone_scale_m_per_N", cone_scale_},
                 {"length_scale_m", length_},
                 {"friction_cone",
                  "forces {|f_t| <= mu f_n, f_n <= f_max} drawn mirrored outside the object: apex at the contact, axis "
                  "along the outward normal, height f_max * cone_scale, base radius mu * f_max * cone_scale"},
                 {"normal", "inward contact normal n (into the object), drawn as a segment from p - 1.5 h n to p"},
                 {"weakest_wrench",
                  "unit weakest wrench direction (f, m / torque_radius) at the reference point: force part red, "
                  "moment part purple, arrows 0.8 * length_scale long"}};
    return std::move(s_);
  }

 private:
  int ObstacleMesh(const ObstacleGlyph& ob, int material) {
    Mesh m;
    if (ob.type == ObstacleGlyph::Type::kBox) {
      AppendTransformed(BoxMesh(ob.size), ob.X_WB, &m);
    } else {
      // A slab of side 12 length scales (at least 0.3 m), 5 mm thick, whose top face is the plane,
      // centred on the object's projection.
      const Eigen::Vector3d n = ob.normal_W.normalized();
      const Eigen::Vector3d c = in_.X_WO.translation();
      const Eigen::Vector3d on_plane = c - (n.dot(c) - ob.offset) * n;
      const double side = std::max(0.3, 12 * length_), thick = 0.005;
      AppendTransformed(BoxMesh({side, side, thick}), Pose(RotationZTo(n), on_plane - 0.5 * thick * n), &m);
    }
    m.name = ob.name;
    m.material = material;
    return s_.AddMesh(std::move(m));
  }

  int LinkMesh(int link, bool pregrasp) {
    const auto key = std::make_pair(link, pregrasp);
    auto it = link_meshes_.find(key);
    if (it != link_meshes_.end()) return it->second;
    Mesh m;
    for (const auto& shape : in_.hand->links[static_cast<std::size_t>(link)].collisions) {
      AppendTransformed(CollisionShapeMesh(shape), Eigen::Isometry3d::Identity(), &m);
    }
    int index = -1;
    if (!m.indices.empty()) {
      m.name = in_.hand->links[static_cast<std::size_t>(link)].name;
      m.material = pregrasp ? pregrasp_material_ : hand_material_;
      index = s_.AddMesh(std::move(m));
    }
    link_meshes_[key] = index;
    return index;
  }

  int HandNode(const kinematics::HandState& state, bool pregrasp, const std::string& where) {
    GRASPQ_THROW_UNLESS(in_.hand != nullptr, where, ": a hand posture but no hand model");
    kinematics::CheckJointVector(*in_.hand, state.q, where + ": q");
    const kinematics::LinkPoses X_WL = kinematics::ForwardKinematics(*in_.hand, state);
    Node hand{pregrasp ? "hand (pre-grasp)" : "hand", Eigen::Isometry3d::Identity(), -1, {}, {}};
    hand.extras = {{"graspq_kind", pregrasp ? "pregrasp_hand" : "hand"}, {"hand", in_.hand->name}};
    for (std::size_t l = 0; l < in_.hand->links.size(); ++l) {
      const auto& link = in_.hand->links[l];
      Node n{link.name, X_WL[l], LinkMesh(static_cast<int>(l), pregrasp), {}, {}};
      n.extras = {{"graspq_kind", pregrasp ? "pregrasp_link" : "link"},
                  {"link", link.name},
                  {"finger", in_.hand->FingerName(static_cast<int>(l))}};
      hand.children.push_back(s_.AddNode(std::move(n)));
    }
    return s_.AddNode(std::move(hand));
  }

  int FingerMaterial(const std::string& finger, double alpha) {
    const auto key = std::make_pair(finger, alpha);
    auto it = finger_materials_.find(key);
    if (it != finger_materials_.end()) return it->second;
    int k = -1;
    if (!finger.empty()) {
      auto f = std::find(fingers_.begin(), fingers_.end(), finger);
      if (f == fingers_.end()) f = fingers_.insert(fingers_.end(), finger);
      k = static_cast<int>(f - fingers_.begin());
    }
    Eigen::Vector4d c = FingerColour(k);
    c[3] = alpha;
    const std::string label = finger.empty() ? "no finger" : finger;
    const int m = s_.AddMaterial({(alpha < 1 ? "cone " : "contact ") + label, c, 0.0, 0.5, alpha < 1});
    finger_materials_[key] = m;
    return m;
  }

  int ContactSphere(const std::string& finger) {
    auto it = sphere_meshes_.find(finger);
    if (it != sphere_meshes_.end()) return it->second;
    Mesh m = SphereMesh(0.06 * length_, 16);
    m.name = "contact " + finger;
    m.material = FingerMaterial(finger, 1.0);
    return sphere_meshes_[finger] = s_.AddMesh(std::move(m));
  }

  int Arrow(const Eigen::Vector3d& from, const Eigen::Vector3d& dir, double length, int material,
            const std::string& name, const json& extras) {
    Mesh m;
    const double head = 0.25 * length, r = 0.02 * length_;
    Eigen::Isometry3d shaft = Pose(Eigen::Matrix3d::Identity(), {0, 0, (length - head) / 2});
    AppendTransformed(CylinderMesh(r, length - head, 12), shaft, &m);
    // Cone head: apex at the tip, pointing along +z.
    Eigen::Isometry3d tip = Pose(Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitX()).toRotationMatrix(),
                                 {0, 0, length});
    AppendTransformed(ConeMesh(2.5 * r, head, 12), tip, &m);
    m.name = name;
    m.material = material;
    Node n{name, Pose(RotationZTo(dir), from), s_.AddMesh(std::move(m)), {}, extras};
    return s_.AddNode(std::move(n));
  }

  void AddView(const GraspGlyphs& g, int index) {
    View v;
    v.name = g.name;
    v.extras = g.extras;
    v.extras["grasp_index"] = index;
    v.extras["label"] = g.name;  // glTF loaders may rewrite scene names (three.js: spaces to '_')
    const std::string where = "grasp " + std::to_string(index);
    if (object_mesh_ >= 0) {
      Node n{in_.object_label.empty() ? "object" : in_.object_label, in_.X_WO, object_mesh_, {}, {}};
      n.extras = {{"graspq_kind", "object"}, {"name", in_.object->name()}, {"triangles", in_.object->triangle_count()}};
      v.roots.push_back(s_.AddNode(std::move(n)));
    }
    for (std::size_t o = 0; o < in_.obstacles.size(); ++o) {
      Node n{in_.obstacles[o].name, Eigen::Isometry3d::Identity(), obstacle_meshes_[o], {}, {}};
      n.extras = {{"graspq_kind", "obstacle"}, {"name", in_.obstacles[o].name}};
      v.roots.push_back(s_.AddNode(std::move(n)));
    }
    if (g.state) v.roots.push_back(HandNode(*g.state, false, where));
    if (g.pregrasp) v.roots.push_back(HandNode(*g.pregrasp, true, where + " pre-grasp"));
    if (g.approach_path_W.size() >= 2) {
      Mesh m = PolylineMesh(g.approach_path_W);
      m.name = "approach path";
      m.material = path_material_;
      Node n{"approach path", Eigen::Isometry3d::Identity(), s_.AddMesh(std::move(m)), {}, {}};
      n.extras = {{"graspq_kind", "approach_path"}, {"waypoints", g.approach_path_W.size()}};
      v.roots.push_back(s_.AddNode(std::move(n)));
    }
    Node contacts{"contacts", Eigen::Isometry3d::Identity(), -1, {}, {{"graspq_kind", "contacts"}}};
    for (std::size_t i = 0; i < g.contacts.size(); ++i) {
      const ContactGlyph& c = g.contacts[i];
      const Eigen::Vector3d n = c.n_W.normalized();
      const json numbers = {{"index", i},          {"point", Vec3Json(c.p_W)},   {"normal", Vec3Json(n)},
                            {"friction", c.friction}, {"max_force_N", c.max_force}, {"link", c.link},
                            {"finger", c.finger},  {"actuator", c.actuator}};
      const std::string label = "contact " + std::to_string(i);
      json e = numbers;
      e["graspq_kind"] = "contact";
      contacts.children.push_back(
          s_.AddNode({label, Pose(Eigen::Matrix3d::Identity(), c.p_W), ContactSphere(c.finger), {}, e}));
      const double h = c.max_force * cone_scale_;
      if (h > 0) {
        Mesh cone = ConeMesh(c.friction * h, h);
        cone.name = "cone " + std::to_string(i);
        cone.material = FingerMaterial(c.finger, 0.35);
        e["graspq_kind"] = "cone";
        e["height_m"] = h;
        e["radius_m"] = c.friction * h;
        contacts.children.push_back(
            s_.AddNode({"cone " + std::to_string(i), Pose(RotationZTo(-n), c.p_W), s_.AddMesh(std::move(cone)), {}, e}));
      }
      Mesh line = PolylineMesh({c.p_W - 1.5 * std::max(h, 0.2 * length_) * n, c.p_W});
      line.name = "normal " + std::to_string(i);
      line.material = FingerMaterial(c.finger, 1.0);
      e["graspq_kind"] = "normal";
      contacts.children.push_back(
          s_.AddNode({"normal " + std::to_string(i), Eigen::Isometry3d::Identity(), s_.AddMesh(std::move(line)), {}, e}));
    }
    v.roots.push_back(s_.AddNode(std::move(contacts)));
    if (g.weakest_direction) {
      const Eigen::Matrix<double, 6, 1>& w = *g.weakest_direction;
      GRASPQ_THROW_UNLESS(w.allFinite(), where, ": weakest_direction is not finite");
      const Eigen::Vector3d f = w.head<3>(), m = w.tail<3>();
      const double len = 0.8 * length_;
      if (f.norm() > 1e-9) {
        v.roots.push_back(Arrow(g.p_W_reference, f, len, force_material_, "weakest force",
                                {{"graspq_kind", "weakest_force"}, {"direction", Vec3Json(f.normalized())},
                                 {"magnitude", f.norm()}, {"reference_point", Vec3Json(g.p_W_reference)}}));
      }
      if (m.norm() > 1e-9) {
        v.roots.push_back(Arrow(g.p_W_reference, m, len, moment_material_, "weakest moment",
                                {{"graspq_kind", "weakest_moment"}, {"direction", Vec3Json(m.normalized())},
                                 {"magnitude", m.norm()}, {"reference_point", Vec3Json(g.p_W_reference)}}));
      }
    }
    s_.views.push_back(std::move(v));
  }

  const SceneInput& in_;
  Scene s_;
  double length_ = 0.05, cone_scale_ = 0.0;
  int hand_material_ = -1, pregrasp_material_ = -1, path_material_ = -1, force_material_ = -1, moment_material_ = -1;
  int object_mesh_ = -1;
  std::vector<int> obstacle_meshes_;
  std::map<std::pair<int, bool>, int> link_meshes_;
  std::map<std::pair<std::string, double>, int> finger_materials_;
  std::map<std::string, int> sphere_meshes_;
  std::vector<std::string> fingers_;
};

}  // namespace

void SceneStyle::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(cone_scale) && cone_scale >= 0, "scene: cone_scale must be >= 0, got ", cone_scale);
  GRASPQ_THROW_UNLESS(std::isfinite(length_scale) && length_scale >= 0, "scene: length_scale must be >= 0, got ",
                      length_scale);
}

Eigen::Vector4d FingerColour(int k) {
  static const Eigen::Vector4d kPalette[] = {
      {0.10, 0.70, 0.25, 1}, {0.85, 0.15, 0.65, 1}, {0.95, 0.85, 0.05, 1}, {0.05, 0.80, 0.80, 1},
      {0.90, 0.15, 0.15, 1}, {0.50, 0.30, 0.90, 1}, {0.55, 0.35, 0.15, 1}, {0.60, 0.90, 0.20, 1}};
  if (k < 0) return {0.5, 0.5, 0.5, 1};
  return kPalette[k % 8];
}

Scene BuildGraspScene(const SceneInput& input) { return Builder(input).Build(); }

}  // namespace graspq::scene
