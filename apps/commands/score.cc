// `graspq score GRASP.json`: every quality measure that applies to a grasp given as contacts.
//
// Structure: ParseGraspDocument (apps/io/grasp_json.h) reads the file; BuildMeasures fills the
// "measures" object, one Add*Measures function per measure family (Q_ε of GWS_S/F/U here;
// robustness measures add theirs next to it); the JSON document or the table is built in full
// before printing.
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands/command.h"
#include "graspq/common/error.h"
#include "graspq/common/version.h"
#include "graspq/quality/epsilon.h"
#include "graspq/quality/wrench_space.h"
#include "io/grasp_json.h"
#include "io/robustness_json.h"
#include "io/uncertainty_json.h"
#include "io/output.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

using nlohmann::json;

struct ScoreArgs {
  std::string grasp;
  OutputFormat format = OutputFormat::kJson;
  std::string out;
  std::string cone;         // "" | linear | exact: overrides the file
  int edges = 0;            // 0: the file's
  std::string force_bound;  // "" | normal | magnitude
  double tolerance = -1.0;  // < 0: the default per cone model
  int max_queries = 20000;
  bool with_explicit = false;
  RobustnessCliOptions robustness;  // --pcr-method, PGR budget (apps/io/robustness_json.h)
};

void ApplyOverrides(const ScoreArgs& a, quality::Grasp* g) {
  if (a.cone == "linear") g->cone.model = quality::ConeModel::kLinear;
  if (a.cone == "exact") g->cone.model = quality::ConeModel::kExact;
  if (a.edges > 0) g->cone.edges = a.edges;
  if (a.force_bound == "normal") g->force_bound = quality::ForceBound::kNormal;
  if (a.force_bound == "magnitude") g->force_bound = quality::ForceBound::kMagnitude;
  g->cone.Validate();
}

/// Q_ε of GWS_S, GWS_F and (with an actuation matrix) GWS_U, by support-function queries; with
/// --explicit also the explicit reference method where it fits in memory.
void AddEpsilonMeasures(const ParsedGrasp& parsed, const std::optional<UncertaintySpec>& uncertainty,
                        const ScoreArgs& a, json* measures) {
  quality::EpsilonOptions options;
  if (a.tolerance >= 0.0) options.relative_tolerance = a.tolerance;
  options.max_support_queries = a.max_queries;
  std::vector<quality::WrenchSpace> spaces{quality::WrenchSpace::kS, quality::WrenchSpace::kF};
  // GWS_U needs an actuation matrix, or the hand's statics (force_limits statics, issue 22).
  if (parsed.grasp.actuation || parsed.grasp.statics)
    spaces.insert(spaces.begin() + 1, quality::WrenchSpace::kU);
  for (quality::WrenchSpace space : spaces) {
    const quality::WrenchSpaceModel model = quality::BuildWrenchSpace(parsed.grasp, space);
    json m = QualityResultToJson(quality::ComputeEpsilon(model, options));
    if (a.with_explicit) {
      if (model.statics) {
        m["explicit"] = {{"skipped", "the explicit method has no point set under force_limits statics"}};
      } else if (model.conventions.cone.model != quality::ConeModel::kLinear) {
        m["explicit"] = {{"skipped", "the explicit method needs a linear cone"}};
      } else if (quality::ExplicitPointCount(model) >
                 quality::ExplicitEpsilonOptions{}.max_points) {
        m["explicit"] = {{"skipped", "too many Minkowski points (" +
                                         std::to_string(quality::ExplicitPointCount(model)) + ")"}};
      } else {
        m["explicit"] = QualityResultToJson(quality::ComputeEpsilonExplicit(model));
      }
    }
    // The worst case over the document's contact uncertainty (apps/io/uncertainty_json.h).
    if (uncertainty) m["worst_case"] = WorstCaseMeasure(parsed.grasp, space, *uncertainty, options);
    (*measures)[quality::MeasureName(space)] = m;
  }
}

/// The "measures" object: every measure that applies to the grasp. Each measure family adds its
/// entries here (robustness measures: parse `doc` with apps/io/robustness_json.h and add "PCR",
/// "PGR").
json BuildMeasures(const ParsedGrasp& parsed, const json& doc, const std::string& source, const ScoreArgs& a) {
  json measures = json::object();
  AddEpsilonMeasures(parsed, ParseUncertainty(doc, source, parsed.length_to_m), a, &measures);
  return measures;
}

json BuildDocument(const ScoreArgs& a) {
  const std::string source = a.grasp == "-" ? "<stdin>" : a.grasp;
  const json doc = ParseJsonText(ReadFileOrStdin(a.grasp), source);
  GraspParseOptions options;
  options.extra_fields = RobustnessFieldNames();  // parsed by apps/io/robustness_json.h
  ParsedGrasp parsed = ParseGraspDocument(doc, source, options);
  ApplyOverrides(a, &parsed.grasp);
  const quality::WrenchConventions conventions = quality::ResolveConventions(parsed.grasp);
  json out;
  out["graspq"] = {{"version", kVersion}, {"command", "score"}};
  out["source"] = source;
  out["measures"] = BuildMeasures(parsed, doc, source, a);
  // PCR, PGR and the controllable internal forces when the file gives hand_jacobian (same c and ρ).
  const json forces = AddRobustnessMeasures(doc, source, parsed.grasp.contacts,
                                            conventions.reference_point, conventions.torque_radius,
                                            parsed.length_to_m, a.robustness, &out["measures"]);
  if (!forces.is_null()) out["internal_forces"] = forces;
  json conv = ConventionsToJson(conventions);
  if (parsed.grasp.actuation) {
    json rows = json::array();
    for (Eigen::Index r = 0; r < parsed.grasp.actuation->rows(); ++r) {
      json row = json::array();
      for (Eigen::Index c = 0; c < parsed.grasp.actuation->cols(); ++c) {
        row.push_back((*parsed.grasp.actuation)(r, c));
      }
      rows.push_back(row);
    }
    conv["actuation"] = rows;
  }
  if (parsed.length_to_m != 1.0) conv["file_length_unit_in_m"] = parsed.length_to_m;
  out["conventions"] = conv;
  out["contacts"] = ContactsToJson(parsed);
  return out;
}

std::string Fixed(double v, int precision = 6) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string Pad(const std::string& s, std::size_t width) {
  return s.size() >= width ? s + " " : s + std::string(width - s.size(), ' ');
}

std::string StatusText(const json& m) {
  if (!m.contains("status")) return "";
  std::string s = m["status"].get<std::string>();
  for (char& ch : s) ch = ch == '_' ? ' ' : ch;
  if (m.contains("converged") && !m["converged"].get<bool>()) s += " (not converged)";
  return s;
}

std::string Table(const json& j) {
  std::ostringstream s;
  const json& conv = j["conventions"];
  const json& contacts = j["contacts"];
  auto v3 = [](const json& a) {
    return "(" + Fixed(a[0].get<double>(), 4) + ", " + Fixed(a[1].get<double>(), 4) + ", " +
           Fixed(a[2].get<double>(), 4) + ")";
  };
  auto words = [](std::string t) {
    for (char& ch : t) ch = ch == '_' ? ' ' : ch;
    return t;
  };
  const json& cone = conv["cone"];
  s << "graspq score  " << j["source"].get<std::string>() << "\n";
  s << "  " << contacts.size() << " contacts, "
    << (cone["model"] == "linear"
            ? "linear friction cones (" + std::to_string(cone["edges"].get<int>()) + " edges)"
            : std::string("exact friction cones"))
    << ", force bound: " << conv["force_bound_meaning"].get<std::string>() << "\n";
  s << "  reference point c = " << v3(conv["reference_point"]) << " m ("
    << words(conv["reference_point_source"].get<std::string>()) << ")\n";
  s << "  torque radius rho = " << Fixed(conv["torque_radius"].get<double>(), 4) << " m ("
    << words(conv["torque_radius_source"].get<std::string>())
    << "); wrench w = [f; (p - c) x f / rho] in N\n\n";

  s << "  " << Pad("contact", 9) << Pad("finger", 10) << Pad("link", 15) << Pad("model", 13)
    << Pad("mu", 7) << "f_max [N]\n";
  for (const json& c : contacts) {
    std::string fmax = Fixed(c["max_force"].get<double>(), 3);
    if (c["max_force_source"] != "file")
      fmax += " (" + c["max_force_source"].get<std::string>() + ")";
    s << "  " << Pad(std::to_string(c["index"].get<int>()), 9)
      << Pad(c["finger"].get<std::string>().empty() ? "-" : c["finger"].get<std::string>(), 10)
      << Pad(c["link"].get<std::string>().empty() ? "-" : c["link"].get<std::string>(), 15)
      << Pad(words(c["model"].get<std::string>()), 13)
      << Pad(Fixed(c["friction"].get<double>(), 3), 7) << fmax << "\n";
  }
  if (conv.contains("actuation")) {
    const json& A = conv["actuation"];
    s << "\n  actuation A (" << A.size() << " actuators x " << contacts.size() << " contacts):";
    for (const json& row : A) {
      s << "  [";
      for (std::size_t k = 0; k < row.size(); ++k) {
        std::ostringstream e;
        e << row[k].get<double>();
        s << (k ? " " : "") << e.str();
      }
      s << "]";
    }
    s << "\n";
  }
  s << "\n  " << Pad("measure", 9) << Pad("Q [N]", 14) << Pad("lower", 14) << Pad("upper", 14)
    << Pad("status", 20) << "queries\n";
  std::vector<std::string> order;
  for (const char* k : {"Q_S", "Q_U", "Q_F"}) {
    if (j["measures"].contains(k)) order.push_back(k);
  }
  for (auto it = j["measures"].begin(); it != j["measures"].end(); ++it) {
    if (it.key() != "Q_S" && it.key() != "Q_U" && it.key() != "Q_F") order.push_back(it.key());
  }
  for (const std::string& key : order) {
    const json& m = j["measures"][key];
    auto num = [&](const char* key) {
      return m.contains(key) && m[key].is_number() ? Fixed(m[key].get<double>()) : std::string("-");
    };
    s << "  " << Pad(key, 9) << Pad(num("value"), 14) << Pad(num("lower"), 14)
      << Pad(num("upper"), 14) << Pad(StatusText(m), 20)
      << (m.contains("support_queries") ? std::to_string(m["support_queries"].get<int>()) : "-")
      << "\n";
    if (m.contains("explicit") && m["explicit"].contains("value")) {
      const json& e = m["explicit"];
      s << "  " << Pad("", 9) << "explicit method: " << Fixed(e["value"].get<double>()) << " from "
        << e["points"].get<std::int64_t>() << " points in " << Fixed(e["seconds"].get<double>(), 3)
        << " s (support queries: " << Fixed(m["seconds"].get<double>(), 4) << " s)\n";
    }
  }
  const json& ms = j["measures"];
  if (ms.contains("Q_S") && ms.contains("Q_F")) {
    s << "\n  Q_S = radius of the largest wrench ball when the contact forces share one bound;\n"
      << "  Q_F = when each contact has its own bound";
    if (ms.contains("Q_U"))
      s << ";\n  Q_U = when each actuator has its own bound (its contacts share it)";
    s << ".\n";
  }
  return s.str();
}

}  // namespace

void RegisterScoreCommand(CLI::App& app, CommandAction* selected) {
  auto* cmd = app.add_subcommand(
      "score",
      "Score a grasp (contacts JSON) with every quality measure that applies (Q_S, Q_F, Q_U)");
  auto a = std::make_shared<ScoreArgs>();
  cmd->add_option("grasp", a->grasp, "Grasp JSON file (docs/formats/grasp.md), or - for stdin")
      ->required();
  AddFormatOption(*cmd, &a->format);
  cmd->add_option("--out", a->out, "Write the output to FILE (atomically) instead of stdout");
  cmd->add_option("--cone", a->cone, "Override the file's friction-cone model: linear or exact")
      ->check(CLI::IsMember({"linear", "exact"}));
  cmd->add_option("--edges", a->edges, "Override the number of linear-cone edges (3..4096)")
      ->check(app::InRange(3, 4096));
  cmd->add_option("--force-bound", a->force_bound, "Override the force bound: normal or magnitude")
      ->check(CLI::IsMember({"normal", "magnitude"}));
  cmd->add_option(
         "--tolerance", a->tolerance,
         "Relative tolerance (upper - lower)/upper of Q (default 1e-9 linear, 1e-6 exact cones)")
      ->check(app::InRange(0, 1, true));
  cmd->add_option("--max-queries", a->max_queries,
                  "Support-query budget per measure (default 20000)")
      ->check(app::Positive());
  cmd->add_flag("--explicit", a->with_explicit,
                "Also run the explicit Minkowski-hull reference method where it fits in memory");
  AddRobustnessOptions(*cmd, &a->robustness);
  cmd->callback([selected, a]() {
    *selected = [a](const CommandContext& ctx) -> int {
      const json doc = BuildDocument(*a);
      const std::string text = a->format == OutputFormat::kTable ? Table(doc) : doc.dump(2) + "\n";
      if (a->out.empty()) {
        *ctx.out << text;
      } else {
        WriteFileAtomically(a->out, text);
      }
      return 0;
    };
  });
}

}  // namespace graspq::app
