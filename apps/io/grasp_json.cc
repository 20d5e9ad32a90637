#include "io/grasp_json.h"

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

#include "graspq/common/error.h"
#include "graspq/quality/wrench_space.h"

namespace graspq::app {
namespace {

using nlohmann::json;

const std::set<std::string>& TopLevelFields() {
  static const std::set<std::string> fields(GraspFieldNames().begin(), GraspFieldNames().end());
  return fields;
}

const std::set<std::string>& ContactFields() {
  static const std::set<std::string> fields(ContactFieldNames().begin(), ContactFieldNames().end());
  return fields;
}

std::string Brief(const json& j) {
  std::string s = j.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return std::string(j.type_name()) + " " + s;
}

std::string Join(const std::set<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// Field access with messages "<source>: <path>: ...".
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  template <typename... Args>
  [[noreturn]] void Fail(const std::string& path, const Args&... args) const {
    throw InputError(internal::Concat(source_, ": ", path, ": ", args...));
  }

  double Number(const json& j, const std::string& path) const {
    if (!j.is_number()) Fail(path, "expected a number, got ", Brief(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) Fail(path, "must be finite, got ", v);
    return v;
  }

  double NonNegative(const json& j, const std::string& path) const {
    const double v = Number(j, path);
    if (!(v >= 0.0)) Fail(path, "must be a number >= 0, got ", v);
    return v;
  }

  double Positive(const json& j, const std::string& path) const {
    const double v = Number(j, path);
    if (!(v > 0.0)) Fail(path, "must be a number > 0, got ", v);
    return v;
  }

  std::string String(const json& j, const std::string& path) const {
    if (!j.is_string()) Fail(path, "expected a string, got ", Brief(j));
    return j.get<std::string>();
  }

  Eigen::Vector3d Vector3(const json& j, const std::string& path) const {
    if (!j.is_array() || j.size() != 3)
      Fail(path, "expected an array of 3 numbers, got ", Brief(j));
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = Number(j[k], path + "[" + std::to_string(k) + "]");
    return v;
  }

  // A matrix as a list of rows (≥ 1 row, all of the same length ≥ 1).
  Eigen::MatrixXd Matrix(const json& j, const std::string& path) const {
    if (!j.is_array() || j.empty()) Fail(path, "expected a non-empty list of rows, got ", Brief(j));
    const std::size_t rows = j.size();
    if (!j[0].is_array() || j[0].empty()) {
      Fail(path + "[0]", "expected a non-empty row (array of numbers), got ", Brief(j[0]));
    }
    const std::size_t cols = j[0].size();
    Eigen::MatrixXd M(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (std::size_t r = 0; r < rows; ++r) {
      const std::string rp = path + "[" + std::to_string(r) + "]";
      if (!j[r].is_array()) Fail(rp, "expected a row (array of numbers), got ", Brief(j[r]));
      if (j[r].size() != cols) {
        Fail(rp, "has ", j[r].size(), " entries but row 0 has ", cols,
             " (rows must have equal length)");
      }
      for (std::size_t c = 0; c < cols; ++c) {
        M(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            Number(j[r][c], rp + "[" + std::to_string(c) + "]");
      }
    }
    return M;
  }

  void RejectUnknown(const json& obj, const std::set<std::string>& known, const std::string& path,
                     const std::vector<std::string>& extra = {}) const {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (known.count(it.key()) != 0) continue;
      bool allowed = false;
      for (const std::string& e : extra) allowed = allowed || e == it.key();
      if (!allowed) {
        Fail(path.empty() ? it.key() : path + "." + it.key(),
             "unknown field (known fields: ", Join(known), ")");
      }
    }
  }

  const std::string& source() const { return source_; }

 private:
  std::string source_;
};

double UnitFactor(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  return -1.0;
}

quality::Contact ParseContact(const Reader& in, const json& j, std::size_t index, double L,
                              bool* has_max_force) {
  const std::string path = "contacts[" + std::to_string(index) + "]";
  if (!j.is_object()) in.Fail(path, "expected an object, got ", Brief(j));
  in.RejectUnknown(j, ContactFields(), path);
  auto required = [&](const char* key) -> const json& {
    if (!j.contains(key)) in.Fail(path + "." + key, "missing (required)");
    return j.at(key);
  };
  quality::Contact c;
  c.p_WC = L * in.Vector3(required("position"), path + ".position");
  const Eigen::Vector3d n = in.Vector3(required("normal"), path + ".normal");
  if (!(n.norm() > 1e-12)) in.Fail(path + ".normal", "has zero length");
  c.n_WC = n.normalized();
  if (j.contains("tangent")) {
    const Eigen::Vector3d t = in.Vector3(j.at("tangent"), path + ".tangent");
    const Eigen::Vector3d t_perp = t - c.n_WC.dot(t) * c.n_WC;
    if (!(t_perp.norm() > 1e-9 * std::max(1.0, t.norm()))) {
      in.Fail(path + ".tangent", "is zero or parallel to the normal");
    }
    c.t1_WC = t;
  }
  c.friction = in.NonNegative(required("friction"), path + ".friction");
  *has_max_force = j.contains("max_force");
  if (*has_max_force) c.max_force = in.NonNegative(j.at("max_force"), path + ".max_force");
  const bool has_gamma = j.contains("torsional_friction");
  if (has_gamma) {
    c.torsional_friction =
        L * in.NonNegative(j.at("torsional_friction"), path + ".torsional_friction");
  }
  c.model = has_gamma ? quality::ContactModel::kSoftFinger : quality::ContactModel::kHardFinger;
  if (j.contains("model")) {
    const std::string m = in.String(j.at("model"), path + ".model");
    if (m == "hard_finger") {
      if (has_gamma) in.Fail(path + ".torsional_friction", "given for a hard_finger contact");
      c.model = quality::ContactModel::kHardFinger;
    } else if (m == "soft_finger") {
      if (!has_gamma)
        in.Fail(path + ".torsional_friction", "missing (required by a soft_finger contact)");
      c.model = quality::ContactModel::kSoftFinger;
    } else {
      in.Fail(path + ".model", "must be \"hard_finger\" or \"soft_finger\", got \"", m, "\"");
    }
  }
  if (j.contains("finger")) c.finger = in.String(j.at("finger"), path + ".finger");
  if (j.contains("link")) c.link = in.String(j.at("link"), path + ".link");
  return c;
}

json VectorJson(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(v[k]);
  return a;
}

json MatrixJson(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < M.rows(); ++r) rows.push_back(VectorJson(M.row(r).transpose()));
  return rows;
}

}  // namespace

const std::vector<std::string>& GraspFieldNames() {
  static const std::vector<std::string> fields{"$schema",
                                               "name",
                                               "description",
                                               "length_unit",
                                               "contacts",
                                               "reference_point",
                                               "torque_radius",
                                               "object",
                                               "cone",
                                               "force_bound",
                                               "actuation",
                                               "hand_jacobian",
                                               "joint_torque_limits",
                                               "force_limits",
                                               "actuator_transmission",
                                               "actuator_effort_limits",
                                               "actuator_structure",
                                               "hand_angular_jacobian",
                                               "actuator_structure_sign",
                                               "uncertainty"};
  return fields;
}

const std::vector<std::string>& ContactFieldNames() {
  static const std::vector<std::string> fields{"position",           "normal",    "tangent",
                                               "friction",           "max_force", "model",
                                               "torsional_friction", "finger",    "link",
                                               "uncertainty"};
  return fields;
}

const std::vector<std::string>& RobustnessFieldNames() {
  static const std::vector<std::string> fields{
      "hand_jacobian",     "synergies", "activated_synergies", "joint_stiffness",
      "contact_stiffness", "min_force", "external_wrench",     "pcr_method",
      "bicchi_k",          "pgr_budget", "pgr_groups",          "pgr_method"};
  return fields;
}

const char* ToString(MaxForceSource source) {
  switch (source) {
    case MaxForceSource::kFile:
      return "file";
    case MaxForceSource::kDefault:
      return "default";
    case MaxForceSource::kRealizable:
      return "realizable";
    case MaxForceSource::kStaticsCap:
      return "statics_cap";
    case MaxForceSource::kStaticsNone:
      return "statics_none";
  }
  return "unknown";
}

nlohmann::json ParseJsonText(const std::string& text, const std::string& source_name) {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {  // syntax errors, and numbers out of range such as 1e999
    throw InputError(source_name + ": not valid JSON: " + e.what());
  }
}

double LengthToMetres(const nlohmann::json& doc, const std::string& source_name) {
  if (!doc.is_object() || !doc.contains("length_unit")) return 1.0;
  const Reader in(source_name);
  const std::string unit = in.String(doc.at("length_unit"), "length_unit");
  const double f = UnitFactor(unit);
  if (f <= 0.0) in.Fail("length_unit", "must be \"m\", \"cm\" or \"mm\", got \"", unit, "\"");
  return f;
}

namespace {

// A vector of limits > 0 where null means +∞ (unlimited).
Eigen::VectorXd Limits(const Reader& in, const json& j, const std::string& path, double scale) {
  if (!j.is_array() || j.empty()) in.Fail(path, "expected a non-empty array, got ", Brief(j));
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t k = 0; k < j.size(); ++k) {
    const std::string p = path + "[" + std::to_string(k) + "]";
    v[static_cast<Eigen::Index>(k)] =
        j[k].is_null() ? std::numeric_limits<double>::infinity() : scale * in.Positive(j[k], p);
  }
  return v;
}

// force_limits (given | paper | statics) with hand_jacobian, joint_torque_limits and the actuator
// fields (docs/formats/grasp.md, "Force limits"). Default: statics when hand_jacobian and
// joint_torque_limits or actuator_effort_limits are given, else given.
void ReadForceLimits(const json& doc, const Reader& in, double L,
                     const std::vector<bool>& has_max_force, ParsedGrasp* out) {
  quality::Grasp& g = out->grasp;
  const auto nc = static_cast<Eigen::Index>(g.contacts.size());
  out->max_force_source.assign(g.contacts.size(), MaxForceSource::kDefault);
  for (std::size_t i = 0; i < g.contacts.size(); ++i) {
    if (has_max_force[i]) out->max_force_source[i] = MaxForceSource::kFile;
  }
  const bool has_j = doc.contains("hand_jacobian");
  const bool has_limits = doc.contains("joint_torque_limits");
  const bool has_efforts = doc.contains("actuator_effort_limits");
  for (const char* f : {"joint_torque_limits", "actuator_transmission", "actuator_effort_limits",
                        "actuator_structure", "hand_angular_jacobian",
                        "actuator_structure_sign"}) {
    if (doc.contains(f) && !has_j) in.Fail(f, "needs hand_jacobian (3·n_c x n_q)");
  }
  std::optional<quality::ForceLimitModel> model;
  if (doc.contains("force_limits")) {
    const std::string name = in.String(doc.at("force_limits"), "force_limits");
    model = quality::ParseForceLimitModel(name);
    if (!model) in.Fail("force_limits", "expected \"given\", \"paper\" or \"statics\", got \"", name, "\"");
  }
  const bool hand_limits = has_j && (has_limits || has_efforts);
  // Default: statics whenever the forces come from a hand (hand_jacobian with joint_torque_limits
  // and/or actuator_effort_limits), else given; paper must be asked for (issue 22).
  if (!model) model = hand_limits ? quality::ForceLimitModel::kStatics : quality::ForceLimitModel::kGiven;
  g.force_limits = *model;
  if (*model == quality::ForceLimitModel::kStatics && !hand_limits) {
    in.Fail("force_limits", "\"statics\" needs hand_jacobian with joint_torque_limits and/or "
            "actuator_effort_limits");
  }
  if (*model == quality::ForceLimitModel::kPaper && !(has_j && has_limits)) {
    in.Fail("force_limits", "\"paper\" needs hand_jacobian and joint_torque_limits");
  }
  if (!has_j) return;
  const Eigen::MatrixXd J = L * in.Matrix(doc.at("hand_jacobian"), "hand_jacobian");
  const Eigen::Index nq = J.cols();
  Eigen::VectorXd limits = Eigen::VectorXd::Constant(nq, std::numeric_limits<double>::infinity());
  if (has_limits) {
    limits = Limits(in, doc.at("joint_torque_limits"), "joint_torque_limits", L);
    if (J.rows() != 3 * nc || J.cols() != limits.size()) {
      in.Fail("hand_jacobian", "expected 3·n_c x n_q = ", 3 * nc, " x ", limits.size(),
              " (n_q from joint_torque_limits), got ", J.rows(), " x ", J.cols());
    }
  } else if (J.rows() != 3 * nc) {
    in.Fail("hand_jacobian", "expected 3·n_c = ", 3 * nc, " rows, got ", J.rows(), " x ", J.cols());
  }
  std::vector<Eigen::MatrixXd> per_contact;
  for (Eigen::Index i = 0; i < nc; ++i) per_contact.push_back(J.middleRows(3 * i, 3));
  if (has_limits) {
    try {
      out->realizable = quality::ComputeRealizableForces(g.contacts, per_contact, limits);
    } catch (const InputError& e) {
      throw InputError(in.source() + ": " + e.what());
    }
  }
  if (*model == quality::ForceLimitModel::kPaper) {
    for (Eigen::Index i = 0; i < nc; ++i) {
      if (has_max_force[static_cast<std::size_t>(i)]) continue;
      const double f = out->realizable->max_normal_force[i];
      if (!std::isfinite(f)) {
        in.Fail("contacts[" + std::to_string(i) + "].max_force",
                "missing, and no joint torque limits the contact's realizable force; give it");
      }
      g.contacts[static_cast<std::size_t>(i)].max_force = f;
      out->max_force_source[static_cast<std::size_t>(i)] = MaxForceSource::kRealizable;
    }
    return;
  }
  if (*model != quality::ForceLimitModel::kStatics) return;
  quality::HandStatics s;
  s.jacobians = per_contact;
  s.joint_torque_limits = limits;
  s.contact_caps = Eigen::VectorXd::Constant(nc, std::numeric_limits<double>::infinity());
  for (Eigen::Index i = 0; i < nc; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (has_max_force[k]) s.contact_caps[i] = g.contacts[k].max_force;
    out->max_force_source[k] = has_max_force[k] ? MaxForceSource::kStaticsCap : MaxForceSource::kStaticsNone;
  }
  auto shaped = [&](const char* field, Eigen::Index rows) {
    const Eigen::MatrixXd M = in.Matrix(doc.at(field), field);
    if (M.rows() != rows) {
      in.Fail(field, "expected n_q = ", rows, " rows (columns of hand_jacobian), got ", M.rows(),
              " x ", M.cols());
    }
    return M;
  };
  if (doc.contains("actuator_transmission")) s.transmission = shaped("actuator_transmission", nq);
  if (doc.contains("actuator_structure")) s.structure = shaped("actuator_structure", nq);
  const Eigen::Index ne = s.transmission.cols();
  Eigen::VectorXd efforts = Eigen::VectorXd::Constant(ne, std::numeric_limits<double>::infinity());
  if (has_efforts) {
    efforts = Limits(in, doc.at("actuator_effort_limits"), "actuator_effort_limits", 1.0);
    if (efforts.size() != ne) {
      in.Fail("actuator_effort_limits", "expected ", ne,
              " entries (one per column of actuator_transmission), got ", efforts.size());
    }
  }
  s.effort_lower = -efforts;
  s.effort_upper = efforts;
  if (doc.contains("hand_angular_jacobian")) {  // rad per unit joint coordinate: no length unit
    const Eigen::MatrixXd W = in.Matrix(doc.at("hand_angular_jacobian"), "hand_angular_jacobian");
    if (W.rows() != 3 * nc || W.cols() != nq) {
      in.Fail("hand_angular_jacobian", "expected 3·n_c x n_q = ", 3 * nc, " x ", nq,
              " (like hand_jacobian), got ", W.rows(), " x ", W.cols());
    }
    for (Eigen::Index i = 0; i < nc; ++i) s.angular_jacobians.push_back(W.middleRows(3 * i, 3));
  }
  if (doc.contains("actuator_structure_sign")) {  // one-sided structure reactions (joint stops)
    const json& sign = doc.at("actuator_structure_sign");
    const Eigen::Index ns = s.structure.cols();
    if (!sign.is_array() || static_cast<Eigen::Index>(sign.size()) != ns) {
      in.Fail("actuator_structure_sign", "expected an array of ", ns,
              " entries (one per column of actuator_structure), got ", Brief(sign));
    }
    s.structure_lower = Eigen::VectorXd::Constant(ns, -std::numeric_limits<double>::infinity());
    s.structure_upper = Eigen::VectorXd::Constant(ns, std::numeric_limits<double>::infinity());
    for (Eigen::Index b = 0; b < ns; ++b) {
      const json& v = sign[static_cast<std::size_t>(b)];
      const std::string path = "actuator_structure_sign[" + std::to_string(b) + "]";
      if (!v.is_number_integer() || v.get<int>() < -1 || v.get<int>() > 1)
        in.Fail(path, "expected -1 (s <= 0), 0 (two-sided) or 1 (s >= 0), got ", Brief(v));
      if (v.get<int>() > 0) s.structure_lower[b] = 0.0;
      if (v.get<int>() < 0) s.structure_upper[b] = 0.0;
    }
  }
  g.statics = std::move(s);
}

}  // namespace

ParsedGrasp ParseGraspDocument(const nlohmann::json& doc, const std::string& source_name,
                               const GraspParseOptions& options) {
  const Reader in(source_name);
  if (!doc.is_object()) in.Fail("(document)", "expected a JSON object, got ", Brief(doc));
  if (!options.allow_unknown_fields)
    in.RejectUnknown(doc, TopLevelFields(), "", options.extra_fields);
  ParsedGrasp out;
  out.length_to_m = LengthToMetres(doc, source_name);
  const double L = out.length_to_m;
  quality::Grasp& g = out.grasp;

  if (!doc.contains("contacts")) in.Fail("contacts", "missing (required)");
  const json& contacts = doc.at("contacts");
  if (!contacts.is_array() || contacts.empty()) {
    in.Fail("contacts", "expected a non-empty array of contacts, got ", Brief(contacts));
  }
  std::vector<bool> has_max_force;
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    bool has = false;
    g.contacts.push_back(ParseContact(in, contacts[i], i, L, &has));
    has_max_force.push_back(has);
  }
  const auto nc = static_cast<Eigen::Index>(g.contacts.size());

  if (doc.contains("reference_point")) {
    g.reference_point = L * in.Vector3(doc.at("reference_point"), "reference_point");
  }
  if (doc.contains("torque_radius"))
    g.torque_radius = L * in.Positive(doc.at("torque_radius"), "torque_radius");
  if (doc.contains("object")) {
    const json& o = doc.at("object");
    if (!o.is_object()) in.Fail("object", "expected an object, got ", Brief(o));
    in.RejectUnknown(o, {"center_of_mass", "surface_radius"}, "object");
    if (!o.contains("center_of_mass")) in.Fail("object.center_of_mass", "missing (required)");
    if (!o.contains("surface_radius")) in.Fail("object.surface_radius", "missing (required)");
    quality::ObjectSummary s;
    s.p_WCm = L * in.Vector3(o.at("center_of_mass"), "object.center_of_mass");
    s.surface_radius = L * in.Positive(o.at("surface_radius"), "object.surface_radius");
    g.object = s;
  }
  if (doc.contains("cone")) {
    const json& c = doc.at("cone");
    if (!c.is_object()) in.Fail("cone", "expected an object, got ", Brief(c));
    in.RejectUnknown(c, {"model", "edges"}, "cone");
    if (!c.contains("model")) in.Fail("cone.model", "missing (required: \"linear\" or \"exact\")");
    const std::string m = in.String(c.at("model"), "cone.model");
    if (m == "linear") {
      g.cone.model = quality::ConeModel::kLinear;
    } else if (m == "exact") {
      g.cone.model = quality::ConeModel::kExact;
    } else {
      in.Fail("cone.model", "must be \"linear\" or \"exact\", got \"", m, "\"");
    }
    if (c.contains("edges")) {  // accepted (and ignored) for an exact cone
      const json& e = c.at("edges");
      if (!e.is_number_integer()) in.Fail("cone.edges", "expected an integer, got ", Brief(e));
      const auto edges = e.get<std::int64_t>();
      if (edges < 3 || edges > 4096)
        in.Fail("cone.edges", "must be between 3 and 4096, got ", edges);
      g.cone.edges = static_cast<int>(edges);
    }
  }
  if (doc.contains("force_bound")) {
    const std::string b = in.String(doc.at("force_bound"), "force_bound");
    if (b == "normal") {
      g.force_bound = quality::ForceBound::kNormal;
    } else if (b == "magnitude") {
      g.force_bound = quality::ForceBound::kMagnitude;
    } else {
      in.Fail("force_bound", "must be \"normal\" or \"magnitude\", got \"", b, "\"");
    }
  }
  if (doc.contains("actuation")) {
    const Eigen::MatrixXd A = in.Matrix(doc.at("actuation"), "actuation");
    if (A.cols() != nc) {
      in.Fail("actuation", "expected n_a x n_c with n_c = ", nc, " columns (one per contact), got ",
              A.rows(), " x ", A.cols());
    }
    for (Eigen::Index a = 0; a < A.rows(); ++a) {
      for (Eigen::Index j = 0; j < nc; ++j) {
        if (A(a, j) < 0.0) {
          in.Fail("actuation[" + std::to_string(a) + "][" + std::to_string(j) + "]",
                  "must be >= 0 (a transmission weight), got ", A(a, j));
        }
      }
    }
    for (Eigen::Index j = 0; j < nc; ++j) {
      if (!(A.col(j).maxCoeff() > 0.0)) {
        in.Fail("actuation", "contact ", j, " is reached by no actuator (column ", j,
                " is all zero)");
      }
    }
    g.actuation = A;
  }

  // Force limits: given / paper (Sec. III-C, realizable forces) / statics.
  ReadForceLimits(doc, in, L, has_max_force, &out);
  try {
    g.Validate();
    quality::ResolveConventions(g);  // e.g. a zero default torque radius
  } catch (const InputError& e) {
    throw InputError(source_name + ": " + e.what());
  }
  return out;
}

quality::Grasp ParseGrasp(const nlohmann::json& doc, const std::string& source_name,
                          const GraspParseOptions& options) {
  return ParseGraspDocument(doc, source_name, options).grasp;
}

nlohmann::json GraspToJson(const quality::Grasp& grasp) {
  json doc;
  json contacts = json::array();
  for (const quality::Contact& c : grasp.contacts) {
    json k;
    k["position"] = VectorJson(c.p_WC);
    k["normal"] = VectorJson(c.n_WC);
    if (c.t1_WC) k["tangent"] = VectorJson(*c.t1_WC);
    k["friction"] = c.friction;
    k["max_force"] = c.max_force;
    if (c.model == quality::ContactModel::kSoftFinger) {
      k["model"] = "soft_finger";
      k["torsional_friction"] = c.torsional_friction;
    }
    if (!c.finger.empty()) k["finger"] = c.finger;
    if (!c.link.empty()) k["link"] = c.link;
    contacts.push_back(k);
  }
  doc["contacts"] = contacts;
  if (grasp.reference_point) doc["reference_point"] = VectorJson(*grasp.reference_point);
  if (grasp.torque_radius) doc["torque_radius"] = *grasp.torque_radius;
  if (grasp.object) {
    doc["object"] = {{"center_of_mass", VectorJson(grasp.object->p_WCm)},
                     {"surface_radius", grasp.object->surface_radius}};
  }
  doc["cone"] = grasp.cone.model == quality::ConeModel::kLinear
                    ? json{{"model", "linear"}, {"edges", grasp.cone.edges}}
                    : json{{"model", "exact"}};
  doc["force_bound"] = quality::ToString(grasp.force_bound);
  if (grasp.actuation) doc["actuation"] = MatrixJson(*grasp.actuation);
  if (grasp.statics) {
    doc["force_limits"] = "statics";  // the hand's statics, so that the file re-scores identically
    const quality::HandStatics& s = *grasp.statics;
    auto limits = [](const Eigen::VectorXd& v) {
      json a = json::array();
      for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back(std::isfinite(v[k]) ? json(v[k]) : json());
      return a;
    };
    Eigen::MatrixXd J(3 * static_cast<Eigen::Index>(s.jacobians.size()), s.joint_torque_limits.size());
    for (std::size_t i = 0; i < s.jacobians.size(); ++i) J.middleRows(3 * static_cast<Eigen::Index>(i), 3) = s.jacobians[i];
    doc["hand_jacobian"] = MatrixJson(J);
    doc["joint_torque_limits"] = limits(s.joint_torque_limits);
    if (s.transmission.cols() > 0) {
      doc["actuator_transmission"] = MatrixJson(s.transmission);
      doc["actuator_effort_limits"] = limits(s.effort_upper);
    }
    if (s.structure.cols() > 0) doc["actuator_structure"] = MatrixJson(s.structure);
    if (!s.angular_jacobians.empty()) {
      Eigen::MatrixXd W(3 * static_cast<Eigen::Index>(s.angular_jacobians.size()), s.joint_torque_limits.size());
      for (std::size_t i = 0; i < s.angular_jacobians.size(); ++i)
        W.middleRows(3 * static_cast<Eigen::Index>(i), 3) = s.angular_jacobians[i];
      doc["hand_angular_jacobian"] = MatrixJson(W);
    }
    if (s.structure_lower.size() > 0) {  // signs of the one-sided reactions (0 = two-sided)
      json sign = json::array();
      for (Eigen::Index b = 0; b < s.structure_lower.size(); ++b) {
        const bool lo0 = s.structure_lower[b] == 0.0;
        const bool hi0 = s.structure_upper[b] == 0.0;
        GRASPQ_DEMAND(!(lo0 && hi0) && (lo0 || std::isinf(s.structure_lower[b])) &&
                          (hi0 || std::isinf(s.structure_upper[b])),
                      "grasp JSON: structure bounds other than 0 or infinity cannot be written");
        sign.push_back(lo0 && !hi0 ? 1 : (hi0 && !lo0 ? -1 : 0));
      }
      doc["actuator_structure_sign"] = sign;
    }
    for (std::size_t i = 0; i < grasp.contacts.size(); ++i) {  // max_force is the cap under statics
      json& k = doc["contacts"][i];
      const bool capped = s.contact_caps.size() > 0 && std::isfinite(s.contact_caps[static_cast<Eigen::Index>(i)]);
      if (capped) k["max_force"] = s.contact_caps[static_cast<Eigen::Index>(i)];
      else k.erase("max_force");
    }
  }
  return doc;
}

nlohmann::json ConventionsToJson(const quality::WrenchConventions& c) {
  json cone = {{"model", quality::ToString(c.cone.model)}};
  if (c.cone.model == quality::ConeModel::kLinear) cone["edges"] = c.cone.edges;
  return {{"force_limits", quality::ToString(c.force_limits)},
          {"reference_point", VectorJson(c.reference_point)},
          {"reference_point_source", quality::ToString(c.reference_point_source)},
          {"torque_radius", c.torque_radius},
          {"torque_radius_source", quality::ToString(c.torque_radius_source)},
          {"force_bound", quality::ToString(c.force_bound)},
          {"force_bound_meaning", c.force_bound == quality::ForceBound::kNormal
                                      ? "f_n <= f_max (Ferrari-Canny)"
                                      : "|f| <= f_max (paper eq. (3))"},
          {"cone", cone},
          {"wrench", "w = [f; (p - c) x f / rho]"},
          {"units", {{"length", "m"}, {"force", "N"}, {"wrench", "N (moments divided by rho)"}}}};
}

nlohmann::json QualityResultToJson(const quality::EpsilonResult& r) {
  json j = {{"value", r.value},
            {"lower", r.lower},
            {"upper", r.upper},
            {"status", quality::ToString(r.status)},
            {"converged", r.converged},
            {"weakest_direction", VectorJson(r.weakest_direction)},
            {"support_queries", r.support_queries},
            {"hull_vertices", r.hull_vertices},
            {"hull_facets", r.hull_facets},
            {"rank", r.rank},
            {"relative_tolerance", r.relative_tolerance}, {"rounding_allowance", r.rounding_allowance},
            {"seconds", r.seconds},
            {"method", "support_function"},
            {"wrench_space", quality::ToString(r.space)},
            {"units", "N"}};
  if (!r.unbounded_contacts.empty()) j["unbounded_contacts"] = r.unbounded_contacts;
  if (r.hull_rebuilds > 0) {  // qhull failed while growing the inner polytope (docs/measures.md)
    j["hull_rebuilds"] = r.hull_rebuilds;
    j["skipped_support_points"] = r.skipped_support_points;
  }
  if (r.certificate) {
    j["certificate"] = VectorJson(*r.certificate);
    j["certificate_support"] = r.certificate_support;
  }
  return j;
}

nlohmann::json QualityResultToJson(const quality::ExplicitEpsilonResult& r) {
  return {{"value", r.value},
          {"status", quality::ToString(r.status)},
          {"weakest_direction", VectorJson(r.weakest_direction)},
          {"points", r.num_points},
          {"hull_vertices", r.hull_vertices},
          {"hull_facets", r.hull_facets},
          {"rank", r.rank},
          {"seconds", r.seconds},
          {"method", "explicit_minkowski_hull"},
          {"wrench_space", quality::ToString(r.space)},
          {"units", "N"}};
}

nlohmann::json ContactsToJson(const ParsedGrasp& parsed) {
  json out = json::array();
  for (std::size_t i = 0; i < parsed.grasp.contacts.size(); ++i) {
    const quality::Contact& c = parsed.grasp.contacts[i];
    json k = {{"index", i},
              {"finger", c.finger},
              {"link", c.link},
              {"model", quality::ToString(c.model)},
              {"friction", c.friction},
              {"max_force", c.max_force},
              {"max_force_source", ToString(parsed.max_force_source[i])}};
    if (parsed.grasp.statics) {  // the statics set limits the force; max_force is only a cap
      const Eigen::VectorXd& caps = parsed.grasp.statics->contact_caps;
      const double cap = caps.size() > 0 ? caps[static_cast<Eigen::Index>(i)]
                                         : std::numeric_limits<double>::infinity();
      k["max_force"] = std::isfinite(cap) ? json(cap) : json();
    }
    if (c.model == quality::ContactModel::kSoftFinger)
      k["torsional_friction"] = c.torsional_friction;
    if (parsed.realizable) {
      const double f = parsed.realizable->max_normal_force[static_cast<Eigen::Index>(i)];
      k["realizable_max_force"] = std::isfinite(f) ? json(f) : json("unbounded");
      k["limiting_joint"] = parsed.realizable->limiting_joint[i];
    }
    out.push_back(k);
  }
  return out;
}

}  // namespace graspq::app
