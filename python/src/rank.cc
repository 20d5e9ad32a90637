// graspq.rank: `graspq rank` (apps/commands/rank.h) from Python — the same run, the same documents and
// files, with candidates from a file or from Python objects (written to a private temporary file, their
// relative paths resolved against the working directory, as for stdin).
#include <unistd.h>

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

#include "bindings.h"
#include "commands/rank.h"
#include "convert.h"
#include "graspq/common/error.h"
#include "io/output.h"

namespace graspq::python {
namespace {

/// What a rank run returned: the exit code (0, or 3 = completed with failures), what the CLI prints on
/// stdout (the ranked document) and on stderr (the summary).
struct PyRankResult {
  int exit_code = 0;
  std::string out;
  std::string err;
};

/// A temporary candidates file, removed when it goes out of scope.
class TempCandidates {
 public:
  explicit TempCandidates(const nlohmann::json& doc) {
    static std::atomic<unsigned> counter{0};
    path_ = (std::filesystem::temp_directory_path() /
             ("graspq_py_rank_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".json"))
                .string();
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    GRASPQ_THROW_UNLESS(out.good(), "rank: cannot write the candidates to '", path_, "'");
    out << doc.dump() << "\n";
    GRASPQ_THROW_UNLESS(out.good(), "rank: cannot write the candidates to '", path_, "'");
  }
  ~TempCandidates() { std::remove(path_.c_str()); }
  TempCandidates(const TempCandidates&) = delete;
  TempCandidates& operator=(const TempCandidates&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

std::string OptionalString(py::handle obj, const char* name) {
  if (obj.is_none()) return "";
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  GRASPQ_THROW_UNLESS(py::hasattr(obj, "__fspath__"), name, ": expected a str, a path or None");
  return py::str(obj.attr("__fspath__")()).cast<std::string>();
}

/// A Python int (not a bool, not a float) as a 64-bit integer; InputError naming `name` otherwise.
std::int64_t ToInteger(py::handle obj, const char* name) {
  GRASPQ_THROW_UNLESS(py::isinstance<py::int_>(obj) && !py::isinstance<py::bool_>(obj), name,
                      ": expected an integer, got ", py::str(py::repr(obj)).cast<std::string>());
  return obj.cast<std::int64_t>();
}

PyRankResult Rank(const app::RankArgs& args) {
  PyRankResult r;
  std::ostringstream out, err;
  app::CommandContext ctx;
  ctx.out = &out;
  ctx.err = &err;
  ctx.err_is_tty = false;
  {
    py::gil_scoped_release release;
    r.exit_code = app::RunRank(args, ctx);
  }
  r.out = out.str();
  r.err = err.str();
  return r;
}

}  // namespace

void BindRank(py::module_& m) {
  py::class_<PyRankResult>(m, "RankResult", "The result of rank(): the ranked document and the run's exit status.")
      .def_property_readonly("exit_code", [](const PyRankResult& r) { return r.exit_code; },
                             "0, or 3 when the run completed with failed candidates (recorded, with reproducers).")
      .def_property_readonly("completed_with_failures", [](const PyRankResult& r) { return r.exit_code == 3; })
      .def_property_readonly("document", [](const PyRankResult& r) -> py::object {
             if (r.out.empty()) return py::none();
             return JsonToPython(nlohmann::json::parse(r.out));
           }, "The ranked document as a dict (None when only a scored stream was written: stream= without top=).")
      .def_property_readonly("summary_text", [](const PyRankResult& r) { return r.err; },
                             "What the CLI prints on stderr (the summary of a run with failures or a stream).")
      .def("to_json", [](const PyRankResult& r) { return r.out; },
           "The text `graspq rank` prints on stdout for the same arguments.");

  const app::RankArgs d;
  m.def("rank", [](py::object candidates, const std::string& measures, const std::string& sort_by, py::object top,
                   int threads, double friction, py::object defaults, const std::string& on_error,
                   py::object failures_dir, py::object out, py::object stream, const std::string& shard,
                   py::object cone, int edges, py::object force_bound, py::object tolerance, int max_queries,
                   py::object pcr_method, py::object pgr_max_evaluations, bool no_pgr, const std::string& input_format) {
          app::RankArgs a;
          std::optional<TempCandidates> temp;
          if (py::isinstance<py::str>(candidates) || py::hasattr(candidates, "__fspath__")) {
            a.candidates = OptionalString(candidates, "candidates");
            a.input_format = input_format;
          } else {
            // A list of candidates or a whole candidates document (a dict), read as the document form.
            const nlohmann::json doc = PythonToJson(candidates, "candidates");
            GRASPQ_THROW_UNLESS(doc.is_array() || doc.is_object(),
                                "candidates: expected a path, a list of candidates or a candidates document (dict)");
            temp.emplace(doc);
            a.candidates = temp->path();
            a.input_format = "json";
            a.base_dir = std::filesystem::current_path().string();
            a.source_name = "<python>";
          }
          a.measures = measures;
          a.sort_by = sort_by;
          if (!top.is_none()) {
            const std::int64_t k = ToInteger(top, "top");
            GRASPQ_THROW_UNLESS(k > 0, "top: must be a positive integer, got ", k);
            a.top_k = static_cast<std::size_t>(k);
          }
          GRASPQ_THROW_UNLESS(threads >= 0, "threads: must be >= 0, got ", threads);
          a.threads = threads;
          GRASPQ_THROW_UNLESS(friction >= 0.0, "friction: must be >= 0, got ", friction);
          a.friction = friction;
          a.defaults_file = OptionalString(defaults, "defaults");
          GRASPQ_THROW_UNLESS(on_error == "stop" || on_error == "skip", "on_error: expected 'stop' or 'skip', got '",
                              on_error, "'");
          a.on_error = on_error;
          a.failures_dir = OptionalString(failures_dir, "failures_dir");
          a.out_prefix = OptionalString(out, "out");
          a.stream_prefix = OptionalString(stream, "stream");
          a.shard = shard;
          a.scoring.cone = OptionalString(cone, "cone");
          GRASPQ_THROW_UNLESS(a.scoring.cone.empty() || a.scoring.cone == "linear" || a.scoring.cone == "exact",
                              "cone: expected 'linear' or 'exact', got '", a.scoring.cone, "'");
          GRASPQ_THROW_UNLESS(edges == 0 || (edges >= 3 && edges <= 4096), "edges: must be in [3, 4096], got ", edges);
          a.scoring.edges = edges;
          a.scoring.force_bound = OptionalString(force_bound, "force_bound");
          GRASPQ_THROW_UNLESS(a.scoring.force_bound.empty() || a.scoring.force_bound == "normal" ||
                                  a.scoring.force_bound == "magnitude",
                              "force_bound: expected 'normal' or 'magnitude', got '", a.scoring.force_bound, "'");
          if (!tolerance.is_none()) {
            const double t = ToFinite(tolerance, "tolerance");
            GRASPQ_THROW_UNLESS(t >= 0.0 && t < 1.0, "tolerance: must be in [0, 1), got ", t);
            a.scoring.tolerance = t;
          }
          GRASPQ_THROW_UNLESS(max_queries > 0, "max_queries: must be positive, got ", max_queries);
          a.scoring.max_queries = max_queries;
          a.scoring.robustness.pcr_method = OptionalString(pcr_method, "pcr_method");
          if (!pgr_max_evaluations.is_none()) {
            a.scoring.robustness.pgr_max_evaluations = ToInteger(pgr_max_evaluations, "pgr_max_evaluations");
          }
          a.scoring.robustness.no_pgr = no_pgr;
          GRASPQ_THROW_UNLESS(input_format == "auto" || input_format == "json" || input_format == "jsonl",
                              "input_format: expected 'auto', 'json' or 'jsonl', got '", input_format, "'");
          return Rank(a);
        },
        py::arg("candidates"), py::kw_only(), py::arg("measures") = d.measures, py::arg("sort_by") = d.sort_by,
        py::arg("top") = py::none(), py::arg("threads") = d.threads, py::arg("friction") = d.friction,
        py::arg("defaults") = py::none(), py::arg("on_error") = d.on_error, py::arg("failures_dir") = py::none(),
        py::arg("out") = py::none(), py::arg("stream") = py::none(), py::arg("shard") = d.shard,
        py::arg("cone") = py::none(), py::arg("edges") = 0, py::arg("force_bound") = py::none(),
        py::arg("tolerance") = py::none(), py::arg("max_queries") = d.scoring.max_queries,
        py::arg("pcr_method") = py::none(), py::arg("pgr_max_evaluations") = py::none(), py::arg("no_pgr") = false,
        py::arg("input_format") = d.input_format,
        "Scores and ranks candidate grasps as `graspq rank` does (docs/formats/candidates.md): candidates is a "
        "file path (JSON document or JSON Lines), a list of candidate dicts, or a candidates document (dict). "
        "Options as the CLI's flags (measures 'Q_S,Q_F,Q_U,PCR,PGR', sort_by, top K, threads, friction, defaults "
        "file, on_error stop|skip, failures_dir, out PREFIX -> PREFIX.json/.csv, stream PREFIX -> .jsonl/.csv, "
        "shard 'I/N', cone, edges, force_bound, tolerance, max_queries, pcr_method, pgr_max_evaluations, "
        "no_pgr). Releases the GIL. Raises ValueError for invalid options or candidates (on_error='stop').");
}

}  // namespace graspq::python
