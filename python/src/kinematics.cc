// graspq.Hand: a hand model loaded from URDF (+ actuation sidecar), with forward kinematics, point and
// hand Jacobians, the actuation matrix of GWS_U and the synergy bases (graspq::kinematics).
#include <memory>

#include <Eigen/Geometry>
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "graspq/common/error.h"
#include "graspq/kinematics/actuation.h"
#include "graspq/kinematics/forward_kinematics.h"
#include "graspq/kinematics/jacobian.h"
#include "graspq/kinematics/synergy.h"
#include "graspq/kinematics/urdf_loader.h"

namespace graspq::python {
namespace {

using kinematics::HandModel;

Eigen::Isometry3d ToPose(py::handle obj, const char* name) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (obj.is_none()) return X;
  const Eigen::MatrixXd m = ToMatrix(obj, name, 4, 4, "(4, 4) homogeneous transform");
  X.matrix() = m;
  GRASPQ_THROW_UNLESS(m.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1)), name,
                      ": last row must be [0, 0, 0, 1]");
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  GRASPQ_THROW_UNLESS((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-9 && R.determinant() > 0.0,
                      name, ": the rotation block is not a rotation matrix");
  return X;
}

int LinkOf(const HandModel& model, py::handle link) {
  if (py::isinstance<py::str>(link)) return model.LinkIndex(link.cast<std::string>());
  const int i = link.cast<int>();
  GRASPQ_THROW_UNLESS(i >= 0 && i < static_cast<int>(model.links.size()), "link: index ", i,
                      " out of range [0, ", model.links.size(), ")");
  return i;
}

std::vector<int> LinksOf(const HandModel& model, py::handle links) {
  std::vector<int> out;
  for (auto l : links) out.push_back(LinkOf(model, l));
  return out;
}

Eigen::VectorXd JointVector(const HandModel& model, py::handle q) {
  const std::string shape = internal::Concat("(", model.nq(), ",)");
  return ToVector(q, "q", model.nq(), shape.c_str());
}

kinematics::LinkPoses Fk(const HandModel& model, py::handle q, py::handle X_WH) {
  const Eigen::VectorXd qv = JointVector(model, q);
  const Eigen::Isometry3d X = ToPose(X_WH, "X_WH");
  return kinematics::ForwardKinematics(model, X, qv);
}

}  // namespace

void BindKinematics(py::module_& m) {
  py::class_<PyHand>(m, "Hand", "A hand model (URDF + actuation sidecar): immutable; SI units (m, rad).")
      .def_static("load", [](const std::string& urdf, py::object sidecar) {
             kinematics::LoadOptions o;
             if (!sidecar.is_none()) o.sidecar_path = sidecar.cast<std::string>();
             py::gil_scoped_release release;
             return PyHand{std::make_shared<const HandModel>(kinematics::LoadHand(urdf, o)), urdf};
           }, py::arg("urdf"), py::arg("sidecar") = py::none(),
           "Loads a URDF and its actuation sidecar (default: <stem>.actuation.yaml/json beside it). "
           "Raises ValueError naming the file and element for invalid input.")
      .def_property_readonly("name", [](const PyHand& h) { return h.model->name; })
      .def_property_readonly("nq", [](const PyHand& h) { return h.model->nq(); }, "Independent joint coordinates.")
      .def_property_readonly("na", [](const PyHand& h) { return h.model->na(); }, "Actuators.")
      .def_property_readonly("link_names", [](const PyHand& h) {
        std::vector<std::string> v; for (const auto& l : h.model->links) v.push_back(l.name); return v; },
        "Link names; index i is link i of fk().")
      .def_property_readonly("joint_names", [](const PyHand& h) {
        std::vector<std::string> v; for (int k = 0; k < h.model->nq(); ++k) v.push_back(h.model->QName(k)); return v; },
        "Names of the nq independent coordinates, in q order.")
      .def_property_readonly("actuator_names", [](const PyHand& h) {
        std::vector<std::string> v; for (const auto& a : h.model->actuators) v.push_back(a.name); return v; })
      .def_property_readonly("finger_names", [](const PyHand& h) {
        std::vector<std::string> v; for (const auto& f : h.model->fingers) v.push_back(f.name); return v; })
      .def_property_readonly("lower_limits", [](const PyHand& h) { return ToNumpy(kinematics::LowerLimits(*h.model)); }, "(nq,) [rad | m].")
      .def_property_readonly("upper_limits", [](const PyHand& h) { return ToNumpy(kinematics::UpperLimits(*h.model)); }, "(nq,) [rad | m].")
      .def_property_readonly("open_posture", [](const PyHand& h) { return ToNumpy(h.model->open_posture); }, "(nq,) [rad | m].")
      .def_property_readonly("joint_stiffness", [](const PyHand& h) { return ToNumpy(h.model->joint_stiffness); }, "(nq,) Kq diagonal [N m/rad].")
      .def("fk", [](const PyHand& h, py::object q, py::object X_WH) {
             const kinematics::LinkPoses X = Fk(*h.model, q, X_WH);
             py::array_t<double> out({static_cast<py::ssize_t>(X.size()), py::ssize_t{4}, py::ssize_t{4}});
             auto w = out.mutable_unchecked<3>();
             for (std::size_t l = 0; l < X.size(); ++l) {
               for (int i = 0; i < 4; ++i) for (int j = 0; j < 4; ++j) w(l, i, j) = X[l].matrix()(i, j);
             }
             return out;
           }, py::arg("q"), py::arg("X_WH") = py::none(),
           "Link poses X_WL, shape (n_links, 4, 4), world frame [m], for joint vector q (nq,) and wrist "
           "pose X_WH (4, 4) (default identity: world = hand frame H).")
      .def("point_jacobian", [](const PyHand& h, py::object link, py::object p_W, py::object q, py::object X_WH) {
             const int l = LinkOf(*h.model, link);
             const Eigen::Vector3d p = ToVector3(p_W, "p_W");
             const kinematics::LinkPoses X = Fk(*h.model, q, X_WH);
             return ToNumpy(Eigen::MatrixXd(kinematics::PointJacobian(*h.model, X, l, p)));
           }, py::arg("link"), py::arg("p_W"), py::arg("q"), py::arg("X_WH") = py::none(),
           "Translational Jacobian (3, nq) [m/rad] of the world point p_W (3,) attached to `link` (name or "
           "index) at posture q: dp_W/dt = J dq/dt, world components.")
      .def("hand_jacobian", [](const PyHand& h, py::object links, py::object points_W, py::object q, py::object X_WH) {
             const std::vector<int> l = LinksOf(*h.model, links);
             const Eigen::MatrixXd p = ToMatrix(points_W, "points_W", static_cast<Eigen::Index>(l.size()), 3, "(n, 3) with n = len(links)");
             const kinematics::LinkPoses X = Fk(*h.model, q, X_WH);
             std::vector<kinematics::WorldLinkPoint> c;
             for (std::size_t i = 0; i < l.size(); ++i) c.push_back({l[i], p.row(static_cast<Eigen::Index>(i)).transpose()});
             return ToNumpy(kinematics::HandJacobian(*h.model, X, c));
           }, py::arg("links"), py::arg("points_W"), py::arg("q"), py::arg("X_WH") = py::none(),
           "Stacked hand Jacobian (3n, nq) [m/rad], contact-major, world components, of contacts at world "
           "points points_W (n, 3) attached to links (n names or indices), at posture q.")
      .def("actuation_matrix", [](const PyHand& h, py::object links) {
             return ToNumpy(kinematics::ActuationMatrix(*h.model, LinksOf(*h.model, links)));
           }, py::arg("links"),
           "Actuation matrix A of GWS_U (n_groups, n) for contacts on `links` (names or indices): contacts "
           "moved by the same actuators share one force budget (kinematics::ActuationMatrix).")
      .def("finger_labels", [](const PyHand& h, py::object links) {
             return kinematics::ContactFingerLabels(*h.model, LinksOf(*h.model, links));
           }, py::arg("links"), "Finger name of each contact link ('' for the palm).")
      .def("actuation_synergy_matrix", [](const PyHand& h) { return ToNumpy(kinematics::ActuationSynergyMatrix(*h.model)); },
           "S of the actuators (nq, na): dq = S du.")
      .def_property_readonly("synergy_names", [](const PyHand& h) {
        std::vector<std::string> v; for (const auto& s : h.model->synergies) v.push_back(s.name); return v; })
      .def("synergy_matrix", [](const PyHand& h, const std::string& name, py::object nz) {
             const int n = nz.is_none() ? static_cast<int>(h.model->Synergy(name).S.cols()) : nz.cast<int>();
             return ToNumpy(kinematics::SynergyMatrix(*h.model, name, n));
           }, py::arg("name"), py::arg("nz") = py::none(),
           "The first nz columns (nq, nz) of the synergy basis `name` (None: all; kinematics::SynergyMatrix).")
      .def("synergy_reference_posture", [](const PyHand& h, const std::string& name) {
             return ToNumpy(h.model->Synergy(name).q0);
           }, py::arg("name"), "q0 (nq,) of the synergy basis `name`: q = q0 + S z.");
}

}  // namespace graspq::python
