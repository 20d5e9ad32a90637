// The CLI's grasp JSON format for Python (apps/io/grasp_json.h): Grasp.from_json / load / to_json,
// and Grasp.score, which computes the measures of `graspq score` with the same library calls and
// the same JSON serialisers (apps/io/grasp_json.h, apps/io/robustness_json.h).
#include <pybind11/stl.h>

#include "bindings.h"
#include "convert.h"
#include "graspq/common/error.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/wrench_space.h"
#include "io/output.h"
#include "io/robustness_json.h"

namespace graspq::python {
namespace {

using nlohmann::json;

}  // namespace

PyGrasp GraspFromDocument(const json& doc, const std::string& source) {
  PyGrasp g;
  app::GraspParseOptions options;
  options.extra_fields = app::RobustnessFieldNames();
  g.parsed = app::ParseGraspDocument(doc, source, options);
  g.doc = doc;
  g.source = source;
  return g;
}

namespace {

/// JSON text or a dict / list.
json ToJsonDocument(py::handle obj, const std::string& source) {
  if (py::isinstance<py::str>(obj)) return app::ParseJsonText(obj.cast<std::string>(), source);
  return PythonToJson(obj, source);
}

/// The grasp in the CLI's input format: GraspToJson plus the document's robustness fields (which
/// are in the file's length unit, so they are carried over only from a file in metres).
json GraspDocument(const PyGrasp& g) {
  json out = app::GraspToJson(g.parsed.grasp);
  bool has_robustness = false;
  for (const std::string& key : app::RobustnessFieldNames()) {
    if (g.doc.is_object() && g.doc.contains(key)) {
      out[key] = g.doc[key];
      has_robustness = true;
    }
  }
  GRASPQ_THROW_UNLESS(!has_robustness || g.parsed.length_to_m == 1.0, g.source,
                      ": to_json: the robustness fields are in the file's length unit (",
                      g.parsed.length_to_m, " m); only grasps read in metres can be written back with them");
  return out;
}

/// What `graspq score` prints under "measures", "internal_forces", "conventions" and "contacts"
/// (apps/commands/score.cc BuildDocument, without the CLI's overrides).
json Score(const PyGrasp& g, py::object tolerance, int max_queries, const std::string& pcr_method,
           bool pgr, std::int64_t pgr_max_evaluations, double pgr_time_limit, int threads) {
  quality::EpsilonOptions options;
  if (!tolerance.is_none()) options.relative_tolerance = ToFinite(tolerance, "relative_tolerance");
  options.max_support_queries = max_queries;
  options.Validate();
  app::RobustnessCliOptions cli;
  cli.pcr_method = pcr_method;
  cli.no_pgr = !pgr;
  cli.pgr_max_evaluations = pgr_max_evaluations;
  cli.pgr_time_limit_s = pgr_time_limit;
  cli.threads = threads;
  py::gil_scoped_release release;
  const quality::Grasp& grasp = g.parsed.grasp;
  const quality::WrenchConventions conventions = quality::ResolveConventions(grasp);
  json out;
  json& measures = out["measures"] = json::object();
  std::vector<quality::WrenchSpace> spaces{quality::WrenchSpace::kS, quality::WrenchSpace::kF};
  if (grasp.actuation) spaces.insert(spaces.begin() + 1, quality::WrenchSpace::kU);
  for (quality::WrenchSpace space : spaces) {
    measures[quality::MeasureName(space)] =
        app::QualityResultToJson(quality::ComputeEpsilon(grasp, space, options));
  }
  const json forces = app::AddRobustnessMeasures(g.doc, g.source, grasp.contacts, conventions.reference_point,
                                                 conventions.torque_radius, g.parsed.length_to_m, cli, &measures);
  if (!forces.is_null()) out["internal_forces"] = forces;
  json conv = app::ConventionsToJson(conventions);
  if (grasp.actuation) conv["actuation"] = app::GraspToJson(grasp)["actuation"];
  if (g.parsed.length_to_m != 1.0) conv["file_length_unit_in_m"] = g.parsed.length_to_m;
  out["conventions"] = conv;
  out["contacts"] = app::ContactsToJson(g.parsed);
  return out;
}

}  // namespace

void BindIo(py::module_& m) {
  auto grasp = py::reinterpret_borrow<py::class_<PyGrasp>>(m.attr("Grasp"));
  grasp
      .def_static("from_json", [](py::object doc, const std::string& source) { return GraspFromDocument(ToJsonDocument(doc, source), source); },
                  py::arg("doc"), py::arg("source") = "<python>",
                  "Reads a grasp in the CLI's grasp JSON format (docs/formats/grasp.md): JSON text (str) or a "
                  "dict. Lengths in the file's length_unit are converted to m. Raises ValueError with the "
                  "CLI's message (starting with `source`) for any invalid field.")
      .def_static("load", [](const std::string& path) { return GraspFromDocument(app::ParseJsonText(app::ReadFileOrStdin(path), path), path); },
                  py::arg("path"), "Reads a grasp JSON file (as `graspq score FILE` does).")
      .def("to_dict", [](const PyGrasp& g) { return JsonToPython(GraspDocument(g)); },
           "The grasp in the CLI's grasp JSON format (SI units), as a dict; Grasp.from_json(g.to_dict()) "
           "reproduces it.")
      .def("to_json", [](const PyGrasp& g, int indent) { return GraspDocument(g).dump(indent); },
           py::arg("indent") = 2, "The grasp in the CLI's grasp JSON format (SI units), as JSON text.")
      .def("score", [](const PyGrasp& g, py::object tol, int max_queries, const std::string& pcr_method, bool pgr,
                       std::int64_t pgr_max_evaluations, double pgr_time_limit, int threads) {
             return JsonToPython(Score(g, tol, max_queries, pcr_method, pgr, pgr_max_evaluations, pgr_time_limit, threads));
           },
           py::kw_only(), py::arg("relative_tolerance") = py::none(), py::arg("max_support_queries") = 20000,
           py::arg("pcr_method") = "", py::arg("pgr") = true, py::arg("pgr_max_evaluations") = -1,
           py::arg("pgr_time_limit") = -1.0, py::arg("threads") = 1,
           "Every measure `graspq score` computes for this grasp, as the CLI's JSON objects: a dict with "
           "'measures' (Q_S, Q_U, Q_F; PCR, PGR when the grasp has hand_jacobian), 'internal_forces', "
           "'conventions' and 'contacts'. Releases the GIL.")
      .def_property_readonly("source", [](const PyGrasp& g) { return g.source; });
}

}  // namespace graspq::python
