// graspq._graspq.quality: Q_ε of GWS_S/F/U, realizable forces, PCR, PGR and controllable internal
// forces on contacts given as numpy arrays (world frame, SI units), and the Grasp class that holds
// such contacts. Every long computation releases the GIL.
#include <map>
#include <optional>
#include <string>

#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "graspq/common/error.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/realizable_forces.h"
#include "graspq/quality/robustness.h"
#include "io/robustness_json.h"

namespace graspq::python {
namespace {

using quality::ConeModel;
using quality::ForceBound;
using quality::WrenchSpace;

/// Looks `text` up in a name table; InputError naming the argument and the accepted names.
template <typename T>
T ParseName(const std::string& text, const char* name, const std::map<std::string, T>& table) {
  const auto it = table.find(text);
  if (it != table.end()) return it->second;
  std::string accepted;
  for (const auto& [key, value] : table) accepted += (accepted.empty() ? "'" : ", '") + key + "'";
  throw InputError(internal::Concat(name, ": expected one of ", accepted, ", got '", text, "'"));
}

WrenchSpace ParseSpace(const std::string& s) {
  return ParseName<WrenchSpace>(s, "space", {{"S", WrenchSpace::kS}, {"F", WrenchSpace::kF}, {"U", WrenchSpace::kU}});
}

/// Everything needed to build a quality::Grasp from arrays (the keyword arguments of Grasp() and
/// quality.epsilon()).
struct GraspArgs {
  py::object positions = py::none(), normals = py::none(), friction = py::float_(0.5),
             max_force = py::float_(1.0), torsional_friction = py::float_(0.0), tangents = py::none(),
             fingers = py::none(), links = py::none(), reference_point = py::none(),
             torque_radius = py::none(), actuation = py::none(), object_center_of_mass = py::none(),
             object_surface_radius = py::none();
  bool soft_finger = false;
  std::string force_bound = "normal", cone = "linear";
  int edges = 8;
};

quality::Grasp MakeGrasp(const GraspArgs& a) {
  const Eigen::MatrixXd p = ToMatrix(a.positions, "positions", -1, 3, "(n, 3)");
  const Eigen::Index n = p.rows();
  GRASPQ_THROW_UNLESS(n >= 1, "positions: expected shape (n, 3) with n >= 1, got (0, 3)");
  const Eigen::MatrixXd nrm = ToMatrix(a.normals, "normals", n, 3, "(n, 3) with n = len(positions)");
  const Eigen::VectorXd mu = ToPerContact(a.friction, "friction", n);
  const Eigen::VectorXd fmax = ToPerContact(a.max_force, "max_force", n);
  const Eigen::VectorXd gamma = ToPerContact(a.torsional_friction, "torsional_friction", n);
  std::optional<Eigen::MatrixXd> t1;
  if (!a.tangents.is_none()) t1 = ToMatrix(a.tangents, "tangents", n, 3, "(n, 3) with n = len(positions)");
  auto labels = [n](const py::object& o, const char* name) {
    std::vector<std::string> out(static_cast<std::size_t>(n));
    if (o.is_none()) return out;
    out = o.cast<std::vector<std::string>>();
    GRASPQ_THROW_UNLESS(static_cast<Eigen::Index>(out.size()) == n, name, ": expected ", n,
                        " labels (one per contact), got ", out.size());
    return out;
  };
  const std::vector<std::string> fingers = labels(a.fingers, "fingers");
  const std::vector<std::string> links = labels(a.links, "links");
  quality::Grasp g;
  for (Eigen::Index i = 0; i < n; ++i) {
    quality::Contact c;
    c.p_WC = p.row(i).transpose();
    c.n_WC = nrm.row(i).transpose();
    if (t1) c.t1_WC = Eigen::Vector3d(t1->row(i).transpose());
    c.friction = mu[i];
    c.max_force = fmax[i];
    c.torsional_friction = gamma[i];
    c.model = a.soft_finger ? quality::ContactModel::kSoftFinger : quality::ContactModel::kHardFinger;
    c.finger = fingers[static_cast<std::size_t>(i)];
    c.link = links[static_cast<std::size_t>(i)];
    g.contacts.push_back(c);
  }
  if (!a.reference_point.is_none()) g.reference_point = ToVector3(a.reference_point, "reference_point");
  if (!a.torque_radius.is_none()) g.torque_radius = ToFinite(a.torque_radius, "torque_radius");
  g.force_bound = ParseName<ForceBound>(a.force_bound, "force_bound",
                                        {{"normal", ForceBound::kNormal}, {"magnitude", ForceBound::kMagnitude}});
  g.cone.model = ParseName<ConeModel>(a.cone, "cone", {{"linear", ConeModel::kLinear}, {"exact", ConeModel::kExact}});
  g.cone.edges = a.edges;
  if (!a.actuation.is_none()) {
    g.actuation = ToMatrix(a.actuation, "actuation", -1, n, "(n_a, n) with n = len(positions)");
  }
  if (!a.object_center_of_mass.is_none() || !a.object_surface_radius.is_none()) {
    GRASPQ_THROW_UNLESS(!a.object_center_of_mass.is_none() && !a.object_surface_radius.is_none(),
                        "object_center_of_mass and object_surface_radius: give both or neither");
    quality::ObjectSummary o;
    o.p_WCm = ToVector3(a.object_center_of_mass, "object_center_of_mass");
    o.surface_radius = ToFinite(a.object_surface_radius, "object_surface_radius");
    g.object = o;
  }
  g.Validate();
  return g;
}

quality::EpsilonOptions MakeEpsilonOptions(const py::object& relative_tolerance, int max_support_queries) {
  quality::EpsilonOptions o;
  if (!relative_tolerance.is_none()) o.relative_tolerance = ToFinite(relative_tolerance, "relative_tolerance");
  o.max_support_queries = max_support_queries;
  o.Validate();
  return o;
}

quality::EpsilonResult Epsilon(const quality::Grasp& g, const std::string& space,
                               const quality::EpsilonOptions& options) {
  const WrenchSpace s = ParseSpace(space);
  py::gil_scoped_release release;
  return quality::ComputeEpsilon(g, s, options);
}

/// The robustness model of contacts + hand Jacobian given as arrays (keyword arguments of pcr, pgr,
/// internal_forces). c and ρ default like Q_ε's (ResolveConventions), so that all measures of one
/// grasp use the same wrench scaling.
struct RobustnessArgs {
  GraspArgs grasp;
  py::object hand_jacobian = py::none(), joint_stiffness = py::none(), contact_stiffness = py::none(),
             synergies = py::none(), external_wrench = py::none();
  int activated_synergies = -1;
  double min_force = 0.0;
  bool limit_force_magnitude = true;
};

quality::RobustnessModel MakeRobustness(const RobustnessArgs& a) {
  const quality::Grasp g = MakeGrasp(a.grasp);
  const quality::WrenchConventions conv = quality::ResolveConventions(g);
  const Eigen::Index n = static_cast<Eigen::Index>(g.contacts.size());
  quality::RobustnessModel m;
  m.contacts = g.contacts;
  m.reference_point = conv.reference_point;
  m.torque_scale = conv.torque_radius;
  m.hand_jacobian = ToMatrix(a.hand_jacobian, "hand_jacobian", 3 * n, -1, "(3n, nq)");
  const Eigen::Index nq = m.hand_jacobian.cols();
  if (!a.joint_stiffness.is_none()) {
    const py::array js = py::array::ensure(a.joint_stiffness);
    if (js && js.ndim() == 0) {
      m.joint_stiffness = ToFinite(a.joint_stiffness, "joint_stiffness") * Eigen::MatrixXd::Identity(nq, nq);
    } else if (js && js.ndim() == 1) {
      m.joint_stiffness = ToVector(a.joint_stiffness, "joint_stiffness", nq, "(nq,)").asDiagonal();
    } else {
      m.joint_stiffness = ToMatrix(a.joint_stiffness, "joint_stiffness", nq, nq, "(nq, nq), (nq,) or a scalar");
    }
  }
  if (!a.contact_stiffness.is_none()) {
    const py::array ks = py::array::ensure(a.contact_stiffness);
    if (ks && ks.ndim() == 0) {
      const double k = ToFinite(a.contact_stiffness, "contact_stiffness");
      m.contact_stiffness = quality::ContactStiffness::Uniform(k, k);
    } else if (ks && ks.ndim() == 2 && ks.shape(1) == 2 && ks.shape(0) == n) {
      const Eigen::MatrixXd kk = ToMatrix(a.contact_stiffness, "contact_stiffness", n, 2, "(n, 2)");
      for (Eigen::Index i = 0; i < n; ++i) m.contact_stiffness.per_contact.emplace_back(kk(i, 0), kk(i, 1));
    } else {
      m.contact_stiffness = quality::ContactStiffness::Full(ToMatrix(
          a.contact_stiffness, "contact_stiffness", 3 * n, 3 * n, "(3n, 3n), (n, 2) [k_t, k_n] or a scalar"));
    }
  }
  if (!a.synergies.is_none()) m.synergies = ToMatrix(a.synergies, "synergies", nq, -1, "(nq, nz)");
  m.activated_synergies = a.activated_synergies;
  m.min_force = a.min_force;
  if (!a.external_wrench.is_none()) m.external_wrench = ToVector(a.external_wrench, "external_wrench", 6, "(6,)");
  m.limit_force_magnitude = a.limit_force_magnitude;
  m.Validate();
  return m;
}

quality::PcrOptions MakePcrOptions(const std::string& method, double bicchi_k) {
  quality::PcrOptions o;
  o.method = quality::ParsePcrMethod(method, "method");
  o.bicchi_k = bicchi_k;
  o.Validate();
  return o;
}

py::object Optional6(const std::optional<quality::Vector6d>& v) {
  if (!v) return py::none();
  return ToNumpy(Eigen::VectorXd(*v));
}

py::list MarginList(const std::vector<quality::Margin>& margins) {
  py::list out;
  for (const quality::Margin& k : margins) {
    py::dict d;
    d["contact"] = k.contact;
    d["kind"] = quality::MarginKindName(k.kind);
    d["value"] = k.value;
    d["weight"] = k.weight;
    out.append(d);
  }
  return out;
}

py::list StateList(const std::vector<quality::ContactState>& states) {
  py::list out;
  for (quality::ContactState s : states) out.append(quality::ContactStateName(s));
  return out;
}

void BindResults(py::module_& q) {
  py::class_<quality::WrenchConventions>(q, "Conventions",
      "The conventions a wrench-space result was computed with: reference point c (world frame, m), "
      "torque radius rho (m; wrench w = [f; (p - c) x f / rho], all components in N), force bound, "
      "friction-cone model.")
      .def_property_readonly("reference_point", [](const quality::WrenchConventions& c) { return ToNumpy(Eigen::VectorXd(c.reference_point)); },
                             "c, shape (3,), world frame [m].")
      .def_property_readonly("reference_point_source", [](const quality::WrenchConventions& c) { return std::string(quality::ToString(c.reference_point_source)); })
      .def_property_readonly("torque_radius", [](const quality::WrenchConventions& c) { return c.torque_radius; }, "rho [m].")
      .def_property_readonly("torque_radius_source", [](const quality::WrenchConventions& c) { return std::string(quality::ToString(c.torque_radius_source)); })
      .def_property_readonly("force_bound", [](const quality::WrenchConventions& c) { return std::string(quality::ToString(c.force_bound)); })
      .def_property_readonly("cone", [](const quality::WrenchConventions& c) { return std::string(quality::ToString(c.cone.model)); })
      .def_property_readonly("edges", [](const quality::WrenchConventions& c) { return c.cone.edges; })
      .def("to_dict", [](const quality::WrenchConventions& c) { return JsonToPython(app::ConventionsToJson(c)); },
           "The CLI's \"conventions\" object (apps/io/grasp_json.h ConventionsToJson).")
      .def("__repr__", [](const quality::WrenchConventions& c) { return app::ConventionsToJson(c).dump(); });

  py::class_<quality::EpsilonResult>(q, "EpsilonResult",
      "Ferrari-Canny Q_eps of one grasp wrench space (docs/measures.md). Wrench quantities are in N "
      "(moments divided by the torque radius); directions are unit 6-vectors [f; m/rho] in world axes.")
      .def_property_readonly("space", [](const quality::EpsilonResult& r) { return std::string(quality::ToString(r.space)); })
      .def_property_readonly("status", [](const quality::EpsilonResult& r) { return std::string(quality::ToString(r.status)); },
                             "'force_closure', 'not_force_closure', 'degenerate' or 'undecided'.")
      .def_property_readonly("force_closure", [](const quality::EpsilonResult& r) { return r.status == quality::EpsilonStatus::kForceClosure; })
      .def_readonly("converged", &quality::EpsilonResult::converged)
      .def_readonly("lower", &quality::EpsilonResult::lower, "Certified lower bound on Q [N].")
      .def_readonly("upper", &quality::EpsilonResult::upper, "Upper bound on Q [N].")
      .def_readonly("value", &quality::EpsilonResult::value, "Reported Q [N] (= lower; 0 without force closure).")
      .def_property_readonly("weakest_direction", [](const quality::EpsilonResult& r) { return ToNumpy(Eigen::VectorXd(r.weakest_direction)); },
                             "Unit direction u, shape (6,), world axes, along which the GWS comes closest to the origin.")
      .def_property_readonly("certificate", [](const quality::EpsilonResult& r) { return Optional6(r.certificate); },
                             "Not force closure / degenerate: unit u, shape (6,), with h(u) <= 0; else None.")
      .def_readonly("certificate_support", &quality::EpsilonResult::certificate_support)
      .def_readonly("zero_tolerance", &quality::EpsilonResult::zero_tolerance)
      .def_readonly("relative_tolerance", &quality::EpsilonResult::relative_tolerance)
      .def_readonly("rank", &quality::EpsilonResult::rank)
      .def_readonly("support_queries", &quality::EpsilonResult::support_queries)
      .def_readonly("hull_vertices", &quality::EpsilonResult::hull_vertices)
      .def_readonly("hull_facets", &quality::EpsilonResult::hull_facets)
      .def_readonly("hull_rebuilds", &quality::EpsilonResult::hull_rebuilds,
                    "Times qhull failed while growing the inner polytope and it was rebuilt (bounds stay certified).")
      .def_readonly("skipped_support_points", &quality::EpsilonResult::skipped_support_points)
      .def_readonly("seconds", &quality::EpsilonResult::seconds)
      .def_readonly("conventions", &quality::EpsilonResult::conventions)
      .def("to_dict", [](const quality::EpsilonResult& r) { return JsonToPython(app::QualityResultToJson(r)); },
           "The CLI's JSON object of this measure (graspq score: measures.Q_S/Q_F/Q_U).")
      .def("__repr__", [](const quality::EpsilonResult& r) {
        return internal::Concat("EpsilonResult(space='", quality::ToString(r.space), "', value=", r.value,
                                ", status='", quality::ToString(r.status), "')");
      });

  py::class_<quality::RealizableForces>(q, "RealizableForces",
      "Realizable normal forces from joint torque limits (Sec. III-C of the paper).")
      .def_property_readonly("max_normal_force", [](const quality::RealizableForces& r) { return ToNumpy(r.max_normal_force); },
                             "Shape (n,) [N]; inf where no joint limits the contact.")
      .def_readonly("limiting_joint", &quality::RealizableForces::limiting_joint, "Joint index per contact (-1: unlimited).")
      .def_readonly("finger_of_contact", &quality::RealizableForces::finger_of_contact)
      .def_readonly("fingers", &quality::RealizableForces::fingers);

  py::class_<quality::InternalForceBasis>(q, "InternalForceBasis",
      "Controllable internal forces E = N(G) and R(K J S) + R(K G^T) (Pozzi et al. 2017, eq. (20)).")
      .def_property_readonly("basis", [](const quality::InternalForceBasis& b) { return ToNumpy(b.basis); },
                             "Shape (3n, d), orthonormal columns, world components, contact-major [N].")
      .def_readonly("dimension", &quality::InternalForceBasis::dimension)
      .def_readonly("rank_grasp_matrix", &quality::InternalForceBasis::rank_grasp_matrix)
      .def_property_readonly("singular_values", [](const quality::InternalForceBasis& b) { return ToNumpy(b.singular_values); })
      .def_readonly("threshold", &quality::InternalForceBasis::threshold)
      .def("to_dict", [](const quality::InternalForceBasis& b) { return JsonToPython(app::InternalForcesToJson(b)); });

  py::class_<quality::PcrResult>(q, "PcrResult", "Potential contact robustness (Pozzi et al. 2017, eq. (18)).")
      .def_property_readonly("status", [](const quality::PcrResult& r) { return std::string(quality::PcrStatusName(r.status)); })
      .def_property_readonly("method", [](const quality::PcrResult& r) { return std::string(quality::PcrMethodName(r.method)); })
      .def_readonly("value", &quality::PcrResult::value, "exact: [N]; bicchi_cost: [N^2].")
      .def_readonly("min_margin", &quality::PcrResult::min_margin, "t* [N].")
      .def_readonly("sigma_max_right_inverse", &quality::PcrResult::sigma_max_right_inverse)
      .def_readonly("bicchi_cost", &quality::PcrResult::bicchi_cost)
      .def_readonly("internal_force_dimension", &quality::PcrResult::internal_force_dimension)
      .def_readonly("rank_grasp_matrix", &quality::PcrResult::rank_grasp_matrix)
      .def_property_readonly("force_world", [](const quality::PcrResult& r) { return ToNumpy(r.force_world); },
                             "Contact forces at the optimum, shape (3n,), world components [N].")
      .def_property_readonly("internal_force_world", [](const quality::PcrResult& r) { return ToNumpy(r.internal_force_world); })
      .def_property_readonly("margins", [](const quality::PcrResult& r) { return MarginList(r.margins); })
      .def_property_readonly("active", [](const quality::PcrResult& r) { return MarginList(r.active); })
      .def_property_readonly("states", [](const quality::PcrResult& r) { return StateList(r.states); });

  py::class_<quality::PgrResult>(q, "PgrResult", "Potential grasp robustness (Pozzi et al. 2017, eq. (19)).")
      .def_property_readonly("status", [](const quality::PgrResult& r) { return std::string(quality::PgrStatusName(r.status)); })
      .def_readonly("value", &quality::PgrResult::value)
      .def_property_readonly("best_combination", [](const quality::PgrResult& r) { return StateList(r.best_combination); })
      .def_readonly("best_index", &quality::PgrResult::best_index)
      .def_readonly("best", &quality::PgrResult::best)
      .def_readonly("total", &quality::PgrResult::total)
      .def_readonly("evaluated", &quality::PgrResult::evaluated)
      .def_readonly("pruned_rank", &quality::PgrResult::pruned_rank)
      .def_readonly("pruned_bound", &quality::PgrResult::pruned_bound)
      .def_readonly("unexplored", &quality::PgrResult::unexplored)
      .def_readonly("upper_bound", &quality::PgrResult::upper_bound)
      .def_readonly("seconds", &quality::PgrResult::seconds);
}

/// Keyword arguments shared by Grasp(), epsilon() and the robustness functions.
#define GRASPQ_GRASP_KWARGS                                                                       \
  py::arg("positions"), py::arg("normals"), py::kw_only(), py::arg("friction") = 0.5,            \
      py::arg("max_force") = 1.0, py::arg("torsional_friction") = 0.0,                            \
      py::arg("soft_finger") = false, py::arg("tangents") = py::none(),                           \
      py::arg("fingers") = py::none(), py::arg("links") = py::none(),                             \
      py::arg("reference_point") = py::none(), py::arg("torque_radius") = py::none(),             \
      py::arg("force_bound") = "normal", py::arg("cone") = "linear", py::arg("edges") = 8,        \
      py::arg("actuation") = py::none(), py::arg("object_center_of_mass") = py::none(),           \
      py::arg("object_surface_radius") = py::none()

GraspArgs Args(py::object positions, py::object normals, py::object friction, py::object max_force,
               py::object torsional_friction, bool soft_finger, py::object tangents,
               py::object fingers, py::object links, py::object reference_point,
               py::object torque_radius, std::string force_bound, std::string cone, int edges,
               py::object actuation, py::object com, py::object surface_radius) {
  GraspArgs a;
  a.positions = positions; a.normals = normals; a.friction = friction; a.max_force = max_force;
  a.torsional_friction = torsional_friction; a.soft_finger = soft_finger; a.tangents = tangents;
  a.fingers = fingers; a.links = links; a.reference_point = reference_point;
  a.torque_radius = torque_radius; a.force_bound = force_bound; a.cone = cone; a.edges = edges;
  a.actuation = actuation; a.object_center_of_mass = com; a.object_surface_radius = surface_radius;
  return a;
}

constexpr const char* kGraspArgsDoc = R"(
    positions: contact points p_WC, shape (n, 3), world frame [m].
    normals: inward contact normals n_WC (into the object), shape (n, 3), world frame (normalised here).
    friction: Coulomb mu >= 0, scalar or shape (n,).
    max_force: force bound f_max >= 0 [N], scalar or shape (n,); what it bounds: force_bound.
    torsional_friction: gamma >= 0 [m] of soft fingers, scalar or shape (n,).
    soft_finger: every contact is a soft finger (adds |tau_n| <= gamma f_n).
    tangents: first tangent t1 per contact, shape (n, 3), world frame (default: DefaultTangent(n)).
    fingers, links: one label per contact (carried to outputs; fingers group realizable forces).
    reference_point: c, shape (3,), world [m] (default: object centre of mass, else contact centroid).
    torque_radius: rho [m] (default: object surface radius, else the largest |p - c|).
    force_bound: 'normal' (f_n <= f_max) or 'magnitude' (|f| <= f_max).
    cone: 'linear' (edges-sided inscribed polygon) or 'exact' (circular cone).
    actuation: A, shape (n_a, n), entries >= 0 (actuator a gives at most A_aj f_max_j at contact j); needed for space 'U'.
    object_center_of_mass, object_surface_radius: what is known of the object (world [m]); both or neither.
  Raises ValueError (graspq.InputError) naming the argument for a wrong shape, dtype, NaN/inf or value.)";

}  // namespace

void BindQuality(py::module_& m) {
  py::module_ q = m.def_submodule("quality", "Grasp quality measures on contacts given as arrays.");
  BindResults(q);

  py::class_<PyGrasp>(m, "Grasp",
      "A grasp: contacts (world frame, SI units), reference point, torque radius, force bound, cone "
      "model, optional actuation matrix; optionally the robustness fields of the CLI's grasp JSON.")
      .def(py::init([](py::object positions, py::object normals, py::object friction, py::object max_force,
                       py::object torsional_friction, bool soft_finger, py::object tangents, py::object fingers,
                       py::object links, py::object reference_point, py::object torque_radius,
                       std::string force_bound, std::string cone, int edges, py::object actuation,
                       py::object com, py::object surface_radius) {
             PyGrasp g;
             g.parsed.grasp = MakeGrasp(Args(positions, normals, friction, max_force, torsional_friction,
                                             soft_finger, tangents, fingers, links, reference_point,
                                             torque_radius, force_bound, cone, edges, actuation, com,
                                             surface_radius));
             g.parsed.max_force_source.assign(g.parsed.grasp.contacts.size(), app::MaxForceSource::kFile);
             g.doc = app::GraspToJson(g.parsed.grasp);
             return g;
           }),
           GRASPQ_GRASP_KWARGS, (std::string("Builds a grasp from arrays.\n") + kGraspArgsDoc).c_str())
      .def_property_readonly("num_contacts", [](const PyGrasp& g) { return g.parsed.grasp.contacts.size(); })
      .def_property_readonly("positions", [](const PyGrasp& g) {
        Eigen::MatrixXd p(g.parsed.grasp.contacts.size(), 3);
        for (std::size_t i = 0; i < g.parsed.grasp.contacts.size(); ++i) p.row(i) = g.parsed.grasp.contacts[i].p_WC.transpose();
        return ToNumpy(p); }, "Contact points, shape (n, 3), world frame [m].")
      .def_property_readonly("normals", [](const PyGrasp& g) {
        Eigen::MatrixXd p(g.parsed.grasp.contacts.size(), 3);
        for (std::size_t i = 0; i < g.parsed.grasp.contacts.size(); ++i) p.row(i) = g.parsed.grasp.contacts[i].n_WC.transpose();
        return ToNumpy(p); }, "Inward normals, shape (n, 3), world frame.")
      .def_property_readonly("friction", [](const PyGrasp& g) {
        Eigen::VectorXd v(g.parsed.grasp.contacts.size());
        for (std::size_t i = 0; i < g.parsed.grasp.contacts.size(); ++i) v[i] = g.parsed.grasp.contacts[i].friction;
        return ToNumpy(v); }, "mu per contact, shape (n,).")
      .def_property_readonly("max_force", [](const PyGrasp& g) {
        Eigen::VectorXd v(g.parsed.grasp.contacts.size());
        for (std::size_t i = 0; i < g.parsed.grasp.contacts.size(); ++i) v[i] = g.parsed.grasp.contacts[i].max_force;
        return ToNumpy(v); }, "f_max per contact, shape (n,) [N].")
      .def_property_readonly("fingers", [](const PyGrasp& g) {
        std::vector<std::string> v; for (const auto& c : g.parsed.grasp.contacts) v.push_back(c.finger); return v; })
      .def_property_readonly("links", [](const PyGrasp& g) {
        std::vector<std::string> v; for (const auto& c : g.parsed.grasp.contacts) v.push_back(c.link); return v; })
      .def_property_readonly("actuation", [](const PyGrasp& g) -> py::object {
        if (!g.parsed.grasp.actuation) return py::none();
        return ToNumpy(*g.parsed.grasp.actuation); }, "A, shape (n_a, n), or None.")
      .def_property_readonly("conventions", [](const PyGrasp& g) { return quality::ResolveConventions(g.parsed.grasp); },
                             "The resolved conventions (reference point, torque radius, ...).")
      .def("epsilon", [](const PyGrasp& g, const std::string& space, py::object tol, int max_queries) {
             return Epsilon(g.parsed.grasp, space, MakeEpsilonOptions(tol, max_queries));
           }, py::arg("space") = "F", py::kw_only(), py::arg("relative_tolerance") = py::none(),
           py::arg("max_support_queries") = 20000,
           "Q_eps of GWS_space ('S', 'F' or 'U') by support-function queries; releases the GIL.");

  q.def("epsilon",
        [](py::object positions, py::object normals, py::object friction, py::object max_force,
           py::object torsional_friction, bool soft_finger, py::object tangents, py::object fingers,
           py::object links, py::object reference_point, py::object torque_radius,
           std::string force_bound, std::string cone, int edges, py::object actuation, py::object com,
           py::object surface_radius, const std::string& space, py::object tol, int max_queries) {
          const quality::Grasp g = MakeGrasp(Args(positions, normals, friction, max_force, torsional_friction,
                                                  soft_finger, tangents, fingers, links, reference_point,
                                                  torque_radius, force_bound, cone, edges, actuation, com,
                                                  surface_radius));
          return Epsilon(g, space, MakeEpsilonOptions(tol, max_queries));
        },
        GRASPQ_GRASP_KWARGS, py::arg("space") = "F", py::arg("relative_tolerance") = py::none(),
        py::arg("max_support_queries") = 20000,
        (std::string("Ferrari-Canny Q_eps of GWS_S, GWS_F or GWS_U (space 'S', 'F', 'U') by support-function\n"
                     "queries (graspq::quality::ComputeEpsilon). Returns an EpsilonResult (values in N).\n"
                     "Releases the GIL while computing.\n") + kGraspArgsDoc +
         "\n    relative_tolerance: stop when upper - lower <= tol * upper (default 1e-9 linear, 1e-6 exact)."
         "\n    max_support_queries: query budget (>= 1).").c_str());

  q.def("realizable_forces",
        [](py::object positions, py::object normals, py::object jacobians, py::object limits, py::object fingers) {
          GraspArgs a;
          a.positions = positions; a.normals = normals; a.fingers = fingers;
          const quality::Grasp g = MakeGrasp(a);
          const Eigen::Index n = static_cast<Eigen::Index>(g.contacts.size());
          const auto J = ToMatrixStack(jacobians, "jacobians", n, 3, -1, "(n, 3, nq)");
          const Eigen::VectorXd tau = [&] {
            const py::array arr = py::array_t<double, py::array::forcecast>::ensure(limits);
            // +inf is allowed for an unlimited joint: check the shape here, the values in the library.
            if (!arr || arr.ndim() != 1 || arr.shape(0) != J.front().cols()) {
              return ToVector(limits, "joint_torque_limits", J.front().cols(), "(nq,)");
            }
            Eigen::VectorXd v(arr.shape(0));
            const auto u = py::array_t<double>(arr).unchecked<1>();
            for (py::ssize_t i = 0; i < u.shape(0); ++i) v[i] = u(i);
            return v;
          }();
          py::gil_scoped_release release;
          return quality::ComputeRealizableForces(g.contacts, J, tau);
        },
        py::arg("positions"), py::arg("normals"), py::arg("jacobians"), py::arg("joint_torque_limits"),
        py::kw_only(), py::arg("fingers") = py::none(),
        "Realizable normal force per contact (the paper's Sec. III-C).\n"
        "    positions, normals: shape (n, 3), world frame [m].\n"
        "    jacobians: contact point Jacobians, shape (n, 3, nq), world components [m/rad].\n"
        "    joint_torque_limits: shape (nq,) [N m], > 0 (inf: unlimited).\n"
        "    fingers: one label per contact; contacts of one finger are scaled together.");

  auto robustness_args = [](py::object positions, py::object normals, py::object J, py::object friction,
                            py::object max_force, py::object reference_point, py::object torque_radius,
                            py::object joint_stiffness, py::object contact_stiffness, py::object synergies,
                            int activated, double min_force, py::object external_wrench, bool limit_fmax) {
    RobustnessArgs r;
    r.grasp.positions = positions; r.grasp.normals = normals; r.grasp.friction = friction;
    r.grasp.max_force = max_force; r.grasp.torsional_friction = py::float_(0.0);
    r.grasp.reference_point = reference_point; r.grasp.torque_radius = torque_radius;
    r.hand_jacobian = J; r.joint_stiffness = joint_stiffness; r.contact_stiffness = contact_stiffness;
    r.synergies = synergies; r.activated_synergies = activated; r.min_force = min_force;
    r.external_wrench = external_wrench; r.limit_force_magnitude = limit_fmax;
    return MakeRobustness(r);
  };
  static constexpr const char* kRobustDoc = R"(
    positions, normals: shape (n, 3), world frame [m] (normals inward).
    hand_jacobian: J, shape (3n, nq), world components, contact-major [m/rad].
    friction: mu, scalar or (n,). max_force: f_max [N] (bound on |f|), scalar or (n,).
    reference_point (3,), torque_radius [m]: default as for epsilon (contact centroid, largest |p - c|).
    joint_stiffness: Kq [N m/rad]: scalar, (nq,) diagonal or (nq, nq) SPD (default identity).
    contact_stiffness: Ks [N/m]: scalar, (n, 2) [k_t, k_n] per contact, or (3n, 3n) world SPD (default 1000).
    synergies: S, shape (nq, nz) (default: fully actuated). activated_synergies: first nz columns (-1: all).
    min_force: f_min [N]. external_wrench: (6,) [N, N m] about c, world axes.
    limit_force_magnitude: include d_max = f_max - |f|.)";
#define GRASPQ_ROBUST_KWARGS                                                                       \
  py::arg("positions"), py::arg("normals"), py::arg("hand_jacobian"), py::kw_only(),               \
      py::arg("friction") = 0.5, py::arg("max_force") = 1.0, py::arg("reference_point") = py::none(), \
      py::arg("torque_radius") = py::none(), py::arg("joint_stiffness") = py::none(),              \
      py::arg("contact_stiffness") = py::none(), py::arg("synergies") = py::none(),                \
      py::arg("activated_synergies") = -1, py::arg("min_force") = 0.0,                             \
      py::arg("external_wrench") = py::none(), py::arg("limit_force_magnitude") = true

  q.def("internal_forces",
        [robustness_args](py::object p, py::object n, py::object J, py::object mu, py::object fmax, py::object c,
                          py::object rho, py::object kq, py::object ks, py::object S, int nz, double fmin,
                          py::object w, bool lim) {
          const quality::RobustnessModel model = robustness_args(p, n, J, mu, fmax, c, rho, kq, ks, S, nz, fmin, w, lim);
          py::gil_scoped_release release;
          return quality::ComputeInternalForces(model);
        },
        GRASPQ_ROBUST_KWARGS,
        (std::string("Controllable internal forces of the all-sticking grasp (basis in world components).") + kRobustDoc).c_str());
  q.def("pcr",
        [robustness_args](py::object p, py::object n, py::object J, py::object mu, py::object fmax, py::object c,
                          py::object rho, py::object kq, py::object ks, py::object S, int nz, double fmin,
                          py::object w, bool lim, const std::string& method, double bicchi_k) {
          const quality::RobustnessModel model = robustness_args(p, n, J, mu, fmax, c, rho, kq, ks, S, nz, fmin, w, lim);
          const quality::PcrOptions options = MakePcrOptions(method, bicchi_k);
          py::gil_scoped_release release;
          return quality::ComputePcr(model, options);
        },
        GRASPQ_ROBUST_KWARGS, py::arg("method") = "exact", py::arg("bicchi_k") = 0.001,
        (std::string("PCR (eq. (18)) of the all-sticking grasp; method 'exact' or 'bicchi_cost'. Releases the GIL.") + kRobustDoc).c_str());
  q.def("pgr",
        [robustness_args](py::object p, py::object n, py::object J, py::object mu, py::object fmax, py::object c,
                          py::object rho, py::object kq, py::object ks, py::object S, int nz, double fmin,
                          py::object w, bool lim, const std::string& method, double bicchi_k,
                          std::int64_t max_evaluations, double time_limit, int threads,
                          const std::string& pgr_method) {
          const quality::RobustnessModel model = robustness_args(p, n, J, mu, fmax, c, rho, kq, ks, S, nz, fmin, w, lim);
          quality::PgrOptions options;
          options.pcr = MakePcrOptions(method, bicchi_k);
          options.method = quality::ParsePgrMethod(pgr_method, "pgr_method");
          options.max_evaluations = max_evaluations;
          options.time_limit_seconds = time_limit;
          options.threads = threads;
          options.Validate();
          py::gil_scoped_release release;
          return quality::ComputePgr(model, options);
        },
        GRASPQ_ROBUST_KWARGS, py::arg("method") = "exact", py::arg("bicchi_k") = 0.001,
        py::arg("max_evaluations") = 0, py::arg("time_limit") = 0.0, py::arg("threads") = 1,
        py::arg("pgr_method") = "graspq",
        (std::string("PGR (eq. (19)): best PCR over the 3^n contact-state combinations. Releases the GIL.") + kRobustDoc +
         "\n    max_evaluations (0: no limit), time_limit [s] (0: none), threads: worker threads."
         "\n    pgr_method: 'graspq' (default) or 'syngrasp' (the SynGrasp toolbox's BruteForcePGR, reproduced;"
         " docs/robustness.md 'PGR methods').").c_str());
}

}  // namespace graspq::python
