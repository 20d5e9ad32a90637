// graspq.plan: the planner (graspq::planner::PlanGrasps) from Python, with the CLI's options
// (apps/commands/plan_request.h) and the CLI's JSON document (apps/io/plan_json.h), so that
// `graspq.plan(...).to_json()` is the document `graspq plan` prints for the same arguments.
#include <memory>
#include <string>
#include <vector>

#include <pybind11/stl.h>

#include "bindings.h"
#include "commands/plan_request.h"
#include "commands/tool_frame.h"
#include "convert.h"
#include "graspq/common/error.h"
#include "graspq/planner/planner.h"
#include "io/plan_json.h"
#include "io/result_scene.h"

namespace graspq::python {
namespace {

/// A finished planning run: the models it used (shared), its options and scene, the result and its
/// JSON document.
struct PyPlanResult {
  PyHand hand;
  PyObject object;
  planner::PlanningScene scene;
  planner::PlannerOptions options;
  std::shared_ptr<const planner::PlanResult> result;
  nlohmann::json doc;
};

/// One planned grasp as Python sees it (index into its run).
struct PyPlannedGrasp {
  std::shared_ptr<const PyPlanResult> run;
  std::size_t index = 0;
  const planner::PlannedGrasp& Get() const { return run->result->grasps[index]; }
  const nlohmann::json& Doc() const { return run->doc["grasps"][index]; }
};

py::array_t<double> PoseMatrix(const Eigen::Isometry3d& X) { return ToNumpy(Eigen::MatrixXd(X.matrix())); }

std::shared_ptr<PyPlanResult> Plan(const PyHand& hand, const PyObject& object, const app::PlanRequest& request) {
  GRASPQ_THROW_UNLESS(hand.model != nullptr, "plan: hand is not loaded");
  GRASPQ_THROW_UNLESS(object.model != nullptr, "plan: object is not loaded");
  auto run = std::make_shared<PyPlanResult>();
  run->hand = hand;
  run->object = object;
  run->scene = app::MakePlanningScene(*object.model, request);
  run->options = app::MakePlannerOptions(request);
  {
    py::gil_scoped_release release;
    run->result = std::make_shared<const planner::PlanResult>(
        planner::PlanGrasps(*hand.model, *object.model, run->scene, run->options, {}));
    const app::PlanJsonInput input{*hand.model, *object.model, run->scene, run->options, *run->result,
                                   hand.urdf, object.path};
    run->doc = app::PlanResultToJson(input);
    std::vector<Eigen::Isometry3d> wrists;
    std::vector<Eigen::VectorXd> joints;
    for (const auto& g : run->result->grasps) {
      wrists.push_back(g.X_WH);
      joints.push_back(g.q);
    }
    app::AddPoseConventions(*hand.model, nullptr, wrists, joints, &run->doc);
  }
  return run;
}

void BindPlannedGrasp(py::module_& m) {
  py::class_<PyPlannedGrasp>(m, "PlannedGrasp",
                             "One grasp of a plan() result (world frame W, SI units). Its `grasp` is the "
                             "scoreable contact set that Grasp.score() / `graspq score` re-score identically.")
      .def_property_readonly("rank", [](const PyPlannedGrasp& g) { return g.Get().rank; }, "1 = best.")
      .def_property_readonly("score", [](const PyPlannedGrasp& g) { return g.Get().score; },
                             "Objective value (the run's objective) [N for Q_*].")
      .def_property_readonly("force_closure", [](const PyPlannedGrasp& g) { return g.Get().force_closure; })
      .def_property_readonly("refined", [](const PyPlannedGrasp& g) { return g.Get().refined; })
      .def_property_readonly("wrist_pose", [](const PyPlannedGrasp& g) { return PoseMatrix(g.Get().X_WH); },
                             "(4, 4) X_WH: pose of the hand root frame H in W.")
      .def_property_readonly("pregrasp_pose", [](const PyPlannedGrasp& g) { return PoseMatrix(g.Get().sample.X_WH); },
                             "(4, 4) the sampled wrist pose before closing.")
      .def_property_readonly("q", [](const PyPlannedGrasp& g) { return ToNumpy(g.Get().q); },
                             "(nq,) joint values after closing [rad | m], in Hand.joint_names order.")
      .def_property_readonly("q_preshape", [](const PyPlannedGrasp& g) { return ToNumpy(g.Get().q_preshape); },
                             "(nq,) pre-shape joint values.")
      .def_property_readonly("activation", [](const PyPlannedGrasp& g) { return ToNumpy(g.Get().sample.activation); },
                             "Pre-shape activation (synergy or actuator coordinates).")
      .def_property_readonly("contact_points", [](const PyPlannedGrasp& g) {
             Eigen::MatrixXd p(static_cast<Eigen::Index>(g.Get().contacts.size()), 3);
             for (std::size_t i = 0; i < g.Get().contacts.size(); ++i) p.row(static_cast<Eigen::Index>(i)) = g.Get().contacts[i].p_W.transpose();
             return ToNumpy(p);
           }, "(n, 3) contact points on the object surface in W [m].")
      .def_property_readonly("contact_normals", [](const PyPlannedGrasp& g) {
             Eigen::MatrixXd n(static_cast<Eigen::Index>(g.Get().contacts.size()), 3);
             for (std::size_t i = 0; i < g.Get().contacts.size(); ++i) n.row(static_cast<Eigen::Index>(i)) = g.Get().contacts[i].n_W.transpose();
             return ToNumpy(n);
           }, "(n, 3) inward unit normals (into the object) in W.")
      .def_property_readonly("contact_links", [](const PyPlannedGrasp& g) {
             std::vector<std::string> names;
             for (const auto& c : g.Get().contacts) names.push_back(g.run->hand.model->links[static_cast<std::size_t>(c.link)].name);
             return names;
           }, "Hand link of each contact.")
      .def_property_readonly("measures", [](const PyPlannedGrasp& g) { return JsonToPython(g.Doc()["measures"]); },
                             "Q_S, Q_F, Q_U (+ PCR, PGR) as in the CLI's document.")
      .def_property_readonly("grasp", [](const PyPlannedGrasp& g) {
             return GraspFromDocument(g.Doc()["grasp"], "plan grasp " + std::to_string(g.Get().rank));
           }, "The scoreable Grasp (the document's `grasp` field).")
      .def("to_dict", [](const PyPlannedGrasp& g) { return JsonToPython(g.Doc()); },
           "This grasp's entry of the plan document.")
      .def("__repr__", [](const PyPlannedGrasp& g) {
        return "<graspq.PlannedGrasp rank " + std::to_string(g.Get().rank) + ", score " + std::to_string(g.Get().score) +
               ", " + std::to_string(g.Get().contacts.size()) + " contacts>";
      });
}

void BindPlanResult(py::module_& m) {
  py::class_<PyPlanResult, std::shared_ptr<PyPlanResult>>(m, "PlanResult",
                                                          "The result of plan(): grasps best first and the run's summary.")
      .def_property_readonly("status", [](const PyPlanResult& r) { return planner::PlanStatusName(r.result->status); },
                             "'success', 'partial' or 'no_grasp_found'.")
      .def_property_readonly("message", [](const PyPlanResult& r) { return r.doc["message"].get<std::string>(); })
      .def_property_readonly("grasps", [](const std::shared_ptr<PyPlanResult>& r) {
             std::vector<PyPlannedGrasp> v;
             for (std::size_t i = 0; i < r->result->grasps.size(); ++i) v.push_back(PyPlannedGrasp{r, i});
             return v;
           }, "PlannedGrasp list, best first.")
      .def_property_readonly("summary", [](const PyPlanResult& r) { return JsonToPython(r.doc["summary"]); },
                             "Counters and timings (the document's `summary`).")
      .def("to_dict", [](const PyPlanResult& r) { return JsonToPython(r.doc); }, "The CLI's plan document as a dict.")
      .def("to_json", [](const PyPlanResult& r) { return r.doc.dump(2) + "\n"; },
           "The document `graspq plan` prints for the same arguments (docs/planner.md).")
      .def("write_scene", [](const PyPlanResult& r, const std::string& path) {
             GRASPQ_THROW_UNLESS(!r.doc["grasps"].empty(), "write_scene: the plan has no grasp to draw");
             app::CheckSceneFileName(path, "write_scene");
             py::gil_scoped_release release;
             const auto count = static_cast<int>(r.doc["grasps"].size());
             app::WriteSceneFile(path,
                                 app::PlanSceneInput(r.doc, *r.hand.model, *r.object.model,
                                                     app::SelectGrasps("all", count, "plan"), false, "plan"),
                                 "graspq plan: " + r.hand.model->name + " on " + r.object.path, "graspq.plan");
           }, py::arg("path"),
           "Writes every grasp as a glTF scene (path.glb) or a self-contained viewer page (path.html), as "
           "`graspq plan --scene` does.");
}

}  // namespace

void BindPlanner(py::module_& m) {
  BindPlannedGrasp(m);
  BindPlanResult(m);
  const app::PlanRequest d;
  m.def("plan", [](const PyHand& hand, const PyObject& object, const std::string& objective, int grasps, double time,
                   int samples, std::uint64_t seed, int threads, double friction, const std::string& force_limits, double uncertainty,
                   double normal_uncertainty, double object_translation_uncertainty,
                   double object_rotation_uncertainty, bool table,
                   double table_height,
                   bool refine, bool approach, const std::string& preshape, int synergies,
                   const std::string& statics_actuation, const std::string& placement,
                   const std::string& adaptive_closing, double opposition_ratio, double local_search) {
          app::PlanRequest r;
          r.objective = objective;
          r.grasps = grasps;
          r.time = time;
          r.samples = samples;
          r.seed = seed;
          r.threads = threads;
          r.friction = friction;
          r.force_limits = force_limits;
          r.uncertainty_position = uncertainty;
          r.uncertainty_normal_angle = normal_uncertainty;
          r.uncertainty_object_translation = object_translation_uncertainty;
          r.uncertainty_object_rotation = object_rotation_uncertainty;
          r.table = table;
          r.table_height = table_height;
          r.refine = refine;
          r.approach = approach;
          r.preshape = preshape;
          r.synergies = synergies;
          r.statics_actuation = statics_actuation;
          r.placement = placement;
          r.adaptive_closing = adaptive_closing;
          r.opposition_ratio = opposition_ratio;
          r.local_search = local_search;
          return Plan(hand, object, r);
        },
        py::arg("hand"), py::arg("object"), py::kw_only(), py::arg("objective") = d.objective,
        py::arg("grasps") = d.grasps, py::arg("time") = d.time, py::arg("samples") = d.samples,
        py::arg("seed") = d.seed, py::arg("threads") = d.threads, py::arg("friction") = d.friction, py::arg("force_limits") = d.force_limits,
        py::arg("uncertainty") = d.uncertainty_position, py::arg("normal_uncertainty") = d.uncertainty_normal_angle,
        py::arg("object_translation_uncertainty") = d.uncertainty_object_translation,
        py::arg("object_rotation_uncertainty") = d.uncertainty_object_rotation,
        py::arg("table") = d.table, py::arg("table_height") = d.table_height, py::arg("refine") = d.refine,
        py::arg("approach") = d.approach, py::arg("preshape") = d.preshape, py::arg("synergies") = d.synergies,
        py::arg("statics_actuation") = d.statics_actuation, py::arg("placement") = d.placement,
        py::arg("adaptive_closing") = d.adaptive_closing, py::arg("opposition_ratio") = d.opposition_ratio,
        py::arg("local_search") = d.local_search,
        "Plans grasps of `object` with `hand` as `graspq plan` does (same defaults, same seed -> same grasps): "
        "objective qu|qf|qs|pcr|pgr|fc_pgr|robust_qu, grasps to return, time budget [s], sample budget, seed, threads "
        "(0 = all cores), friction, force_limits (paper|statics), uncertainty [m] and normal_uncertainty [rad] (robust_qu), object_translation_uncertainty [m] and object_rotation_uncertainty [rad] (robust_qu: the object's pose error), table (the object rests on a table top at table_height [m]; False: at the "
        "origin), refine (NLopt), approach (OMPL check), preshape (auto|actuators|<synergy basis>), synergies "
        "(nz), statics_actuation (hand|synergies: what drives the hand under force_limits statics), placement "
        "(clearance|retreat: how sampled pre-grasps are made collision-free), adaptive_closing (block_link|quasi_static: "
        "how an adaptive finger closes once a link touches), opposition_ratio (share of surface samples drawn as antipodal "
        "pairs the open fingers span), local_search (share of candidates drawn near the best grasps so far). Releases the GIL. Raises ValueError for invalid options.");
}

}  // namespace graspq::python
