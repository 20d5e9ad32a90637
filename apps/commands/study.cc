// `graspq study paper --out DIR`: the paper's simulated study (Sec. IV-C and V) on the bundled
// anthropomorphic hand; one CSV and one plot (PNG + SVG) per figure, and a JSON summary of the paper's
// qualitative observations checked on the computed data. docs/paper-study.md.
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "graspq/common/error.h"
#include "graspq/experiments/paper_study.h"
#include "graspq/experiments/resources.h"
#include "graspq/kinematics/synergy.h"
#include "graspq/kinematics/urdf_loader.h"
#include "io/grasp_json.h"
#include "io/output.h"
#include "io/reproducer.h"
#include "io/robustness_json.h"
#include "io/plots.h"

namespace graspq::app {
namespace {

struct StudyArgs {
  std::string out_dir;
  std::string hand;
  std::string synergies_file;
  std::string synergies_key;
  std::string synergy_basis = "pca";
  std::string pcr_method = "bicchi_cost";
  std::string reference = "graspq";  // graspq | syngrasp (the authors' set-up first, then graspq's)
  bool statics = false;              // Q_F with statics force limits in Figs. 6, 7
  std::vector<double> friction_grid;
  std::vector<double> max_force_grid;
  double friction = 0.8;
  double max_force = 30.0;
  double min_force = 1.0;
  int max_synergies = 6;
  int fig7_synergies = 3;
  int threads = 0;
  bool no_plots = false;
  std::string plot_script;
  std::string power_contacts;
  int test_fail_contacts = -1;
  OutputFormat format = OutputFormat::kJson;
};

// "finger:link:alpha,finger:link:alpha,..." -> contacts.
std::vector<experiments::LinkFractionContact> ParseContacts(const std::string& text) {
  std::vector<experiments::LinkFractionContact> out;
  std::stringstream list(text);
  std::string item;
  while (std::getline(list, item, ',')) {
    const size_t a = item.find(':'), b = item.find(':', a == std::string::npos ? a : a + 1);
    GRASPQ_THROW_UNLESS(a != std::string::npos && b != std::string::npos, "--power-contacts: '", item,
                        "' is not finger:link:alpha");
    experiments::LinkFractionContact c;
    c.finger = item.substr(0, a);
    const std::string link = item.substr(a + 1, b - a - 1), alpha = item.substr(b + 1);
    size_t used_link = 0, used_alpha = 0;
    try {
      c.link = std::stoi(link, &used_link);
      c.alpha = std::stod(alpha, &used_alpha);
    } catch (const std::logic_error&) {
      used_link = used_alpha = 0;
    }
    GRASPQ_THROW_UNLESS(used_link == link.size() && used_alpha == alpha.size() && !link.empty() && !alpha.empty(),
                        "--power-contacts: '", item, "' is not finger:link:alpha");
    out.push_back(c);
  }
  return out;
}

std::string Join(const std::vector<double>& v) {
  std::ostringstream s;
  s.precision(15);  // plot labels and series selection (the script compares to 1e-9 relative)
  for (size_t i = 0; i < v.size(); ++i) s << (i ? " " : "") << v[i];
  return s.str();
}

int RunStudy(const StudyArgs& a, const CommandContext& ctx) {
  const std::string hand_path =
      a.hand.empty() ? experiments::FindDataFile("hands/anthropomorphic20/anthropomorphic20.urdf") : a.hand;
  const kinematics::HandModel hand = kinematics::LoadHand(hand_path);
  GRASPQ_THROW_UNLESS(hand.nq() == 20, "study paper: hand '", hand_path, "' has nq = ", hand.nq(),
                      "; the paper's reference posture q_m needs the 20-DOF anthropomorphic hand");

  Eigen::MatrixXd S;
  std::string source;
  if (!a.synergies_file.empty()) {
    S = experiments::LoadStudySynergyMatrix(a.synergies_file, hand.nq(), a.synergies_key);
    source = "file " + a.synergies_file + (a.synergies_key.empty() ? "" : " (" + a.synergies_key + ")");
  } else {
    const kinematics::SynergyBasis& b = hand.Synergy(a.synergy_basis);
    S = b.S;
    source = "hand " + hand.name + " basis '" + b.name + "' (" + b.source + ")";
  }

  experiments::PaperStudyOptions o;
  o.friction = a.friction;
  o.max_force = a.max_force;
  o.min_force = a.min_force;
  if (!a.friction_grid.empty()) o.friction_grid = a.friction_grid;
  if (!a.max_force_grid.empty()) o.max_force_grid = a.max_force_grid;
  o.max_synergies = a.max_synergies;
  o.fig7_synergies = a.fig7_synergies;
  o.pcr.method = quality::ParsePcrMethod(a.pcr_method, "--pcr-method");
  if (!a.power_contacts.empty()) o.power_contacts = ParseContacts(a.power_contacts);
  o.threads = a.threads > 0 ? a.threads : std::max(1u, std::thread::hardware_concurrency());
  if (a.test_fail_contacts >= 0) {
    o.before_job = [n = a.test_fail_contacts](const std::string&, const quality::Grasp& g) {
      InjectFailureIfContacts(n, g.contacts.size());
    };
  }

  // The set-ups, the paper's own first: with --reference syngrasp the authors' script's set-up
  // (Santello's synergies as SynGrasp ships them), then graspq's with the options given.
  const bool compare = a.reference == "syngrasp";
  o.statics_force_limits = a.statics || compare;
  std::vector<experiments::PaperStudyResult> results;
  if (compare) {
    const std::string santello = experiments::FindDataFile("synergies/santello_syngrasp.txt");
    const Eigen::MatrixXd S_paper = experiments::LoadStudySynergyMatrix(santello, hand.nq());
    results.push_back(experiments::RunPaperStudy(hand, experiments::PaperReferencePosture(), S_paper,
                                                 "Santello (SynGrasp utils/S_matrix.mat): " + santello,
                                                 experiments::SyngraspReferenceOptions(o)));
  }
  results.push_back(experiments::RunPaperStudy(hand, experiments::PaperReferencePosture(), S, source, o));
  std::vector<experiments::StudySetupRun> runs;
  for (const auto& r : results) runs.push_back({&r, experiments::CheckPaperObservations(r)});
  const experiments::PaperStudyResult& result = results.front();
  const std::vector<experiments::Observation>& obs = runs.front().observations;
  nlohmann::json summary = nlohmann::json::parse(compare ? experiments::PaperStudyComparisonJson(runs)
                                                         : experiments::PaperStudyJson(result, obs));
  summary["hand"] = hand_path;

  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  GRASPQ_THROW_UNLESS(!ec && std::filesystem::is_directory(a.out_dir), "--out '", a.out_dir,
                      "': cannot create the directory (", ec.message(), ")");
  const std::filesystem::path dir(a.out_dir);
  std::string csv[4];
  for (std::size_t k = 0; k < results.size(); ++k) {
    csv[0] += experiments::Fig4Csv(results[k], k == 0);
    csv[1] += experiments::Fig5Csv(results[k], k == 0);
    csv[2] += experiments::Fig6Csv(results[k], k == 0);
    csv[3] += experiments::Fig7Csv(results[k], k == 0);
  }
  for (int f = 0; f < 4; ++f) WriteFileAtomically((dir / ("fig" + std::to_string(f + 4) + ".csv")).string(), csv[f]);

  nlohmann::json plots = {{"made", false}};
  if (!a.no_plots) {
    const std::string script = a.plot_script.empty() ? experiments::FindScriptFile("plot_study.gp") : a.plot_script;
    std::vector<std::string> expected;
    for (int f = 4; f <= 7; ++f) {
      for (const char* ext : {"png", "svg"}) expected.push_back((dir / ("fig" + std::to_string(f) + "." + ext)).string());
    }
    const std::string unit = o.pcr.method == quality::PcrMethod::kBicchiCost ? "N^2" : "N";
    const experiments::PlotRun run = experiments::RunGnuplot(
        script,
        {{"dir", dir.string()}, {"setup", result.options.setup}, {"mu_grid", Join(o.friction_grid)}, {"fmax_grid", Join(o.max_force_grid)},
         {"pgr_unit", unit}, {"nz7", std::to_string(o.fig7_synergies)}, {"mu0", Join({o.friction})},
         {"fmax0", Join({o.max_force})}},
        (dir / "plot.log").string(), expected);
    plots = PlotReport(run, expected.size(), *ctx.err, "(CSV files are written)");
  }
  // Failures stay local: one reproducer grasp file per failed computation (`graspq score` reads it).
  nlohmann::json failures = nlohmann::json::array();
  std::size_t k = 0;
  for (const auto& run : results) {
   for (const experiments::StudyFailure& f : run.failures) {
    nlohmann::json doc = GraspToJson(f.grasp);
    if (f.robustness) {
      doc.update(RobustnessFieldsToJson(*f.robustness));
      doc["pcr_method"] = quality::PcrMethodName(run.options.pcr.method);
      doc["pgr_method"] = quality::PgrMethodName(run.options.pgr_method);
      doc["bicchi_k"] = run.options.pcr.bicchi_k;
    }
    const std::string path =
        WriteReproducerFile(doc, (dir / "failures").string(), "job_" + std::to_string(k++) + ".grasp.json");
    nlohmann::json item = {{"job", f.job}, {"setup", run.options.setup}, {"status", "numerical_failure"},
                           {"error", f.message}};
    if (!path.empty()) {
      item["reproducer"] = path;
      item["reproduce"] = "graspq score " + path;
    }
    failures.push_back(item);
   }
  }
  summary["failures"] = failures;
  summary["result"] = CompletionName(!failures.empty());
  summary["plots"] = plots;
  summary["files"] = {(dir / "fig4.csv").string(), (dir / "fig5.csv").string(), (dir / "fig6.csv").string(),
                      (dir / "fig7.csv").string(), (dir / "summary.json").string()};
  const std::string text = summary.dump(2) + "\n";
  WriteFileAtomically((dir / "summary.json").string(), text);

  if (a.format == OutputFormat::kJson) {
    *ctx.out << text;
  } else {
    std::ostringstream t;
    t << "Paper study (" << quality::PcrMethodName(o.pcr.method) << " PCR, synergies: " << source << ")\n";
    t << "Output: " << dir.string() << "\n\n";
    t << std::left << std::setw(36) << "observation" << std::setw(8) << "figures";
    for (const auto& run : runs) t << std::setw(10) << run.result->options.setup;
    t << "\n";
    for (std::size_t i = 0; i < obs.size(); ++i) {
      t << std::left << std::setw(36) << obs[i].id << std::setw(8) << obs[i].figures;
      for (const auto& run : runs) t << std::setw(10) << (run.observations[i].holds ? "holds" : "FAILS");
      t << "\n";
    }
    for (const auto& run : runs) {
      t << "\nFig. 4 (" << run.result->options.setup << ", 5-contact precision grasp): nz, PCR, PGR\n";
      for (const auto& r : run.result->fig4) t << "  " << r.nz << "  " << r.pcr.value << "  " << r.pgr.value << "\n";
      t << "time: " << run.result->seconds << " s\n";
    }
    for (const auto& f : failures) {
      t << "FAILED " << f["job"].get<std::string>() << ": " << f["error"].get<std::string>()
        << (f.contains("reproduce") ? "  (reproduce: " + f["reproduce"].get<std::string>() + ")" : "") << "\n";
    }
    *ctx.out << t.str();
  }
  if (!failures.empty()) {
    *ctx.err << "graspq study: completed with " << failures.size() << " failed computation(s) (NaN in the figures); "
             << "reproducers in " << (dir / "failures").string() << "\n";
  }
  return failures.empty() ? 0 : kExitCompletedWithFailures;
}

}  // namespace

void RegisterStudyCommand(CLI::App& app, CommandAction* selected) {
  auto* study = app.add_subcommand("study", "Reproduce published experiments");
  study->require_subcommand(1);
  auto* cmd = study->add_subcommand(
      "paper",
      "The paper's simulated study (Figs. 4-7: PCR/PGR vs synergies, PGR/Q_F vs contacts, mu, f_max, "
      "fully vs underactuated) on the anthropomorphic hand; CSV + PNG/SVG per figure and a JSON check of "
      "the paper's observations");
  auto a = std::make_shared<StudyArgs>();
  cmd->add_option("--out", a->out_dir, "Output directory (created if needed)")->required();
  cmd->add_option("--hand", a->hand, "Hand URDF (default: the bundled anthropomorphic20)");
  cmd->add_option("--synergies", a->synergies_file,
                  "Synergy matrix file (nq x n): JSON/YAML (S_full of the SynGrasp reference data is found "
                  "automatically) or plain text rows; default: the hand's synergy basis");
  cmd->add_option("--synergies-key", a->synergies_key, "Field of the matrix in a JSON/YAML --synergies file");
  cmd->add_option("--synergy-basis", a->synergy_basis, "Named synergy basis of the hand (default pca)");
  cmd->add_option("--pcr-method", a->pcr_method, "PCR of each combination: bicchi_cost (paper, default) or exact");
  cmd->add_option("--reference", a->reference,
                  "graspq (default): graspq's set-up and definitions; syngrasp: first the paper's set-up as its "
                  "authors' SynGrasp script ran it (alpha = 0.5 contacts, Santello synergies, BruteForcePGR), then "
                  "graspq's, side by side in summary.json and the CSV files (column setup)")
      ->check(CLI::IsMember({"graspq", "syngrasp"}));
  cmd->add_flag("--statics", a->statics,
                "Also Q_F with force_limits = statics in Figs. 6, 7 (always on with --reference syngrasp)");
  cmd->add_option("--mu", a->friction, "Friction coefficient of Figs. 4, 5 and the f_max sweeps (default 0.8)");
  cmd->add_option("--fmax", a->max_force, "Force bound f_max [N] of Figs. 4, 5 and the mu sweeps (default 30)");
  cmd->add_option("--fmin", a->min_force, "Minimum normal force f_min [N] (default 1)");
  cmd->add_option("--mu-grid", a->friction_grid, "mu values of Figs. 6, 7 (default 0.3 0.5 0.8 1.0)")->delimiter(',');
  cmd->add_option("--fmax-grid", a->max_force_grid, "f_max values [N] of Figs. 6, 7 (default 10 20 30 40)")
      ->delimiter(',');
  cmd->add_option("--max-synergies", a->max_synergies, "Largest nz of Figs. 4, 5 (default 6)");
  cmd->add_option("--fig7-synergies", a->fig7_synergies, "nz of the underactuated PGR of Fig. 7 (default 3)");
  cmd->add_option("--power-contacts", a->power_contacts,
                  "Replace the 6 power-grasp contacts: finger:link:alpha,... (default thumb:3:0.5,thumb:4:1,"
                  "index:3:0.5,index:4:1,middle:3:0.5,middle:4:1)");
  cmd->add_option("--threads", a->threads, "Worker threads (default: all cores; results do not depend on it)");
  cmd->add_flag("--no-plots", a->no_plots, "Write the CSV and JSON files only");
  cmd->add_option("--plot-script", a->plot_script, "gnuplot script (default: the bundled scripts/plot_study.gp)");
  cmd->add_option("--test-fail-contacts", a->test_fail_contacts,
                  "Fault injection for tests: computations on grasps with N contacts fail")
      ->group("");  // hidden
  AddFormatOption(*cmd, &a->format);
  cmd->callback([selected, a]() { *selected = [a](const CommandContext& ctx) { return RunStudy(*a, ctx); }; });
  RegisterStudyValidationCommand(*study, selected);
}

}  // namespace graspq::app
