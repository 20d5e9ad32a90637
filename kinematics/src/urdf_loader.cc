// LoadHand: URDF (urdfdom, with a TinyXML pre-scan for document order and precise error messages) +
// the actuation sidecar (yaml-cpp; JSON is read as YAML). Schema: docs/formats/actuation.md.
#include "graspq/kinematics/urdf_loader.h"

#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <locale>
#include <map>
#include <set>
#include <sstream>

#include "graspq/common/error.h"
#include "graspq/kinematics/resource_uri.h"
#include "sidecar.h"

namespace graspq::kinematics {
namespace {

namespace fs = std::filesystem;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string ReadText(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  GRASPQ_THROW_UNLESS(in.good(), path, ": cannot read ", what, " file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// ---------------------------------------------------------------------------------------------------
// TinyXML pre-scan: document order and the checks urdfdom would only print to the console.

struct XmlScan {
  std::string robot_name;
  std::vector<std::string> joint_order;  // document order
  std::map<std::string, int> joint_row, link_row;
  // Per link, the line of each <collision> / <visual> element in document order (urdfdom keeps that order).
  std::map<std::string, std::vector<int>> collision_rows, visual_rows;
};

bool ParseNumbers(const char* text, int expected, double* out) {
  if (text == nullptr) return false;
  std::istringstream in{std::string(text)};
  in.imbue(std::locale::classic());
  for (int i = 0; i < expected; ++i) {
    if (!(in >> out[i]) || !std::isfinite(out[i])) return false;
  }
  std::string rest;
  return !(in >> rest);
}

// Checks the <geometry> of a <collision> or <visual> element (urdfdom would only print to the console).
void ScanGeometry(const std::string& at, const std::string& link, const char* element, const TiXmlElement* c) {
  const TiXmlElement* g = c->FirstChildElement("geometry");
  GRASPQ_THROW_UNLESS(g && g->FirstChildElement(), at, "link '", link, "': <", element,
                      "> without a <geometry> shape");
  const TiXmlElement* shape = g->FirstChildElement();
  const std::string kind = shape->Value();
  const std::string here = at + "link '" + link + "' <" + element + ">: ";
  double v[3];
  if (kind == "box") {
    GRASPQ_THROW_UNLESS(ParseNumbers(shape->Attribute("size"), 3, v), here, "<box size> must be 3 finite numbers");
  } else if (kind == "sphere" || kind == "cylinder") {
    GRASPQ_THROW_UNLESS(ParseNumbers(shape->Attribute("radius"), 1, v), here, "<", kind,
                        " radius> must be a finite number");
    if (kind == "cylinder") {
      GRASPQ_THROW_UNLESS(ParseNumbers(shape->Attribute("length"), 1, v), here,
                          "<cylinder length> must be a finite number");
    }
  } else if (kind == "mesh") {
    GRASPQ_THROW_UNLESS(shape->Attribute("filename"), here, "<mesh> without filename");
    if (const char* scale = shape->Attribute("scale")) {
      GRASPQ_THROW_UNLESS(ParseNumbers(scale, 3, v) && v[0] != 0 && v[1] != 0 && v[2] != 0, here, "<mesh filename='",
                          shape->Attribute("filename"), "' scale='", scale,
                          "'>: scale must be 3 finite non-zero numbers");
    }
  } else {
    GRASPQ_THROW_UNLESS(false, here, "unsupported geometry <", kind, ">");
  }
}

XmlScan ScanUrdf(const std::string& path, const std::string& text) {
  TiXmlDocument doc;
  doc.Parse(text.c_str());
  GRASPQ_THROW_UNLESS(!doc.Error(), path, ":", doc.ErrorRow(), ":", doc.ErrorCol(),
                      ": malformed XML: ", doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  GRASPQ_THROW_UNLESS(robot != nullptr && std::string(robot->Value()) == "robot", path,
                      ": not a URDF file: the root element must be <robot>");
  XmlScan scan;
  const char* robot_name = robot->Attribute("name");
  scan.robot_name = robot_name ? robot_name : "";
  auto where = [&](const TiXmlElement* e) { return path + ":" + std::to_string(e->Row()) + ": "; };
  for (const TiXmlElement* e = robot->FirstChildElement("link"); e; e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    GRASPQ_THROW_UNLESS(name && *name, where(e), "<link> without a name");
    GRASPQ_THROW_UNLESS(!scan.link_row.count(name), where(e), "duplicate link '", name, "'");
    scan.link_row[name] = e->Row();
    for (const char* element : {"collision", "visual"}) {
      std::vector<int>& rows = element[0] == 'c' ? scan.collision_rows[name] : scan.visual_rows[name];
      for (const TiXmlElement* c = e->FirstChildElement(element); c; c = c->NextSiblingElement(element)) {
        rows.push_back(c->Row());
        ScanGeometry(where(c), name, element, c);
      }
    }
  }
  std::map<std::string, std::string> child_of;  // child link -> joint
  std::map<std::string, std::string> mimic_of;
  std::map<std::string, std::string> type_of;
  for (const TiXmlElement* e = robot->FirstChildElement("joint"); e;
       e = e->NextSiblingElement("joint")) {
    const char* name_c = e->Attribute("name");
    GRASPQ_THROW_UNLESS(name_c && *name_c, where(e), "<joint> without a name");
    const std::string name = name_c;
    GRASPQ_THROW_UNLESS(!scan.joint_row.count(name), where(e), "duplicate joint '", name, "'");
    scan.joint_row[name] = e->Row();
    scan.joint_order.push_back(name);
    const char* type_c = e->Attribute("type");
    const std::string type = type_c ? type_c : "";
    GRASPQ_THROW_UNLESS(type != "floating" && type != "planar", where(e), "joint '", name, "': type '",
                        type, "' is not supported in a hand (use revolute, continuous, prismatic, fixed)");
    GRASPQ_THROW_UNLESS(type == "revolute" || type == "continuous" || type == "prismatic" ||
                            type == "fixed",
                        where(e), "joint '", name, "': unknown type '", type, "'");
    type_of[name] = type;
    const TiXmlElement* parent = e->FirstChildElement("parent");
    const TiXmlElement* child = e->FirstChildElement("child");
    GRASPQ_THROW_UNLESS(parent && parent->Attribute("link"), where(e), "joint '", name,
                        "': missing <parent link=...>");
    GRASPQ_THROW_UNLESS(child && child->Attribute("link"), where(e), "joint '", name,
                        "': missing <child link=...>");
    const std::string p = parent->Attribute("link"), c = child->Attribute("link");
    GRASPQ_THROW_UNLESS(scan.link_row.count(p), where(parent), "joint '", name, "': unknown parent link '",
                        p, "'");
    GRASPQ_THROW_UNLESS(scan.link_row.count(c), where(child), "joint '", name, "': unknown child link '",
                        c, "'");
    GRASPQ_THROW_UNLESS(p != c, where(e), "joint '", name, "': parent and child are both '", p, "'");
    GRASPQ_THROW_UNLESS(!child_of.count(c), where(child), "link '", c,
                        "' is the child of two joints: '", child_of[c], "' and '", name, "'");
    child_of[c] = name;
    double v[3];
    if (const TiXmlElement* o = e->FirstChildElement("origin")) {
      if (o->Attribute("xyz")) {
        GRASPQ_THROW_UNLESS(ParseNumbers(o->Attribute("xyz"), 3, v), where(o), "joint '", name,
                            "': <origin xyz> must be 3 finite numbers, got '", o->Attribute("xyz"), "'");
      }
      if (o->Attribute("rpy")) {
        GRASPQ_THROW_UNLESS(ParseNumbers(o->Attribute("rpy"), 3, v), where(o), "joint '", name,
                            "': <origin rpy> must be 3 finite numbers, got '", o->Attribute("rpy"), "'");
      }
    }
    if (type != "fixed") {
      if (const TiXmlElement* a = e->FirstChildElement("axis")) {
        GRASPQ_THROW_UNLESS(ParseNumbers(a->Attribute("xyz"), 3, v), where(a), "joint '", name,
                            "': <axis xyz> must be 3 finite numbers");
        GRASPQ_THROW_UNLESS(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) > 1e-12, where(a),
                            "joint '", name, "': zero <axis>");
      }
    }
    const TiXmlElement* limit = e->FirstChildElement("limit");
    if (type == "revolute" || type == "prismatic") {
      GRASPQ_THROW_UNLESS(limit, where(e), "joint '", name, "': a ", type,
                          " joint needs <limit lower upper effort velocity>");
    }
    if (limit) {
      double lo = 0, hi = 0;
      for (const char* attr : {"lower", "upper", "effort", "velocity"}) {
        const bool required = std::string(attr) == "effort" || std::string(attr) == "velocity";
        const char* text = limit->Attribute(attr);
        GRASPQ_THROW_UNLESS(text || !required, where(limit), "joint '", name, "': <limit> needs '",
                            attr, "'");
        if (text) {
          GRASPQ_THROW_UNLESS(ParseNumbers(text, 1, v), where(limit), "joint '", name, "': <limit ",
                              attr, "> is not a finite number: '", text, "'");
          if (std::string(attr) == "lower") lo = v[0];
          if (std::string(attr) == "upper") hi = v[0];
          if (std::string(attr) == "effort") {
            GRASPQ_THROW_UNLESS(v[0] >= 0, where(limit), "joint '", name, "': negative effort ", v[0]);
          }
        }
      }
      if (type != "continuous") {
        GRASPQ_THROW_UNLESS(lo <= hi, where(limit), "joint '", name, "': lower limit ", lo,
                            " > upper limit ", hi);
      }
    }
    if (const TiXmlElement* m = e->FirstChildElement("mimic")) {
      GRASPQ_THROW_UNLESS(m->Attribute("joint"), where(m), "joint '", name, "': <mimic> without joint");
      for (const char* attr : {"multiplier", "offset"}) {
        if (m->Attribute(attr)) {
          GRASPQ_THROW_UNLESS(ParseNumbers(m->Attribute(attr), 1, v), where(m), "joint '", name,
                              "': <mimic ", attr, "> is not a finite number");
        }
      }
      GRASPQ_THROW_UNLESS(type != "fixed", where(m), "joint '", name, "': a fixed joint cannot mimic");
      mimic_of[name] = m->Attribute("joint");
    }
  }
  for (const auto& [joint, master] : mimic_of) {
    const TiXmlElement* dummy = nullptr;
    (void)dummy;
    const std::string at = path + ":" + std::to_string(scan.joint_row[joint]) + ": ";
    GRASPQ_THROW_UNLESS(type_of.count(master), at, "joint '", joint, "': <mimic joint='", master,
                        "'> names an unknown joint");
    GRASPQ_THROW_UNLESS(type_of[master] != "fixed", at, "joint '", joint, "': mimics the fixed joint '",
                        master, "'");
    // Follow the chain to detect cycles.
    std::vector<std::string> chain{joint};
    std::string cur = master;
    while (true) {
      if (std::find(chain.begin(), chain.end(), cur) != chain.end()) {
        std::string text;
        for (const auto& c : chain) text += c + " -> ";
        GRASPQ_THROW_UNLESS(false, at, "mimic cycle: ", text, cur);
      }
      chain.push_back(cur);
      auto it = mimic_of.find(cur);
      if (it == mimic_of.end()) break;
      cur = it->second;
    }
  }
  int roots = 0;
  std::string root_names;
  for (const auto& [link, row] : scan.link_row) {
    (void)row;
    if (!child_of.count(link)) {
      ++roots;
      root_names += (root_names.empty() ? "" : ", ") + link;
    }
  }
  GRASPQ_THROW_UNLESS(roots == 1, path, ": the links must form one tree with one root (the palm); ",
                      roots == 0 ? std::string("found a kinematic loop (every link has a parent)")
                                 : "found " + std::to_string(roots) + " roots: " + root_names);
  return scan;
}

// ---------------------------------------------------------------------------------------------------

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  double x, y, z, w;
  pose.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// How mesh URIs are resolved while loading one URDF.
struct MeshContext {
  std::string urdf_dir;
  std::vector<PackageRoot> roots;
  bool check_exists = true;
};

// One <collision> or <visual> element; `source` is "FILE:LINE: link 'L' <collision>".
CollisionShape ToShape(const std::string& source, const urdf::Pose& origin,
                       const urdf::Geometry& geometry, const std::string& name, const MeshContext& mesh) {
  CollisionShape s;
  s.name = name;
  s.source = source;
  s.X_LG = ToIsometry(origin);
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(geometry);
      s.type = ShapeType::kBox;
      s.box_size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      GRASPQ_THROW_UNLESS(s.box_size.minCoeff() > 0, source, ": box size must be positive, got ", s.box_size.transpose());
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cy = static_cast<const urdf::Cylinder&>(geometry);
      s.type = ShapeType::kCylinder;
      s.radius = cy.radius;
      s.length = cy.length;
      GRASPQ_THROW_UNLESS(s.radius > 0 && s.length > 0, source, ": cylinder radius and length must be positive, got ", s.radius, ", ",
                          s.length);
      break;
    }
    case urdf::Geometry::SPHERE: {
      s.type = ShapeType::kSphere;
      s.radius = static_cast<const urdf::Sphere&>(geometry).radius;
      GRASPQ_THROW_UNLESS(s.radius > 0, source, ": sphere radius must be positive, got ", s.radius);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(geometry);
      s.type = ShapeType::kMesh;
      s.mesh_uri = m.filename;
      s.mesh_file = ResolveResourceUri(m.filename, mesh.urdf_dir, mesh.roots, source + " <mesh>", mesh.check_exists).path;
      s.mesh_scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
      break;
    }
  }
  return s;
}

void BuildUrdfPart(const std::string& urdf_path, const XmlScan& scan, const urdf::ModelInterface& urdf,
                   const MeshContext& mesh, HandModel* model) {
  model->name = urdf.getName();
  // Joint index by name in document order.
  std::map<std::string, int> joint_index;
  for (size_t i = 0; i < scan.joint_order.size(); ++i) joint_index[scan.joint_order[i]] = static_cast<int>(i);
  // Links in DFS order from the root, children in the document order of their joints.
  const urdf::LinkConstSharedPtr root = urdf.getRoot();
  GRASPQ_DEMAND(root != nullptr);
  std::map<std::string, int> link_index;
  std::function<void(const urdf::LinkConstSharedPtr&, int, int)> visit =
      [&](const urdf::LinkConstSharedPtr& l, int parent_link, int parent_joint) {
        const int idx = static_cast<int>(model->links.size());
        link_index[l->name] = idx;
        Link link;
        link.name = l->name;
        link.parent_link = parent_link;
        link.parent_joint = parent_joint;
        auto source = [&](const std::map<std::string, std::vector<int>>& rows, std::size_t k, const char* what) {
          const auto it = rows.find(l->name);
          const bool known = it != rows.end() && k < it->second.size();
          return urdf_path + ":" + (known ? std::to_string(it->second[k]) + ":" : "") + " link '" + l->name + "' <" +
                 what + (known && it->second.size() > 1 ? " #" + std::to_string(k + 1) : "") + ">";
        };
        for (std::size_t k = 0; k < l->collision_array.size(); ++k) {
          const auto& c = l->collision_array[k];
          if (c && c->geometry) {
            link.collisions.push_back(ToShape(source(scan.collision_rows, k, "collision"), c->origin,
                                              *c->geometry, c->name, mesh));
          }
        }
        for (std::size_t k = 0; k < l->visual_array.size(); ++k) {
          const auto& v = l->visual_array[k];
          if (v && v->geometry) {
            link.visuals.push_back(ToShape(source(scan.visual_rows, k, "visual"), v->origin, *v->geometry,
                                           v->name, mesh));
          }
        }
        model->links.push_back(link);
        std::vector<urdf::JointSharedPtr> children = l->child_joints;
        std::sort(children.begin(), children.end(), [&](const auto& a, const auto& b) {
          return joint_index.at(a->name) < joint_index.at(b->name);
        });
        for (const auto& j : children) {
          model->links[static_cast<size_t>(idx)].child_joints.push_back(joint_index.at(j->name));
          visit(urdf.getLink(j->child_link_name), idx, joint_index.at(j->name));
        }
      };
  visit(root, -1, -1);
  GRASPQ_DEMAND(model->links.size() == scan.link_row.size(), "links reached from the root: ",
                model->links.size(), " of ", scan.link_row.size());

  model->joints.resize(scan.joint_order.size());
  for (size_t i = 0; i < scan.joint_order.size(); ++i) {
    const urdf::JointConstSharedPtr uj = urdf.getJoint(scan.joint_order[i]);
    GRASPQ_DEMAND(uj != nullptr, scan.joint_order[i]);
    Joint& j = model->joints[i];
    j.name = uj->name;
    switch (uj->type) {
      case urdf::Joint::REVOLUTE: j.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: j.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: j.type = JointType::kFixed; break;
      default: GRASPQ_DEMAND(false, "unexpected joint type of ", j.name);
    }
    j.parent_link = link_index.at(uj->parent_link_name);
    j.child_link = link_index.at(uj->child_link_name);
    j.X_PJ = ToIsometry(uj->parent_to_joint_origin_transform);
    j.axis_J = Eigen::Vector3d(uj->axis.x, uj->axis.y, uj->axis.z);
    if (j.axis_J.norm() > 0) j.axis_J.normalize();
    j.lower = -kInf;
    j.upper = kInf;
    j.effort = kInf;
    j.velocity = kInf;
    if (uj->limits) {
      j.effort = uj->limits->effort;
      j.velocity = uj->limits->velocity;
      if (j.type == JointType::kRevolute || j.type == JointType::kPrismatic) {
        j.lower = uj->limits->lower;
        j.upper = uj->limits->upper;
      }
    }
    if (j.type == JointType::kFixed) {
      j.lower = j.upper = 0;
    }
  }
  // Mimic couplings (cycles and unknown masters were rejected by the scan).
  for (size_t i = 0; i < model->joints.size(); ++i) {
    const urdf::JointConstSharedPtr uj = urdf.getJoint(model->joints[i].name);
    if (uj->mimic) {
      model->joints[i].mimic_joint = joint_index.at(uj->mimic->joint_name);
      model->joints[i].multiplier = uj->mimic->multiplier;
      model->joints[i].offset = uj->mimic->offset;
    }
  }
}

// Composes mimic chains down to the independent masters and assigns q indices.
void AssignCoordinates(const std::vector<std::string>& order, const std::string& order_where,
                       HandModel* model) {
  std::vector<int> independent;
  for (size_t i = 0; i < model->joints.size(); ++i) {
    const Joint& j = model->joints[i];
    if (j.movable() && !j.is_mimic()) independent.push_back(static_cast<int>(i));
  }
  if (order.empty()) {
    model->q_joints = independent;
  } else {
    std::set<int> seen;
    for (const std::string& name : order) {
      int idx = -1;
      for (size_t i = 0; i < model->joints.size(); ++i) {
        if (model->joints[i].name == name) idx = static_cast<int>(i);
      }
      GRASPQ_THROW_UNLESS(idx >= 0, order_where, ": unknown joint '", name, "'");
      const Joint& j = model->joints[static_cast<size_t>(idx)];
      GRASPQ_THROW_UNLESS(j.movable(), order_where, ": joint '", name, "' is fixed");
      GRASPQ_THROW_UNLESS(!j.is_mimic(), order_where, ": joint '", name, "' is a mimic joint");
      GRASPQ_THROW_UNLESS(seen.insert(idx).second, order_where, ": joint '", name, "' listed twice");
      model->q_joints.push_back(idx);
    }
    for (int idx : independent) {
      GRASPQ_THROW_UNLESS(seen.count(idx), order_where, ": independent joint '",
                          model->joints[static_cast<size_t>(idx)].name, "' is missing");
    }
  }
  for (size_t k = 0; k < model->q_joints.size(); ++k) {
    Joint& j = model->joints[static_cast<size_t>(model->q_joints[k])];
    j.q_index = static_cast<int>(k);
    j.multiplier = 1.0;
    j.offset = 0.0;
  }
  // Mimic joints: θ = m1·θ_master + o1 with θ_master = m2·q + o2 (recursively).
  std::function<void(int, double*, double*, int*)> resolve = [&](int ji, double* mult, double* off,
                                                                 int* qi) {
    const Joint& j = model->joints[static_cast<size_t>(ji)];
    if (!j.is_mimic()) {
      *mult = 1.0;
      *off = 0.0;
      *qi = j.q_index;
      return;
    }
    double m2, o2;
    resolve(j.mimic_joint, &m2, &o2, qi);
    *mult = j.multiplier * m2;
    *off = j.multiplier * o2 + j.offset;
  };
  std::vector<std::tuple<double, double, int>> resolved(model->joints.size());
  for (size_t i = 0; i < model->joints.size(); ++i) {
    if (model->joints[i].is_mimic()) {
      double m, o;
      int qi;
      resolve(static_cast<int>(i), &m, &o, &qi);
      resolved[i] = {m, o, qi};
    }
  }
  for (size_t i = 0; i < model->joints.size(); ++i) {
    if (model->joints[i].is_mimic()) {
      std::tie(model->joints[i].multiplier, model->joints[i].offset, model->joints[i].q_index) =
          resolved[i];
    }
  }
}

}  // namespace

std::string FindSidecar(const std::string& urdf_path) {
  fs::path p(urdf_path);
  const fs::path stem = p.parent_path() / p.stem();
  for (const char* ext : {".actuation.yaml", ".actuation.yml", ".actuation.json"}) {
    const fs::path candidate = fs::path(stem.string() + ext);
    if (fs::is_regular_file(candidate)) return candidate.string();
  }
  return "";
}

HandModel LoadHand(const std::string& urdf_path, const LoadOptions& options) {
  GRASPQ_THROW_UNLESS(fs::is_regular_file(urdf_path), urdf_path, ": URDF file not found");
  const std::string text = ReadText(urdf_path, "URDF");
  const XmlScan scan = ScanUrdf(urdf_path, text);
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  GRASPQ_THROW_UNLESS(urdf != nullptr, urdf_path, ": urdfdom could not parse the URDF");

  HandModel model;
  model.urdf_path = urdf_path;
  MeshContext mesh;
  mesh.urdf_dir = fs::absolute(fs::path(urdf_path)).parent_path().string();
  mesh.check_exists = options.check_mesh_files;
  for (const std::string& d : options.package_path) mesh.roots.push_back({d, "--package-path"});
  if (options.use_ros_environment) {
    for (PackageRoot& r : PackageRootsFromEnvironment()) mesh.roots.push_back(std::move(r));
  }
  BuildUrdfPart(urdf_path, scan, *urdf, mesh, &model);

  std::string sidecar = options.sidecar_path;
  if (options.ignore_sidecar) {
    sidecar.clear();
  } else if (sidecar.empty()) {
    sidecar = FindSidecar(urdf_path);
  }
  GRASPQ_THROW_UNLESS(!sidecar.empty() || !options.require_sidecar || options.ignore_sidecar, urdf_path,
                      ": no actuation sidecar found (expected ",
                      (fs::path(urdf_path).parent_path() / fs::path(urdf_path).stem()).string(),
                      ".actuation.yaml)");
  std::vector<std::pair<int, int>> ignored;
  if (!sidecar.empty()) {
    GRASPQ_THROW_UNLESS(fs::is_regular_file(sidecar), sidecar, ": actuation sidecar not found");
    model.sidecar_path = sidecar;
    const internal::SidecarDocument doc = internal::ParseSidecarFile(sidecar);
    AssignCoordinates(doc.joint_order, doc.joint_order_where, &model);
    ignored = internal::ApplySidecar(doc, &model);
  } else {
    AssignCoordinates({}, "", &model);
    internal::ApplyDefaults(&model);
  }
  internal::FinishModel(ignored, &model);
  return model;
}

}  // namespace graspq::kinematics
