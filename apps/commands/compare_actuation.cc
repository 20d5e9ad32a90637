// `graspq compare-actuation --hand H --schemes SCHEMES.yaml --objects DIR_OR_LIST --out DIR`: plans grasps
// with every actuation scheme on every object and records the best Q_U / PGR, the force-closure rate and
// the time of each run in DIR/runs.csv (resumable: finished (scheme, object) pairs are skipped when re-run
// on the same DIR), a per-scheme summary (median, quartiles) in DIR/summary.csv and .json, and plots
// (PNG + SVG, gnuplot). docs/formats/schemes.md, docs/planner.md.
#include <cctype>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "commands/object_options.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/experiments/actuation_benchmark.h"
#include "graspq/experiments/object_spec.h"
#include "graspq/experiments/resources.h"
#include "graspq/kinematics/urdf_loader.h"
#include "graspq/planner/scoring.h"
#include "io/output.h"
#include "io/planner_reproducer.h"
#include "io/reproducer.h"
#include "io/plots.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

using nlohmann::json;

struct CompareArgs {
  std::string hand, sidecar, schemes, objects, out_dir;
  double object_scale = 1.0;
  ObjectLoadArgs object_load;  // --repair, --object-size
  std::string objective = "qu";
  int grasps = 3;
  int samples = 200;
  double time = 600.0;
  std::uint64_t seed = 1;
  int threads = 0;
  double friction = 0.5;
  bool no_table = false;
  bool refine = false;
  bool no_robustness = false;
  std::int64_t pgr_max_evaluations = 400;
  bool no_plots = false;
  std::string plot_script;
  bool quiet = false;
  int test_fail_contacts = -1;  // hidden fault injection (tests of the failure handling)
  OutputFormat format = OutputFormat::kJson;
};

json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json QuartilesJson(const experiments::Quartiles& q) {
  return {{"n", q.n}, {"min", Num(q.min)}, {"q1", Num(q.q1)}, {"median", Num(q.median)}, {"q3", Num(q.q3)}, {"max", Num(q.max)}};
}

std::string ReadIfExists(const std::filesystem::path& p) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(p, ec)) return "";
  return ReadFileOrStdin(p.string());
}

int RunCompare(const CompareArgs& a, const CommandContext& ctx) {
  kinematics::LoadOptions lo;
  lo.sidecar_path = a.sidecar;
  const kinematics::HandModel hand = kinematics::LoadHand(a.hand, lo);
  const std::vector<experiments::ActuationScheme> schemes = experiments::LoadSchemes(a.schemes, hand);
  const std::vector<std::string> object_specs = experiments::ExpandObjectList(a.objects, "--objects");
  std::vector<std::string> labels;
  for (const auto& spec : object_specs) {
    const std::string label = experiments::ObjectLabel(spec);
    GRASPQ_THROW_UNLESS(std::find(labels.begin(), labels.end(), label) == labels.end(), "--objects: two objects have the label '",
                        label, "' (labels are file names without extension)");
    labels.push_back(label);
  }
  experiments::BenchmarkOptions o;
  o.objective = planner::ParseObjective(a.objective);
  o.grasps = a.grasps;
  o.samples = a.samples;
  o.time_limit = a.time;
  o.seed = a.seed;
  o.threads = a.threads;
  o.friction = a.friction;
  o.table = !a.no_table;
  o.refine = a.refine;
  o.robustness = !a.no_robustness;
  o.pgr_max_evaluations = a.pgr_max_evaluations;
  if (a.test_fail_contacts >= 0) {
    o.before_objective = [n = a.test_fail_contacts](const planner::GraspModel& m) {
      InjectFailureIfContacts(n, m.grasp.contacts.size());
    };
  }
  o.Validate();
  // The conventions of the reproducer files (as RunBenchmark scores).
  planner::ScoringOptions scoring;
  scoring.friction = o.friction;
  scoring.pgr_max_evaluations = o.pgr_max_evaluations;

  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  GRASPQ_THROW_UNLESS(!ec && std::filesystem::is_directory(a.out_dir), "--out '", a.out_dir,
                      "': cannot create the directory (", ec.message(), ")");
  const std::filesystem::path dir(a.out_dir);
  // Settings that change the numbers: a resumed run must use the same ones.
  const json settings = {{"format", "graspq-compare-actuation-settings/1"},
                         {"hand", std::filesystem::absolute(a.hand).lexically_normal().string()},
                         {"hand_name", hand.name},
                         {"sidecar", hand.sidecar_path},
                         {"objective", planner::ObjectiveName(o.objective)},
                         {"grasps", o.grasps},
                         {"samples", o.samples},
                         {"time_limit_s", o.time_limit},
                         {"seed", o.seed},
                         {"friction", o.friction},
                         {"table", o.table},
                         {"refine", o.refine},
                         {"robustness", o.robustness},
                         {"pgr_max_evaluations", o.pgr_max_evaluations},
                         {"object_scale", a.object_scale},
                         {"object_size", a.object_load.size},
                         {"repair", a.object_load.repair}};
  const std::filesystem::path settings_path = dir / "settings.json";
  const std::filesystem::path runs_path = dir / "runs.csv";
  std::vector<experiments::RunRecord> runs;
  const std::string old_runs = ReadIfExists(runs_path);
  if (!old_runs.empty()) {
    const std::string old_settings = ReadIfExists(settings_path);
    GRASPQ_THROW_UNLESS(!old_settings.empty(), runs_path.string(), " exists but ", settings_path.string(),
                        " does not: cannot tell whether the runs used the same settings; use a new --out directory");
    const json previous = json::parse(old_settings, nullptr, false);
    GRASPQ_THROW_UNLESS(previous == settings, "--out '", a.out_dir, "' holds runs made with other settings (",
                        settings_path.string(), "): ", previous.dump(), " vs now ", settings.dump(),
                        "; use a new --out directory or the same options");
    runs = experiments::ParseRunsCsv(old_runs, runs_path.string());
  }
  WriteFileAtomically(settings_path.string(), settings.dump(2) + "\n");
  std::set<std::pair<std::string, std::string>> done;
  for (const auto& r : runs) done.insert({r.scheme, r.object});

  const bool bar = ctx.err_is_tty && !a.quiet;
  std::map<std::string, std::unique_ptr<objects::ObjectModel>> objects_loaded;
  const HandScale hand_scale = ComputeHandScale(hand);
  const std::size_t total = schemes.size() * object_specs.size();
  json failures = json::array();  // of this call's runs
  std::size_t index = 0, skipped = 0, ran = 0;
  for (const auto& scheme : schemes) {
    const experiments::SchemeHand sh = experiments::ApplyScheme(hand, scheme);
    for (std::size_t k = 0; k < object_specs.size(); ++k) {
      ++index;
      if (done.count({scheme.name, labels[k]})) {
        ++skipped;
        continue;
      }
      auto& obj = objects_loaded[object_specs[k]];
      if (!obj) {
        obj = std::make_unique<objects::ObjectModel>(
            LoadObjectWithOptions(object_specs[k], a.object_load, a.object_scale, &hand_scale, "--objects"));
        for (const auto& w : ScaleWarnings(*obj, hand_scale)) *ctx.err << "graspq compare-actuation: warning: " << w << "\n";
        if (obj->report().repair.wrapped) {
          const auto& r = obj->report().repair;
          *ctx.err << "graspq compare-actuation: " << labels[k] << " is used through its alpha-wrap proxy (alpha "
                   << r.alpha << " m, offset " << r.offset << " m, Hausdorff " << r.hausdorff_input_to_proxy << " / "
                   << r.hausdorff_proxy_to_input << " m)\n";
        }
      }
      if (bar) *ctx.err << "[" << index << "/" << total << "] " << scheme.name << " on " << labels[k] << " ..." << std::flush;
      std::vector<planner::CandidateFailure> run_failures;
      runs.push_back(experiments::RunBenchmark(sh, scheme.name, *obj, labels[k], o, &run_failures));
      ++ran;
      // Failures stay local: listed with reproducers in DIR/failures/, the benchmark goes on (exit 3).
      std::string prefix = scheme.name + "_" + labels[k] + "_";
      for (char& ch : prefix) {
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '.' && ch != '-') ch = '_';
      }
      json items = PlannerFailuresJson(run_failures);
      WritePlannerReproducers(run_failures, scoring, (dir / "failures").string(), prefix, &items);
      for (auto& f : items) {
        f["scheme"] = scheme.name;
        f["object"] = labels[k];
        failures.push_back(std::move(f));
      }
      if (bar) {
        *ctx.err << " Q_U " << runs.back().best_q_u << ", FC rate " << runs.back().force_closure_rate << ", "
                 << std::fixed << std::setprecision(1) << runs.back().seconds << " s\n" << std::defaultfloat;
      }
      // Written after every run, so that an interrupted benchmark resumes where it stopped.
      std::string text = experiments::RunsCsvHeader();
      for (const auto& r : runs) text += experiments::RunCsvLine(r);
      WriteFileAtomically(runs_path.string(), text);
    }
  }
  if (runs.empty() || ran == 0) {
    std::string text = experiments::RunsCsvHeader();
    for (const auto& r : runs) text += experiments::RunCsvLine(r);
    WriteFileAtomically(runs_path.string(), text);
  }

  std::vector<std::string> order;
  for (const auto& s : schemes) order.push_back(s.name);
  for (const auto& r : runs) {  // schemes of earlier runs no longer in the file are still summarised
    if (std::find(order.begin(), order.end(), r.scheme) == order.end()) order.push_back(r.scheme);
  }
  const std::vector<experiments::SchemeSummary> summary = experiments::SummarizeRuns(runs, order);
  WriteFileAtomically((dir / "summary.csv").string(), experiments::SummaryCsv(summary));

  json plots = {{"made", false}};
  if (!a.no_plots) {
    const std::string script = a.plot_script.empty() ? experiments::FindScriptFile("plot_actuation.gp") : a.plot_script;
    const std::vector<std::string> expected = {(dir / "actuation.png").string(), (dir / "actuation.svg").string()};
    const experiments::PlotRun run = experiments::RunGnuplot(
        script, {{"dir", dir.string()}, {"hand", hand.name}, {"objective", planner::ObjectiveName(o.objective)}},
        (dir / "plot.log").string(), expected);
    plots = PlotReport(run, expected.size(), *ctx.err);
  }

  std::uint64_t failures_total = 0;  // every run in runs.csv, resumed ones included
  for (const auto& r : runs) failures_total += r.numerical_failures;
  json table = json::array();
  for (const auto& s : summary) {
    table.push_back({{"scheme", s.scheme},
                     {"inputs", s.inputs},
                     {"runs", s.runs},
                     {"best_q_u_N", QuartilesJson(s.best_q_u)},
                     {"best_pgr", QuartilesJson(s.best_pgr)},
                     {"force_closure_rate", QuartilesJson(s.force_closure_rate)},
                     {"seconds", QuartilesJson(s.seconds)}});
  }
  json scheme_list = json::array();
  for (const auto& s : schemes) {
    const experiments::SchemeHand sh = experiments::ApplyScheme(hand, s);
    json inputs = json::array();
    for (const auto& act : sh.hand.actuators) inputs.push_back({{"name", act.name}, {"closing_sign", act.closing_sign}});
    json j = {{"name", s.name}, {"kind", experiments::SchemeKindName(s.kind)}, {"inputs", inputs},
              {"preshape", {{"mode", sh.preshape.mode}, {"synergies", sh.preshape.synergies}}}};
    if (s.kind == experiments::SchemeKind::kSynergies) j["synergies"] = s.synergies;
    scheme_list.push_back(j);
  }
  const json doc = {{"graspq", {{"version", kVersion}, {"command", "compare-actuation"}}},
                    {"settings", settings},
                    {"objects", labels},
                    {"schemes", scheme_list},
                    {"runs", {{"total", runs.size()}, {"this_call", ran}, {"skipped_finished", skipped}}},
                    {"conventions",
                     {{"best_q_u", "largest Q_U [N] over the returned grasps (0 if none)"},
                      {"best_pgr", "largest PGR over the returned grasps (planner's PCR method, exact: N)"},
                      {"force_closure_rate", "accepted samples / samples (accepted = positive objective)"},
                      {"seconds", "wall time of the run (planning + robustness measures)"},
                      {"quartiles", "linear interpolation between order statistics (type 7)"}}},
                    {"summary", table},
                    {"result", CompletionName(failures_total > 0)},
                    {"numerical_failures", failures_total},
                    {"failures", failures},
                    {"plots", plots},
                    {"files", {runs_path.string(), (dir / "summary.csv").string(), (dir / "summary.json").string()}}};
  const std::string text = doc.dump(2) + "\n";
  WriteFileAtomically((dir / "summary.json").string(), text);
  if (a.format == OutputFormat::kJson) {
    *ctx.out << text;
  } else {
    std::ostringstream t;
    t << "graspq compare-actuation: " << hand.name << ", " << schemes.size() << " schemes x " << labels.size()
      << " objects (" << ran << " run now, " << skipped << " already in " << runs_path.string() << ")\n\n";
    t << std::left << std::setw(18) << "scheme" << std::setw(8) << "inputs" << std::setw(6) << "runs" << std::setw(30)
      << "best Q_U [N] median (q1-q3)" << std::setw(30) << "best PGR median (q1-q3)" << "FC rate median\n";
    auto cell = [](const experiments::Quartiles& q) {
      std::ostringstream c;
      c << std::setprecision(4) << q.median << " (" << q.q1 << "-" << q.q3 << ")";
      return c.str();
    };
    for (const auto& s : summary) {
      std::ostringstream fc;
      fc << std::setprecision(3) << s.force_closure_rate.median;
      t << std::left << std::setw(18) << s.scheme << std::setw(8) << s.inputs << std::setw(6) << s.runs << std::setw(30)
        << cell(s.best_q_u) << std::setw(30) << cell(s.best_pgr) << fc.str() << "\n";
    }
    *ctx.out << t.str();
  }
  if (failures_total > 0) {
    *ctx.err << "graspq compare-actuation: completed with " << failures_total
             << " failed candidate evaluation(s) (runs.csv numerical_failures; this call's are listed in "
             << (dir / "summary.json").string() << " with reproducers in " << (dir / "failures").string() << ")\n";
    return kExitCompletedWithFailures;
  }
  return 0;
}

}  // namespace

void RegisterCompareActuationCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand(
      "compare-actuation",
      "Benchmark actuation schemes (synergies, fully actuated, the hand's actuators, custom inputs): plan grasps "
      "on every object with every scheme; runs.csv (resumable), per-scheme summary and plots");
  auto a = std::make_shared<CompareArgs>();
  cmd->add_option("--hand", a->hand, "Hand URDF")->required();
  cmd->add_option("--sidecar", a->sidecar, "Actuation sidecar (default: beside the URDF)");
  cmd->add_option("--schemes", a->schemes, "Schemes file, YAML or JSON (docs/formats/schemes.md)")->required();
  cmd->add_option("--objects", a->objects,
                  "Directory of mesh files, or comma list of mesh files / generated objects (sphere:R, box:XxYxZ, ...)")
      ->required();
  cmd->add_option("--out", a->out_dir, "Output directory (runs.csv, summary.csv/.json, plots); re-runs resume")->required();
  cmd->add_option("--object-scale", a->object_scale, "Mesh file units to metres (0.001 for mm)")->check(app::Positive());
  AddObjectLoadOptions(*cmd, &a->object_load);
  cmd->add_option("--objective", a->objective, "Planner objective: qu (default), qf, qs, pcr, pgr, fc_pgr")
      ->check(CLI::IsMember({"qu", "qf", "qs", "pcr", "pgr", "fc_pgr"}));
  cmd->add_option("--grasps", a->grasps, "Grasps per run (default 3)")->check(app::Positive());
  cmd->add_option("--samples", a->samples, "Sample budget per run (default 200)")->check(app::Positive());
  cmd->add_option("--time", a->time, "Time budget per run [s] (default 600; the sample budget should end the runs)")
      ->check(app::Positive());
  cmd->add_option("--seed", a->seed, "Seed of every run (default 1)");
  cmd->add_option("--threads", a->threads, "Planner threads (0 = all cores; results do not depend on it)")
      ->check(app::NonNegative());
  cmd->add_option("--friction", a->friction, "Friction coefficient (default 0.5)")->check(app::NonNegative());
  cmd->add_flag("--no-table", a->no_table, "No table: objects float at the origin");
  cmd->add_flag("--refine", a->refine, "NLopt refinement of the best candidates (off by default)");
  cmd->add_flag("--no-robustness", a->no_robustness, "Skip PCR/PGR of the returned grasps");
  cmd->add_option("--pgr-max-evaluations", a->pgr_max_evaluations, "PGR budget per grasp (default 400)")
      ->check(app::NonNegative());
  cmd->add_flag("--no-plots", a->no_plots, "Write the CSV and JSON files only");
  cmd->add_option("--plot-script", a->plot_script, "gnuplot script (default: the bundled scripts/plot_actuation.gp)");
  cmd->add_flag("--quiet", a->quiet, "No progress lines on stderr");
  cmd->add_option("--test-fail-contacts", a->test_fail_contacts,
                  "Fault injection for tests: candidates with N contacts fail")
      ->group("");  // hidden
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() { *selected = [a](const CommandContext& ctx) { return RunCompare(*a, ctx); }; });
}

}  // namespace graspq::app
