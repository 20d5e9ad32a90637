#include "graspq/experiments/actuation_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>

#include <yaml-cpp/yaml.h>

#include "graspq/common/error.h"
#include "graspq/experiments/csv.h"
#include "graspq/planner/scoring.h"

namespace graspq::experiments {
namespace {

std::string Where(const std::string& file, const std::string& field) { return file + ": " + field; }

double YamlNumber(const YAML::Node& n, const std::string& where) {
  GRASPQ_THROW_UNLESS(n.IsScalar(), where, ": expected a number");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    throw InputError(where + ": '" + n.Scalar() + "' is not a number");
  }
  GRASPQ_THROW_UNLESS(std::isfinite(v), where, ": ", v, " is not finite");
  return v;
}

std::string YamlString(const YAML::Node& n, const std::string& where) {
  GRASPQ_THROW_UNLESS(n.IsScalar(), where, ": expected a string");
  return n.Scalar();
}

void CheckKeys(const YAML::Node& n, const std::vector<std::string>& allowed, const std::string& where) {
  GRASPQ_THROW_UNLESS(n.IsMap(), where, ": expected a mapping");
  for (const auto& kv : n) {
    const std::string k = kv.first.Scalar();
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(where + ": unknown key '" + k + "' (expected " + list + ")");
    }
  }
}

/// The hand's own closing motion c = Σ_a closing_sign_a · ratios_a (nq).
Eigen::VectorXd ClosingMotion(const kinematics::HandModel& hand) {
  Eigen::VectorXd c = Eigen::VectorXd::Zero(hand.nq());
  for (const auto& a : hand.actuators) c += a.closing_sign * a.ratios;
  return c;
}

double ProjectedSign(const Eigen::VectorXd& c, const Eigen::VectorXd& ratios) {
  const double d = c.dot(ratios);
  const double tol = 1e-12 * std::max(1.0, c.norm() * ratios.norm());
  return d > tol ? 1.0 : d < -tol ? -1.0 : 0.0;
}

}  // namespace

const char* SchemeKindName(SchemeKind kind) {
  switch (kind) {
    case SchemeKind::kSynergies: return "synergies";
    case SchemeKind::kFullyActuated: return "fully_actuated";
    case SchemeKind::kActuators: return "actuators";
    case SchemeKind::kCustom: return "custom";
  }
  return "?";
}

std::vector<ActuationScheme> LoadSchemes(const std::string& path, const kinematics::HandModel& hand) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError("schemes file '" + path + "': cannot be read");
  } catch (const YAML::Exception& e) {
    throw InputError("schemes file '" + path + "': not valid YAML/JSON: " + e.what());
  }
  const std::string file = path;
  YAML::Node list;
  if (root.IsSequence()) {
    list = root;
  } else {
    CheckKeys(root, {"format", "hand", "schemes"}, file);
    if (root["format"]) {
      GRASPQ_THROW_UNLESS(YamlString(root["format"], Where(file, "format")) == "graspq-schemes/1", file,
                          ": format '", root["format"].Scalar(), "' is not 'graspq-schemes/1'");
    }
    list = root["schemes"];
  }
  GRASPQ_THROW_UNLESS(list && list.IsSequence() && list.size() > 0, file, ": schemes: expected a non-empty list");
  std::vector<ActuationScheme> out;
  std::set<std::string> names;
  auto add = [&](const ActuationScheme& s, const std::string& where) {
    GRASPQ_THROW_UNLESS(names.insert(s.name).second, where, ": duplicate scheme name '", s.name, "'");
    out.push_back(s);
  };
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = Where(file, "schemes[" + std::to_string(i) + "]");
    const YAML::Node s = list[i];
    CheckKeys(s, {"name", "kind", "basis", "synergies", "inputs", "matrix", "input_names"}, where);
    GRASPQ_THROW_UNLESS(s["name"], where, ": name: missing");
    GRASPQ_THROW_UNLESS(s["kind"], where, ": kind: missing (synergies, fully_actuated, actuators, custom)");
    ActuationScheme scheme;
    scheme.name = YamlString(s["name"], where + ".name");
    GRASPQ_THROW_UNLESS(!scheme.name.empty() && scheme.name.find_first_of(",\"\n") == std::string::npos, where,
                        ".name: '", scheme.name, "' must be non-empty without commas, quotes or newlines");
    const std::string kind = YamlString(s["kind"], where + ".kind");
    auto only = [&](const std::vector<std::string>& keys) {
      std::vector<std::string> allowed = {"name", "kind"};
      allowed.insert(allowed.end(), keys.begin(), keys.end());
      CheckKeys(s, allowed, where + " (kind " + kind + ")");
    };
    if (kind == "synergies") {
      only({"basis", "synergies"});
      scheme.kind = SchemeKind::kSynergies;
      GRASPQ_THROW_UNLESS(!hand.synergies.empty(), where, ": hand '", hand.name, "' has no synergy basis");
      scheme.basis = s["basis"] ? YamlString(s["basis"], where + ".basis") : hand.synergies.front().name;
      const kinematics::SynergyBasis& b = hand.Synergy(scheme.basis);
      GRASPQ_THROW_UNLESS(s["synergies"], where, ".synergies: missing (nz or a list of nz)");
      std::vector<int> nzs;
      if (s["synergies"].IsSequence()) {
        for (std::size_t k = 0; k < s["synergies"].size(); ++k) {
          nzs.push_back(static_cast<int>(YamlNumber(s["synergies"][k], where + ".synergies[" + std::to_string(k) + "]")));
        }
        GRASPQ_THROW_UNLESS(!nzs.empty(), where, ".synergies: empty list");
      } else {
        nzs.push_back(static_cast<int>(YamlNumber(s["synergies"], where + ".synergies")));
      }
      for (int nz : nzs) {
        GRASPQ_THROW_UNLESS(nz >= 1 && nz <= b.S.cols(), where, ".synergies: nz = ", nz, " is outside 1..", b.S.cols(),
                            " (columns of basis '", b.name, "')");
        ActuationScheme e = scheme;
        e.synergies = nz;
        if (s["synergies"].IsSequence()) e.name = scheme.name + std::to_string(nz);
        add(e, where);
      }
      continue;
    }
    if (kind == "fully_actuated") {
      only({});
      scheme.kind = SchemeKind::kFullyActuated;
    } else if (kind == "actuators") {
      only({});
      scheme.kind = SchemeKind::kActuators;
    } else if (kind == "custom") {
      only({"inputs", "matrix", "input_names"});
      scheme.kind = SchemeKind::kCustom;
      GRASPQ_THROW_UNLESS(static_cast<bool>(s["inputs"]) != static_cast<bool>(s["matrix"]), where,
                          ": a custom scheme needs exactly one of 'inputs' and 'matrix'");
      if (s["inputs"]) {
        GRASPQ_THROW_UNLESS(s["inputs"].IsSequence() && s["inputs"].size() > 0, where, ".inputs: expected a non-empty list");
        for (std::size_t k = 0; k < s["inputs"].size(); ++k) {
          const std::string w = where + ".inputs[" + std::to_string(k) + "]";
          const YAML::Node in = s["inputs"][k];
          CheckKeys(in, {"name", "ratios", "closing_sign", "adaptive"}, w);
          SchemeInput input;
          input.name = in["name"] ? YamlString(in["name"], w + ".name") : "input" + std::to_string(k);
          GRASPQ_THROW_UNLESS(in["ratios"], w, ".ratios: missing");
          input.ratios = Eigen::VectorXd::Zero(hand.nq());
          if (in["ratios"].IsMap()) {
            for (const auto& kv : in["ratios"]) {
              const std::string joint = kv.first.Scalar();
              input.ratios[hand.QIndex(joint)] = YamlNumber(kv.second, w + ".ratios." + joint);
            }
          } else {
            GRASPQ_THROW_UNLESS(in["ratios"].IsSequence() && in["ratios"].size() == static_cast<std::size_t>(hand.nq()),
                                w, ".ratios: expected a mapping joint: ratio or a list of nq = ", hand.nq(), " numbers");
            for (int q = 0; q < hand.nq(); ++q) {
              input.ratios[q] = YamlNumber(in["ratios"][static_cast<std::size_t>(q)], w + ".ratios[" + std::to_string(q) + "]");
            }
          }
          GRASPQ_THROW_UNLESS(input.ratios.cwiseAbs().maxCoeff() > 0, w, ".ratios: all zero");
          if (in["closing_sign"]) {
            const double cs = YamlNumber(in["closing_sign"], w + ".closing_sign");
            GRASPQ_THROW_UNLESS(cs == 1 || cs == -1 || cs == 0, w, ".closing_sign: ", cs, " is not 1, -1 or 0");
            input.closing_sign = cs;
          }
          if (in["adaptive"]) {
            try {
              input.adaptive = in["adaptive"].as<bool>();
            } catch (const YAML::Exception&) {
              throw InputError(w + ".adaptive: expected true or false");
            }
          }
          scheme.inputs.push_back(input);
        }
      } else {
        const YAML::Node m = s["matrix"];
        GRASPQ_THROW_UNLESS(m.IsSequence() && m.size() == static_cast<std::size_t>(hand.nq()), where,
                            ".matrix: expected nq = ", hand.nq(), " rows (one per joint, joint_order), got ",
                            m.IsSequence() ? m.size() : 0);
        std::size_t cols = 0;
        for (std::size_t r = 0; r < m.size(); ++r) {
          const std::string w = where + ".matrix[" + std::to_string(r) + "]";
          GRASPQ_THROW_UNLESS(m[r].IsSequence() && m[r].size() > 0, w, ": expected a list of numbers");
          if (r == 0) cols = m[r].size();
          GRASPQ_THROW_UNLESS(m[r].size() == cols, w, ": has ", m[r].size(), " entries, row 0 has ", cols);
        }
        std::vector<std::string> names;
        if (s["input_names"]) {
          GRASPQ_THROW_UNLESS(s["input_names"].IsSequence() && s["input_names"].size() == cols, where,
                              ".input_names: expected ", cols, " names");
          for (std::size_t c = 0; c < cols; ++c) names.push_back(YamlString(s["input_names"][c], where + ".input_names"));
        }
        for (std::size_t c = 0; c < cols; ++c) {
          SchemeInput input;
          input.name = names.empty() ? "input" + std::to_string(c) : names[c];
          input.ratios = Eigen::VectorXd::Zero(hand.nq());
          for (std::size_t r = 0; r < m.size(); ++r) {
            input.ratios[static_cast<Eigen::Index>(r)] =
                YamlNumber(m[r][c], where + ".matrix[" + std::to_string(r) + "][" + std::to_string(c) + "]");
          }
          GRASPQ_THROW_UNLESS(input.ratios.cwiseAbs().maxCoeff() > 0, where, ".matrix: column ", c, " is all zero");
          scheme.inputs.push_back(input);
        }
      }
    } else {
      throw InputError(where + ".kind: '" + kind + "' is not synergies, fully_actuated, actuators or custom");
    }
    add(scheme, where);
  }
  return out;
}

SchemeHand ApplyScheme(const kinematics::HandModel& hand, const ActuationScheme& scheme) {
  SchemeHand out;
  out.hand = hand;
  const Eigen::VectorXd c = ClosingMotion(hand);
  std::vector<kinematics::Actuator> acts;
  auto make = [&](const std::string& name, const Eigen::VectorXd& ratios, std::optional<double> sign, bool adaptive) {
    kinematics::Actuator a;
    a.name = name;
    a.ratios = ratios;
    a.closing_sign = sign ? *sign : ProjectedSign(c, ratios);
    a.adaptive = adaptive;
    // Unknown: the planner's force bounds come from the joint torque limits, not from actuator efforts.
    a.effort = std::numeric_limits<double>::infinity();
    acts.push_back(a);
  };
  switch (scheme.kind) {
    case SchemeKind::kSynergies: {
      const kinematics::SynergyBasis& b = hand.Synergy(scheme.basis.empty() ? hand.synergies.front().name : scheme.basis);
      GRASPQ_THROW_UNLESS(scheme.synergies >= 1 && scheme.synergies <= b.S.cols(), "scheme '", scheme.name, "': nz = ",
                          scheme.synergies, " is outside 1..", b.S.cols());
      for (int k = 0; k < scheme.synergies; ++k) make(b.name + "[" + std::to_string(k) + "]", b.S.col(k), std::nullopt, true);
      out.preshape.mode = b.name;
      out.preshape.synergies = scheme.synergies;
      break;
    }
    case SchemeKind::kFullyActuated:
      for (int k = 0; k < hand.nq(); ++k) {
        make(hand.QName(k), Eigen::VectorXd::Unit(hand.nq(), k), std::nullopt, true);
      }
      out.preshape.mode = "actuators";
      break;
    case SchemeKind::kActuators:
      acts = hand.actuators;
      out.preshape.mode = "actuators";
      break;
    case SchemeKind::kCustom:
      GRASPQ_THROW_UNLESS(!scheme.inputs.empty(), "scheme '", scheme.name, "': no inputs");
      for (const auto& in : scheme.inputs) {
        GRASPQ_THROW_UNLESS(in.ratios.size() == hand.nq(), "scheme '", scheme.name, "': input '", in.name, "' has ",
                            in.ratios.size(), " ratios, the hand has nq = ", hand.nq());
        make(in.name, in.ratios, in.closing_sign, in.adaptive);
      }
      out.preshape.mode = "actuators";
      break;
  }
  out.hand.actuators = acts;
  out.inputs = static_cast<int>(acts.size());
  return out;
}

void BenchmarkOptions::Validate() const {
  GRASPQ_THROW_UNLESS(grasps >= 1, "grasps = ", grasps, " must be ≥ 1");
  GRASPQ_THROW_UNLESS(samples >= 1, "samples = ", samples, " must be ≥ 1");
  GRASPQ_THROW_UNLESS(std::isfinite(time_limit) && time_limit > 0, "time limit = ", time_limit, " must be > 0");
  GRASPQ_THROW_UNLESS(threads >= 0, "threads = ", threads, " must be ≥ 0");
  GRASPQ_THROW_UNLESS(std::isfinite(friction) && friction >= 0, "friction = ", friction, " must be ≥ 0");
  GRASPQ_THROW_UNLESS(pgr_max_evaluations >= 0, "pgr_max_evaluations = ", pgr_max_evaluations, " must be ≥ 0");
}

RunRecord RunBenchmark(const SchemeHand& sh, const std::string& scheme_name, const objects::ObjectModel& object,
                       const std::string& object_label, const BenchmarkOptions& o,
                       std::vector<planner::CandidateFailure>* failures) {
  o.Validate();
  const auto t0 = std::chrono::steady_clock::now();
  planner::PlannerOptions po;
  po.objective = o.objective;
  po.grasps = o.grasps;
  po.max_samples = o.samples;
  po.time_limit = o.time_limit;
  po.seed = o.seed;
  po.threads = o.threads;
  po.preshape = sh.preshape;
  po.scoring.friction = o.friction;
  po.scoring.pgr_max_evaluations = o.pgr_max_evaluations;
  po.refinement.enabled = o.refine;
  po.approach.enabled = false;
  po.before_objective = o.before_objective;
  planner::PlanningScene scene;
  if (o.table) scene = planner::ObjectOnTable(object);
  planner::PlanResult r = planner::PlanGrasps(sh.hand, object, scene, po);
  RunRecord rec;
  rec.numerical_failures = r.failures.size();
  if (failures) {
    for (auto& f : r.failures) failures->push_back(std::move(f));
  }
  rec.scheme = scheme_name;
  rec.object = object_label;
  rec.seed = o.seed;
  rec.inputs = sh.inputs;
  rec.status = planner::PlanStatusName(r.status);
  rec.grasps = static_cast<int>(r.grasps.size());
  rec.samples = r.summary.samples;
  rec.accepted = r.summary.accepted;
  rec.force_closure_rate = rec.samples ? static_cast<double>(rec.accepted) / static_cast<double>(rec.samples) : 0.0;
  rec.stop_reason = r.summary.stop_reason;
  rec.plan_seconds = r.summary.total_seconds;
  rec.best_pgr = o.robustness ? 0.0 : std::nan("");
  for (const auto& g : r.grasps) {
    rec.force_closure_grasps += g.force_closure ? 1 : 0;
    rec.best_q_u = std::max(rec.best_q_u, g.measures.q_u.value);
    rec.best_q_f = std::max(rec.best_q_f, g.measures.q_f.value);
    if (o.robustness) {
      std::optional<quality::PgrResult> pgr = g.measures.pgr;
      try {
        if (!pgr) pgr = planner::ComputeMeasures(g.model, po.scoring, true).pgr;
      } catch (const std::exception& e) {  // stays local: this grasp has no PGR, the run goes on
        ++rec.numerical_failures;
        if (failures) {
          planner::CandidateFailure f;
          f.candidate = g.candidate;
          f.phase = "robustness";
          f.message = e.what();
          f.sample = g.sample;
          f.model = g.model;
          failures->push_back(std::move(f));
        }
      }
      if (pgr) rec.best_pgr = std::max(rec.best_pgr, pgr->value);
    }
  }
  rec.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rec;
}

// ---- runs.csv --------------------------------------------------------------------------------------------

namespace {
const std::vector<std::string> kRunColumns = {
    "scheme",   "object",   "seed",  "inputs",   "status",  "grasps", "force_closure_grasps", "best_q_u", "best_q_f",
    "best_pgr", "samples",  "accepted", "force_closure_rate", "stop_reason", "plan_seconds", "seconds",
    "numerical_failures"};
/// Columns of runs.csv files written before numerical_failures was added (still read: 0 failures).
const std::vector<std::string> kRunColumnsWithoutFailures(kRunColumns.begin(), kRunColumns.end() - 1);
}

std::string RunsCsvHeader() { return CsvLine(kRunColumns); }

std::string RunCsvLine(const RunRecord& r) {
  return CsvLine({r.scheme, r.object, std::to_string(r.seed), std::to_string(r.inputs), r.status, std::to_string(r.grasps),
                  std::to_string(r.force_closure_grasps), CsvNumber(r.best_q_u), CsvNumber(r.best_q_f),
                  CsvNumber(r.best_pgr), std::to_string(r.samples), std::to_string(r.accepted),
                  CsvNumber(r.force_closure_rate), r.stop_reason, CsvNumber(r.plan_seconds), CsvNumber(r.seconds),
                  std::to_string(r.numerical_failures)});
}

std::vector<RunRecord> ParseRunsCsv(const std::string& text, const std::string& what) {
  const auto rows = ParseCsv(text, what);
  GRASPQ_THROW_UNLESS(!rows.empty() && (rows.front() == kRunColumns || rows.front() == kRunColumnsWithoutFailures),
                      what, ": line 1 is not the runs.csv header (", RunsCsvHeader().substr(0, RunsCsvHeader().size() - 1),
                      ")");
  const std::size_t columns = rows.front().size();
  std::vector<RunRecord> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& f = rows[i];
    const std::string where = what + ": line " + std::to_string(i + 1);
    GRASPQ_THROW_UNLESS(f.size() == columns, where, ": ", f.size(), " fields, expected ", columns);
    auto num = [&](std::size_t k) {
      const std::string& s = f[k];
      if (s == "nan") return std::nan("");
      std::size_t used = 0;
      double v = 0;
      try {
        v = std::stod(s, &used);
      } catch (const std::logic_error&) {
        used = 0;
      }
      GRASPQ_THROW_UNLESS(used == s.size() && !s.empty(), where, ": ", kRunColumns[k], " = '", s, "' is not a number");
      return v;
    };
    RunRecord r;
    r.scheme = f[0];
    r.object = f[1];
    r.seed = static_cast<std::uint64_t>(num(2));
    r.inputs = static_cast<int>(num(3));
    r.status = f[4];
    r.grasps = static_cast<int>(num(5));
    r.force_closure_grasps = static_cast<int>(num(6));
    r.best_q_u = num(7);
    r.best_q_f = num(8);
    r.best_pgr = num(9);
    r.samples = static_cast<std::uint64_t>(num(10));
    r.accepted = static_cast<std::uint64_t>(num(11));
    r.force_closure_rate = num(12);
    r.stop_reason = f[13];
    r.plan_seconds = num(14);
    r.seconds = num(15);
    if (columns > 16) r.numerical_failures = static_cast<std::uint64_t>(num(16));
    out.push_back(r);
  }
  return out;
}

// ---- summary ---------------------------------------------------------------------------------------------

Quartiles ComputeQuartiles(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  Quartiles q;
  q.n = static_cast<int>(v.size());
  if (v.empty()) {
    q.min = q.q1 = q.median = q.q3 = q.max = std::nan("");
    return q;
  }
  std::sort(v.begin(), v.end());
  auto at = [&](double p) {
    const double h = (static_cast<double>(v.size()) - 1.0) * p;
    const std::size_t lo = static_cast<std::size_t>(std::floor(h));
    const std::size_t hi = std::min(lo + 1, v.size() - 1);
    return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  q.min = v.front();
  q.q1 = at(0.25);
  q.median = at(0.5);
  q.q3 = at(0.75);
  q.max = v.back();
  return q;
}

std::vector<SchemeSummary> SummarizeRuns(const std::vector<RunRecord>& runs, const std::vector<std::string>& order) {
  std::vector<SchemeSummary> out;
  for (const auto& name : order) {
    SchemeSummary s;
    s.scheme = name;
    std::vector<double> qu, pgr, fc, sec;
    for (const auto& r : runs) {
      if (r.scheme != name) continue;
      ++s.runs;
      s.inputs = r.inputs;
      qu.push_back(r.best_q_u);
      pgr.push_back(r.best_pgr);
      fc.push_back(r.force_closure_rate);
      sec.push_back(r.seconds);
    }
    s.best_q_u = ComputeQuartiles(qu);
    s.best_pgr = ComputeQuartiles(pgr);
    s.force_closure_rate = ComputeQuartiles(fc);
    s.seconds = ComputeQuartiles(sec);
    out.push_back(s);
  }
  return out;
}

std::string SummaryCsv(const std::vector<SchemeSummary>& summary) {
  std::vector<std::string> header = {"scheme", "inputs", "runs"};
  for (const char* m : {"best_q_u", "best_pgr", "force_closure_rate", "seconds"}) {
    for (const char* s : {"n", "min", "q1", "median", "q3", "max"}) header.push_back(std::string(m) + "_" + s);
  }
  std::string text = CsvLine(header);
  for (const auto& s : summary) {
    std::vector<std::string> f = {s.scheme, std::to_string(s.inputs), std::to_string(s.runs)};
    for (const Quartiles* q : {&s.best_q_u, &s.best_pgr, &s.force_closure_rate, &s.seconds}) {
      f.push_back(std::to_string(q->n));
      for (double v : {q->min, q->q1, q->median, q->q3, q->max}) f.push_back(CsvNumber(v));
    }
    text += CsvLine(f);
  }
  return text;
}

}  // namespace graspq::experiments
