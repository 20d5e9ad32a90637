// graspq.Object: a rigid object from a mesh file (graspq::objects): mass properties, torque radius,
// closest point and signed distance, surface sampling. All in the object frame O, metres.
#include <memory>

#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "graspq/common/error.h"
#include "graspq/objects/object_model.h"

namespace graspq::python {
namespace {

using objects::ObjectModel;

}  // namespace

void BindObjects(py::module_& m) {
  py::class_<PyObject>(m, "Object", "A rigid object (closed triangle mesh) in its frame O, SI units; immutable.")
      .def_static("load", [](const std::string& path, double scale, bool repair, bool check_self_intersections,
                             bool allow_self_intersections, double density, double mass) {
             objects::LoadOptions o;
             o.scale = scale;
             o.repair.mode = repair ? objects::RepairMode::kAuto : objects::RepairMode::kNone;
             o.repair.check_self_intersections = check_self_intersections;
             o.repair.allow_self_intersections = allow_self_intersections;
             o.mass.density = density;
             o.mass.mass = mass;
             o.Validate();
             py::gil_scoped_release release;
             return PyObject{std::make_shared<const ObjectModel>(objects::LoadObject(path, o)), path};
           }, py::arg("path"), py::kw_only(), py::arg("scale") = 1.0, py::arg("repair") = true,
           py::arg("check_self_intersections") = true, py::arg("allow_self_intersections") = false,
           py::arg("density") = 1000.0, py::arg("mass") = 0.0,
           "Loads a mesh (OBJ, STL, OFF, PLY). scale: file units -> m. repair: the library's RepairOptions "
           "(repair True: auto, repaired or alpha-wrapped; False: strict; self-intersection check, allow self-intersections); density [kg/m^3] or mass [kg] "
           "(> 0 overrides density). Raises ValueError naming the file and the problem.")
      .def_property_readonly("name", [](const PyObject& o) { return o.model->name(); })
      .def_property_readonly("triangle_count", [](const PyObject& o) { return o.model->triangle_count(); })
      .def_property_readonly("volume", [](const PyObject& o) { return o.model->mass_properties().volume; }, "[m^3]")
      .def_property_readonly("mass", [](const PyObject& o) { return o.model->mass_properties().mass; }, "[kg]")
      .def_property_readonly("density", [](const PyObject& o) { return o.model->mass_properties().density; }, "[kg/m^3]")
      .def_property_readonly("center_of_mass", [](const PyObject& o) { return ToNumpy(Eigen::VectorXd(o.model->mass_properties().p_OCm)); },
                             "p_OCm (3,), frame O [m].")
      .def_property_readonly("inertia", [](const PyObject& o) { return ToNumpy(Eigen::MatrixXd(o.model->mass_properties().I_Cm_O)); },
                             "I_Cm_O (3, 3): about the centre of mass, expressed in O [kg m^2].")
      .def_property_readonly("principal_moments", [](const PyObject& o) { return ToNumpy(Eigen::VectorXd(o.model->mass_properties().principal_moments)); },
                             "(3,) ascending [kg m^2].")
      .def_property_readonly("principal_axes", [](const PyObject& o) { return ToNumpy(Eigen::MatrixXd(o.model->mass_properties().R_OP)); },
                             "R_OP (3, 3): columns are the principal axes in O.")
      .def_property_readonly("torque_radius", [](const PyObject& o) { return o.model->torque_radius(); },
                             "rho [m]: largest distance from the centre of mass to the surface.")
      .def_property_readonly("surface_area", [](const PyObject& o) { return o.model->surface_area(); }, "[m^2]")
      .def_property_readonly("bounding_box", [](const PyObject& o) {
        Eigen::MatrixXd b(2, 3);
        b.row(0) = o.model->bounding_box().min().transpose();
        b.row(1) = o.model->bounding_box().max().transpose();
        return ToNumpy(b); }, "(2, 3): [min; max] corners in O [m].")
      .def("closest_point", [](const PyObject& o, py::object points) {
             const Eigen::MatrixXd p = ToMatrix(points, "points_O", -1, 3, "(k, 3)");
             Eigen::MatrixXd s(p.rows(), 3), n(p.rows(), 3);
             Eigen::VectorXd d(p.rows());
             {
               py::gil_scoped_release release;
               for (Eigen::Index i = 0; i < p.rows(); ++i) {
                 const objects::SurfacePoint q = o.model->ClosestPoint(p.row(i).transpose());
                 s.row(i) = q.p_OS.transpose();
                 n.row(i) = q.n_O.transpose();
                 d[i] = q.signed_distance;
               }
             }
             return py::make_tuple(ToNumpy(s), ToNumpy(n), ToNumpy(d));
           }, py::arg("points_O"),
           "For query points (k, 3) in O [m]: (closest surface points (k, 3), outward unit normals (k, 3), "
           "signed distances (k,) [m], negative inside).")
      .def("signed_distance", [](const PyObject& o, py::object points) {
             const Eigen::MatrixXd p = ToMatrix(points, "points_O", -1, 3, "(k, 3)");
             Eigen::VectorXd d(p.rows());
             {
               py::gil_scoped_release release;
               for (Eigen::Index i = 0; i < p.rows(); ++i) d[i] = o.model->SignedDistance(p.row(i).transpose());
             }
             return ToNumpy(d);
           }, py::arg("points_O"), "Signed distances (k,) [m] of query points (k, 3) in O; negative inside.")
      .def("sample_surface", [](const PyObject& o, int n, std::uint64_t seed) {
             const objects::SurfaceSamples s = o.model->SampleSurface(n, seed);
             Eigen::MatrixXd p(static_cast<Eigen::Index>(s.p_OS.size()), 3), nn(p.rows(), 3);
             for (Eigen::Index i = 0; i < p.rows(); ++i) {
               p.row(i) = s.p_OS[static_cast<std::size_t>(i)].transpose();
               nn.row(i) = s.n_O[static_cast<std::size_t>(i)].transpose();
             }
             return py::make_tuple(ToNumpy(p), ToNumpy(nn));
           }, py::arg("n"), py::arg("seed"),
           "n points uniform over the surface area and their outward normals, both (n, 3) in O; deterministic in seed.");
}

}  // namespace graspq::python
