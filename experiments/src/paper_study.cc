#include "graspq/experiments/paper_study.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <tuple>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "graspq/common/error.h"
#include "graspq/experiments/csv.h"
#include "graspq/kinematics/synergy.h"
#include "graspq/kinematics/hand_model.h"
#include "graspq/planner/hand_statics.h"
#include "graspq/planner/parallel.h"
#include "graspq/quality/pgr_syngrasp.h"
#include "graspq/quality/stiffness.h"

namespace graspq::experiments {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string CombinationLetters(const std::vector<quality::ContactState>& states) {
  std::string s;
  for (auto st : states) {
    s += st == quality::ContactState::kSticking ? 'S' : st == quality::ContactState::kSliding ? 'L' : 'D';
  }
  return s;
}

void CheckGrid(const std::vector<double>& grid, const char* field, double min_exclusive, double min_inclusive) {
  GRASPQ_THROW_UNLESS(!grid.empty(), "study options: ", field, " is empty");
  for (size_t i = 0; i < grid.size(); ++i) {
    GRASPQ_THROW_UNLESS(std::isfinite(grid[i]) && grid[i] > min_exclusive && grid[i] >= min_inclusive,
                        "study options: ", field, "[", i, "] = ", grid[i], " is out of range");
  }
}

/// What one job computes.
enum class JobKind { kPcr, kPgr, kQf, kQu, kQfStatics };
const char* JobKindName(JobKind kind) {
  static const char* const kNames[] = {"PCR", "PGR", "Q_F", "Q_U", "Q_F(statics)"};
  return kNames[static_cast<int>(kind)];
}

/// Key of a unique computation: kind, grasp index, μ, f_max, nz (−1 = fully actuated).
using JobKey = std::tuple<int, int, double, double, int>;

struct JobOutput {
  RobustnessValue robustness;
  EpsilonValue epsilon;
};

}  // namespace

Eigen::VectorXd PaperReferencePosture() {
  Eigen::VectorXd q(20);
  q << -0.9825865684823639, 1.7595678201068148, -0.4304627215599208, 0.0915916834713841, 0.45333636760190343,
      0.46653204003106585, 1.059788503913098, 0.7065256692753987, 0, 0.4953975734698601, 1.0600668962198414,
      0.7067112641465609, -0.22291111676501238, 0.5913906823295481, 1.2681464016582231, 0.8454309344388153,
      -0.5282730623203653, 0.8393884488817642, 1.1513236485495593, 0.7675490990330395;
  return q;
}

Eigen::MatrixXd LoadStudySynergyMatrix(const std::string& path, int nq, const std::string& key) {
  auto ends_with = [&](const std::string& suffix) {
    return path.size() >= suffix.size() && path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  Eigen::MatrixXd S;
  if (ends_with(".json") || ends_with(".yaml") || ends_with(".yml")) {
    std::string field = key;
    if (field.empty()) {
      YAML::Node root;
      try {
        root = YAML::LoadFile(path);
      } catch (const YAML::Exception& e) {
        throw InputError(internal::Concat("synergy file '", path, "': ", e.what()));
      }
      if (root.IsMap() && root["S_full"]) field = "S_full";
    }
    S = kinematics::LoadMatrixFile(path, field);
  } else {
    std::ifstream in(path);
    GRASPQ_THROW_UNLESS(in.good(), "synergy file '", path, "': cannot be read");
    std::vector<std::vector<double>> rows;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
      ++line_no;
      for (char& c : line) {
        if (c == ',' || c == '\t' || c == '\r') c = ' ';
      }
      const size_t first = line.find_first_not_of(' ');
      if (first == std::string::npos || line[first] == '#') continue;
      std::istringstream fields(line);
      std::vector<double> row;
      std::string tok;
      while (fields >> tok) {
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        GRASPQ_THROW_UNLESS(end != tok.c_str() && *end == '\0' && std::isfinite(v), "synergy file '", path, "': line ",
                            line_no, ": '", tok, "' is not a finite number");
        row.push_back(v);
      }
      GRASPQ_THROW_UNLESS(rows.empty() || row.size() == rows.front().size(), "synergy file '", path, "': line ", line_no,
                          " has ", row.size(), " numbers, the first row has ", rows.front().size());
      rows.push_back(row);
    }
    GRASPQ_THROW_UNLESS(!rows.empty(), "synergy file '", path, "': no matrix rows");
    S.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(rows.front().size()));
    for (size_t i = 0; i < rows.size(); ++i) {
      for (size_t j = 0; j < rows[i].size(); ++j) S(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
    }
  }
  GRASPQ_THROW_UNLESS(S.rows() == nq, "synergy file '", path, "': matrix has ", S.rows(), " rows, the hand has nq = ", nq,
                      " joints");
  GRASPQ_THROW_UNLESS(S.cols() >= 1 && S.allFinite(), "synergy file '", path, "': matrix has no columns or non-finite entries");
  return S;
}

quality::PcrOptions DefaultStudyPcrOptions() {
  quality::PcrOptions p;
  p.method = quality::PcrMethod::kBicchiCost;
  return p;
}

std::vector<StudyGraspSpec> PaperGrasps(const std::vector<std::string>& fingers, int distal_link,
                                        double precision_alpha) {
  GRASPQ_THROW_UNLESS(fingers.size() == 5, "study: expected 5 finger names (thumb, index, middle, ring, little), got ",
                      fingers.size());
  GRASPQ_THROW_UNLESS(distal_link >= 2, "study: distal link number ", distal_link, " must be ≥ 2");
  std::vector<StudyGraspSpec> grasps;
  for (int n = 2; n <= 5; ++n) {
    StudyGraspSpec g;
    g.name = "precision" + std::to_string(n);
    for (int f = 0; f < n; ++f) {
      g.contacts.push_back({fingers[static_cast<size_t>(f)], distal_link, precision_alpha});
    }
    grasps.push_back(g);
  }
  StudyGraspSpec power;
  power.name = "power6";
  for (int f = 0; f < 3; ++f) {
    power.contacts.push_back({fingers[static_cast<size_t>(f)], distal_link - 1, 0.5});
    power.contacts.push_back({fingers[static_cast<size_t>(f)], distal_link, 1.0});
  }
  grasps.push_back(power);
  return grasps;
}

void PaperStudyOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(friction) && friction >= 0, "study options: friction = ", friction, " must be ≥ 0");
  GRASPQ_THROW_UNLESS(std::isfinite(min_force) && min_force >= 0, "study options: min_force = ", min_force,
                      " must be ≥ 0");
  GRASPQ_THROW_UNLESS(std::isfinite(max_force) && max_force > min_force, "study options: max_force = ", max_force,
                      " must exceed min_force = ", min_force);
  CheckGrid(friction_grid, "friction_grid", -1.0, 0.0);
  CheckGrid(max_force_grid, "max_force_grid", min_force, 0.0);
  GRASPQ_THROW_UNLESS(max_synergies >= 1, "study options: max_synergies = ", max_synergies, " must be ≥ 1");
  GRASPQ_THROW_UNLESS(fig7_synergies >= 1, "study options: fig7_synergies = ", fig7_synergies, " must be ≥ 1");
  GRASPQ_THROW_UNLESS(std::isfinite(contact_stiffness) && contact_stiffness > 0,
                      "study options: contact_stiffness = ", contact_stiffness, " must be > 0");
  GRASPQ_THROW_UNLESS(std::isfinite(joint_stiffness) && joint_stiffness > 0, "study options: joint_stiffness = ",
                      joint_stiffness, " must be > 0");
  GRASPQ_THROW_UNLESS(threads >= 1, "study options: threads = ", threads, " must be ≥ 1");
  GRASPQ_THROW_UNLESS(fingers.size() == 5, "study options: fingers must list 5 names, got ", fingers.size());
  GRASPQ_THROW_UNLESS(power_contacts.empty() || power_contacts.size() == 6, "study options: power_contacts has ",
                      power_contacts.size(), " contacts, expected 6 (or none for the default)");
  GRASPQ_THROW_UNLESS(std::isfinite(precision_alpha) && precision_alpha > 0 && precision_alpha <= 1,
                      "study options: precision_alpha = ", precision_alpha, " must be in (0, 1]");
  GRASPQ_THROW_UNLESS(!setup.empty(), "study options: setup name is empty");
  pcr.Validate();
  cone.Validate();
}

PaperStudyOptions SyngraspReferenceOptions(const PaperStudyOptions& base) {
  PaperStudyOptions o = base;
  o.setup = "syngrasp";
  o.friction = 0.8;
  o.min_force = 1.0;
  o.max_force = 30.0;
  o.contact_stiffness = 1000.0;  // ks = 1 N/mm
  o.joint_stiffness = 1e-3;      // SGparadigmatic's Kq = I N·mm/rad
  o.pcr = DefaultStudyPcrOptions();
  o.pcr.bicchi_k = 0.001;
  o.pgr_method = quality::PgrMethod::kSyngrasp;
  o.precision_alpha = 0.5;  // a = 0.5*ones(1,15): a(11..15) on link 4
  const std::vector<std::string>& f = o.fingers;
  o.power_contacts.clear();
  for (int link : {o.distal_link - 1, o.distal_link}) {  // case '6': a(6..8) on link 3, a(11..13) on link 4
    for (int k = 0; k < 3; ++k) o.power_contacts.push_back({f[static_cast<size_t>(k)], link, 0.5});
  }
  return o;
}

PaperStudyResult RunPaperStudy(const kinematics::HandModel& hand, const Eigen::VectorXd& posture,
                               const Eigen::MatrixXd& synergies, const std::string& synergy_source,
                               const PaperStudyOptions& options) {
  const auto t0 = Clock::now();
  options.Validate();
  kinematics::CheckJointVector(hand, posture, "study posture");
  GRASPQ_THROW_UNLESS(synergies.rows() == hand.nq() && synergies.cols() >= 1, "study: synergy matrix is ",
                      synergies.rows(), " × ", synergies.cols(), ", expected ", hand.nq(), " × n with n ≥ 1");
  GRASPQ_THROW_UNLESS(synergies.allFinite(), "study: synergy matrix has non-finite entries");
  const int nz_max = std::min<int>(options.max_synergies, static_cast<int>(synergies.cols()));
  GRASPQ_THROW_UNLESS(options.fig7_synergies <= synergies.cols(), "study: fig7_synergies = ", options.fig7_synergies,
                      " exceeds the ", synergies.cols(), " columns of the synergy matrix");

  PaperStudyResult result;
  result.options = options;
  result.synergy_source = synergy_source;
  result.synergy_columns = static_cast<int>(synergies.cols());
  result.grasps = PaperGrasps(options.fingers, options.distal_link, options.precision_alpha);
  if (!options.power_contacts.empty()) result.grasps.back().contacts = options.power_contacts;
  for (const auto& spec : result.grasps) {
    result.grasp_geometry.push_back(BuildVirtualObjectGrasp(hand, posture, spec.contacts));
  }
  const int kP2 = 0, kP3 = 1, kP4 = 2, kP5 = 3, kPower = 4;
  // Fig. 7: one actuator per finger of the power grasp, in order of first appearance (default contacts
  // thumb, thumb, index, index, middle, middle: A = [[1 1 0 0 0 0], [0 0 1 1 0 0], [0 0 0 0 1 1]]).
  {
    const auto& pc = result.grasps[static_cast<size_t>(kPower)].contacts;
    std::vector<std::string> fingers;
    for (const auto& c : pc) {
      if (std::find(fingers.begin(), fingers.end(), c.finger) == fingers.end()) fingers.push_back(c.finger);
    }
    result.actuation_fig7 = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(fingers.size()),
                                                  static_cast<Eigen::Index>(pc.size()));
    for (size_t j = 0; j < pc.size(); ++j) {
      const auto a = std::find(fingers.begin(), fingers.end(), pc[j].finger) - fingers.begin();
      result.actuation_fig7(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(j)) = 1.0;
    }
  }

  const Eigen::MatrixXd Kq = options.joint_stiffness * Eigen::MatrixXd::Identity(hand.nq(), hand.nq());

  // Collect the unique computations.
  std::map<JobKey, size_t> index;
  std::vector<JobKey> jobs;
  auto need = [&](JobKind kind, int grasp, double mu, double fmax, int nz) {
    const JobKey key{static_cast<int>(kind), grasp, mu, fmax, nz};
    if (index.emplace(key, jobs.size()).second) jobs.push_back(key);
    return key;
  };
  const double mu0 = options.friction, f0 = options.max_force;
  for (int nz = 1; nz <= nz_max; ++nz) {
    need(JobKind::kPcr, kP5, mu0, f0, nz);
    for (int g : {kP3, kP4, kP5, kPower}) need(JobKind::kPgr, g, mu0, f0, nz);
  }
  std::vector<std::pair<double, double>> sweep_points;  // (μ, f_max)
  for (double mu : options.friction_grid) sweep_points.push_back({mu, f0});
  for (double f : options.max_force_grid) sweep_points.push_back({mu0, f});
  for (const auto& [mu, f] : sweep_points) {
    for (int g : {kP2, kP3, kP4, kP5, kPower}) {
      need(JobKind::kPgr, g, mu, f, -1);
      need(JobKind::kQf, g, mu, f, -1);
    }
    need(JobKind::kPgr, kPower, mu, f, options.fig7_synergies);
    need(JobKind::kQu, kPower, mu, f, -1);
    if (options.statics_force_limits) {
      for (int g : {kP2, kP3, kP4, kP5, kPower}) need(JobKind::kQfStatics, g, mu, f, -1);
    }
  }
  // The hand's statics of each grasp at q_m (force_limits = statics): URDF joint torque limits (a
  // non-positive effort counts as none), the hand's actuators, no contact caps.
  std::vector<quality::HandStatics> statics;
  if (options.statics_force_limits) {
    Eigen::VectorXd limits = kinematics::EffortLimits(hand);
    for (int k = 0; k < limits.size(); ++k) {
      if (!(limits[k] > 0)) limits[k] = std::numeric_limits<double>::infinity();
    }
    for (const VirtualObjectGrasp& geo : result.grasp_geometry) {
      std::vector<Eigen::MatrixXd> jacobians;
      for (size_t i = 0; i < geo.contacts.size(); ++i) {
        jacobians.push_back(geo.hand_jacobian.middleRows(3 * static_cast<Eigen::Index>(i), 3));
      }
      const Eigen::VectorXd caps =
          Eigen::VectorXd::Constant(static_cast<Eigen::Index>(geo.contacts.size()), std::numeric_limits<double>::infinity());
      statics.push_back(planner::BuildHandStatics(hand, jacobians, limits, caps).statics);
    }
  }

  std::vector<JobOutput> outputs(jobs.size());
  // Heaviest first (6-contact PGR) so that the workers end together; the results do not depend on order.
  std::vector<size_t> order(jobs.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  auto cost = [&](const JobKey& k) {
    const int kind = std::get<0>(k);
    const double nc = static_cast<double>(result.grasps[static_cast<size_t>(std::get<1>(k))].contacts.size());
    return kind == static_cast<int>(JobKind::kPgr) ? std::pow(3.0, nc) : 1.0;
  };
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return cost(jobs[a]) > cost(jobs[b]); });

  std::vector<std::optional<StudyFailure>> job_failures(jobs.size());
  planner::ParallelFor(order.size(), options.threads, [&](size_t i, int) {
    const size_t j = order[i];
    const auto& [kind_i, grasp, mu, fmax, nz] = jobs[j];
    const JobKind kind = static_cast<JobKind>(kind_i);
    const VirtualObjectGrasp& geo = result.grasp_geometry[static_cast<size_t>(grasp)];
    std::vector<quality::Contact> contacts = geo.contacts;
    for (auto& c : contacts) {
      c.friction = mu;
      c.max_force = fmax;
    }
    const auto t = Clock::now();
    JobOutput& out = outputs[j];
    // The computation as a grasp, for the failure record (the Q jobs' measure reads it as is).
    quality::Grasp g;
    g.contacts = contacts;
    g.reference_point = geo.center;
    g.torque_radius = geo.max_contact_distance;
    g.force_bound = options.force_bound;
    g.cone = options.cone;
    if (kind == JobKind::kQu) g.actuation = result.actuation_fig7;
    if (kind == JobKind::kQfStatics) {
      g.force_limits = quality::ForceLimitModel::kStatics;
      g.statics = statics[static_cast<size_t>(grasp)];
    }
    std::ostringstream job;
    job << JobKindName(kind) << " " << result.grasps[static_cast<size_t>(grasp)].name
        << " mu=" << mu << " fmax=" << fmax << " nz=" << nz;
    std::optional<quality::RobustnessModel> robustness;
    try {
      if (kind == JobKind::kPcr || kind == JobKind::kPgr) {
        quality::RobustnessModel model;
        model.contacts = contacts;
        model.reference_point = geo.center;
        model.torque_scale = geo.max_contact_distance;
        model.hand_jacobian = geo.hand_jacobian;
        model.joint_stiffness = Kq;
        model.contact_stiffness = quality::ContactStiffness::Uniform(options.contact_stiffness,
                                                                     options.contact_stiffness);
        if (nz > 0) {
          model.synergies = synergies;
          model.activated_synergies = nz;
        }
        model.min_force = options.min_force;
        robustness = model;
        if (options.before_job) options.before_job(job.str(), g);
        const bool syngrasp = options.pgr_method == quality::PgrMethod::kSyngrasp;
        if (kind == JobKind::kPcr) {
          const quality::PcrResult r =
              syngrasp ? quality::ComputeSyngraspCombinationPcr(
                             model, std::vector<quality::ContactState>(contacts.size(), quality::ContactState::kSticking),
                             options.pcr)
                       : quality::ComputePcr(model, options.pcr);
          out.robustness.value = r.value;
          out.robustness.status = quality::PcrStatusName(r.status);
          out.robustness.combination = CombinationLetters(r.states);
          out.robustness.evaluated = 1;
        } else {
          quality::PgrOptions po;
          po.pcr = options.pcr;
          po.method = options.pgr_method;
          const quality::PgrResult r = quality::ComputePgr(model, po);
          out.robustness.value = r.value;
          out.robustness.status = quality::PgrStatusName(r.status);
          out.robustness.combination = CombinationLetters(r.best_combination);
          out.robustness.evaluated = r.evaluated;
        }
        out.robustness.seconds = SecondsSince(t);
      } else {
        if (options.before_job) options.before_job(job.str(), g);
        const quality::EpsilonResult r = quality::ComputeEpsilon(
            g, kind == JobKind::kQu ? quality::WrenchSpace::kU : quality::WrenchSpace::kF);  // kQfStatics: F
        out.epsilon.value = r.value;
        out.epsilon.status = quality::ToString(r.status);
        out.epsilon.seconds = SecondsSince(t);
      }
    } catch (const std::exception& e) {  // stays local: NaN in the figures, the failure recorded
      out = JobOutput{};
      out.robustness.value = out.epsilon.value = std::numeric_limits<double>::quiet_NaN();
      out.robustness.status = out.epsilon.status = "numerical_failure";
      out.robustness.seconds = out.epsilon.seconds = SecondsSince(t);
      job_failures[j] = StudyFailure{job.str(), e.what(), g, robustness};
    }
  });
  for (auto& f : job_failures) {
    if (f) result.failures.push_back(std::move(*f));
  }

  auto get = [&](JobKind kind, int grasp, double mu, double fmax, int nz) -> const JobOutput& {
    return outputs[index.at(JobKey{static_cast<int>(kind), grasp, mu, fmax, nz})];
  };
  auto statics_value = [&](int grasp, double mu, double fmax) {
    EpsilonValue v;
    v.value = std::numeric_limits<double>::quiet_NaN();
    v.status = "not_computed";
    if (options.statics_force_limits) v = get(JobKind::kQfStatics, grasp, mu, fmax, -1).epsilon;
    return v;
  };
  for (int nz = 1; nz <= nz_max; ++nz) {
    result.fig4.push_back({nz, get(JobKind::kPcr, kP5, mu0, f0, nz).robustness,
                           get(JobKind::kPgr, kP5, mu0, f0, nz).robustness});
  }
  for (int g : {kP3, kP4, kP5, kPower}) {
    for (int nz = 1; nz <= nz_max; ++nz) {
      result.fig5.push_back({result.grasps[static_cast<size_t>(g)].name,
                             static_cast<int>(result.grasps[static_cast<size_t>(g)].contacts.size()), nz,
                             get(JobKind::kPgr, g, mu0, f0, nz).robustness});
    }
  }
  for (size_t p = 0; p < sweep_points.size(); ++p) {
    const auto [mu, f] = sweep_points[p];
    const std::string sweep = p < options.friction_grid.size() ? "friction" : "max_force";
    for (int g : {kP2, kP3, kP4, kP5, kPower}) {
      Fig6Row row;
      row.sweep = sweep;
      row.friction = mu;
      row.max_force = f;
      row.contacts = static_cast<int>(result.grasps[static_cast<size_t>(g)].contacts.size());
      row.grasp = result.grasps[static_cast<size_t>(g)].name;
      row.pgr = get(JobKind::kPgr, g, mu, f, -1).robustness;
      row.q_f = get(JobKind::kQf, g, mu, f, -1).epsilon;
      row.q_f_statics = statics_value(g, mu, f);
      result.fig6.push_back(row);
    }
    Fig7Row row;
    row.sweep = sweep;
    row.friction = mu;
    row.max_force = f;
    row.pgr_full = get(JobKind::kPgr, kPower, mu, f, -1).robustness;
    row.pgr_synergies = get(JobKind::kPgr, kPower, mu, f, options.fig7_synergies).robustness;
    row.q_f = get(JobKind::kQf, kPower, mu, f, -1).epsilon;
    row.q_u = get(JobKind::kQu, kPower, mu, f, -1).epsilon;
    row.q_f_statics = statics_value(kPower, mu, f);
    result.fig7.push_back(row);
  }
  result.seconds = SecondsSince(t0);
  return result;
}

// ---------------------------------------------------------------------------------------------------
// Observations

namespace {

/// Observation while it is being built (numbers as a JSON value).
struct JsonObservation {
  std::string id, figures, statement;
  bool holds = false;
  nlohmann::json numbers;
};

constexpr double kZero = 1e-9;  // a PCR / PGR / Q value at or below this counts as zero

bool Ge(double a, double b) { return a >= b - kObservationTolerance * std::max(std::abs(a), std::abs(b)); }
bool IsZero(double v) { return std::abs(v) <= kZero; }

/// A named series of values along an axis.
struct Series {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

bool NonDecreasing(const Series& s) {
  for (size_t i = 1; i < s.y.size(); ++i) {
    if (!Ge(s.y[i], s.y[i - 1])) return false;
  }
  return true;
}

nlohmann::json SeriesJson(const Series& s, bool holds) {
  return {{"series", s.name}, {"x", s.x}, {"values", s.y}, {"holds", holds}};
}

/// Fig. 6 series over the number of contacts, per sweep value and measure.
std::vector<Series> Fig6ContactSeries(const PaperStudyResult& r) {
  std::vector<Series> out;
  std::map<std::string, size_t> at;
  for (const auto& row : r.fig6) {
    for (int m = 0; m < 2; ++m) {
      const std::string name = std::string(m == 0 ? "PGR" : "Q_F") + " " + row.sweep + " mu=" + CsvNumber(row.friction) +
                               " f_max=" + CsvNumber(row.max_force);
      auto it = at.find(name);
      if (it == at.end()) {
        it = at.emplace(name, out.size()).first;
        out.push_back({name, {}, {}});
      }
      out[it->second].x.push_back(row.contacts);
      out[it->second].y.push_back(m == 0 ? row.pgr.value : row.q_f.value);
    }
  }
  return out;
}

/// Fig. 5 series over the number of contacts, per nz.
std::vector<Series> Fig5ContactSeries(const PaperStudyResult& r) {
  std::map<int, Series> by_nz;
  for (const auto& row : r.fig5) {
    Series& s = by_nz[row.nz];
    s.name = "PGR nz=" + std::to_string(row.nz);
    s.x.push_back(row.contacts);
    s.y.push_back(row.pgr.value);
  }
  std::vector<Series> out;
  for (auto& [nz, s] : by_nz) out.push_back(s);
  return out;
}

double ValueAt(const Series& s, double x) {
  for (size_t i = 0; i < s.x.size(); ++i) {
    if (s.x[i] == x) return s.y[i];
  }
  return std::nan("");
}

/// Series over μ (sweep "friction") or f_max (sweep "max_force") of Fig. 6 (per contact count and measure)
/// and Fig. 7 (per measure).
std::vector<Series> ParameterSeries(const PaperStudyResult& r, const std::string& sweep) {
  std::vector<Series> out;
  std::map<std::string, size_t> at;
  auto add = [&](const std::string& name, double x, double y) {
    auto it = at.find(name);
    if (it == at.end()) {
      it = at.emplace(name, out.size()).first;
      out.push_back({name, {}, {}});
    }
    out[it->second].x.push_back(x);
    out[it->second].y.push_back(y);
  };
  for (const auto& row : r.fig6) {
    if (row.sweep != sweep) continue;
    const double x = sweep == "friction" ? row.friction : row.max_force;
    add("fig6 PGR nc=" + std::to_string(row.contacts), x, row.pgr.value);
    add("fig6 Q_F nc=" + std::to_string(row.contacts), x, row.q_f.value);
  }
  for (const auto& row : r.fig7) {
    if (row.sweep != sweep) continue;
    const double x = sweep == "friction" ? row.friction : row.max_force;
    add("fig7 PGR full", x, row.pgr_full.value);
    add("fig7 PGR synergies", x, row.pgr_synergies.value);
    add("fig7 Q_F", x, row.q_f.value);
    add("fig7 Q_U", x, row.q_u.value);
  }
  for (auto& s : out) {  // sort by the parameter
    std::vector<size_t> idx(s.x.size());
    for (size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return s.x[a] < s.x[b]; });
    Series sorted{s.name, {}, {}};
    for (size_t i : idx) {
      sorted.x.push_back(s.x[i]);
      sorted.y.push_back(s.y[i]);
    }
    s = sorted;
  }
  return out;
}

}  // namespace

std::vector<Observation> CheckPaperObservations(const PaperStudyResult& r) {
  std::vector<JsonObservation> obs;
  const std::vector<Series> fig6_nc = Fig6ContactSeries(r);
  const std::vector<Series> fig5_nc = Fig5ContactSeries(r);

  {  // 1. non-decreasing in the number of contacts
    for (int fig : {5, 6}) {
      JsonObservation o;
      o.id = fig == 6 ? "nondecreasing_in_contacts_fig6" : "nondecreasing_in_contacts_fig5";
      o.figures = std::to_string(fig);
      o.statement = fig == 6
                        ? "Quality is non-decreasing in the number of contacts: for every μ and f_max series of "
                          "Fig. 6, PGR and Q_F at nc+1 ≥ at nc (nc = 2..5; relative tolerance 1e-6)."
                        : "Quality is non-decreasing in the number of contacts: for every nz of Fig. 5, "
                          "PGR(3) ≤ PGR(4) ≤ PGR(5) ≤ PGR(6) (relative tolerance 1e-6).";
      o.holds = true;
      o.numbers = nlohmann::json::array();
      for (const Series& s : fig == 6 ? fig6_nc : fig5_nc) {
        const bool h = NonDecreasing(s);
        o.holds = o.holds && h;
        o.numbers.push_back(SeriesJson(s, h));
      }
      obs.push_back(o);
    }
  }
  {  // 2. zero with two contacts
    JsonObservation o;
    o.id = "zero_with_two_contacts";
    o.figures = "6";
    o.statement = "With two contacts the quality is zero: PGR = 0 and Q_F = 0 at nc = 2 for every series of Fig. 6.";
    o.holds = true;
    o.numbers = nlohmann::json::array();
    for (const Series& s : fig6_nc) {
      const double v = ValueAt(s, 2);
      const bool h = IsZero(v);
      o.holds = o.holds && h;
      o.numbers.push_back({{"series", s.name}, {"value_nc2", v}, {"holds", h}});
    }
    obs.push_back(o);
  }
  {  // 3. little change from 4 to 5 contacts
    JsonObservation o;
    o.id = "little_change_4_to_5";
    o.figures = "5, 6";
    o.statement = "Little change from 4 to 5 contacts: |v(5) − v(4)| ≤ " + CsvNumber(kLittleChange) +
                  "·max(v(4), v(5)) for every series of Fig. 5 and Fig. 6.";
    o.holds = true;
    o.numbers = nlohmann::json::array();
    double worst = 0.0;
    for (const auto* list : {&fig5_nc, &fig6_nc}) {
      for (const Series& s : *list) {
        const double v4 = ValueAt(s, 4), v5 = ValueAt(s, 5);
        const double m = std::max(std::abs(v4), std::abs(v5));
        const double rel = m > kZero ? std::abs(v5 - v4) / m : 0.0;
        const bool h = rel <= kLittleChange;
        worst = std::max(worst, rel);
        o.holds = o.holds && h;
        o.numbers.push_back({{"series", s.name}, {"v4", v4}, {"v5", v5}, {"relative_change", rel}, {"holds", h}});
      }
    }
    o.numbers = {{"worst_relative_change", worst}, {"series", o.numbers}};
    obs.push_back(o);
  }
  {  // 4. much higher for the power grasp
    JsonObservation o;
    o.id = "power_grasp_much_higher";
    o.figures = "5, 6";
    o.statement = "Much higher quality for the 6-contact power grasp: v(6) ≥ " + CsvNumber(kMuchHigher) +
                  "·v(5) for every series of Fig. 5 and Fig. 6 (and v(6) > 0).";
    o.holds = true;
    nlohmann::json list = nlohmann::json::array();
    double smallest = std::numeric_limits<double>::infinity();
    for (const auto* series : {&fig5_nc, &fig6_nc}) {
      for (const Series& s : *series) {
        const double v5 = ValueAt(s, 5), v6 = ValueAt(s, 6);
        const double ratio = std::abs(v5) > kZero ? v6 / v5 : (v6 > kZero ? std::numeric_limits<double>::infinity() : 0.0);
        const bool h = v6 > kZero && v6 >= kMuchHigher * v5;
        smallest = std::min(smallest, ratio);
        o.holds = o.holds && h;
        list.push_back({{"series", s.name}, {"v5", v5}, {"v6", v6}, {"ratio", ratio}, {"holds", h}});
      }
    }
    o.numbers = {{"smallest_ratio", smallest}, {"series", list}};
    obs.push_back(o);
  }
  for (const std::string sweep : {"friction", "max_force"}) {  // 5./6. higher with μ and f_max
    JsonObservation o;
    o.id = sweep == "friction" ? "nondecreasing_in_friction" : "nondecreasing_in_max_force";
    o.figures = "6, 7";
    o.statement = std::string("Quality is higher with ") + (sweep == "friction" ? "μ" : "f_max") +
                  ": every PGR, Q_F and Q_U series of Fig. 6 and 7 is non-decreasing in " +
                  (sweep == "friction" ? "μ" : "f_max") +
                  " (relative tolerance 1e-6); `strictly_increasing` tells whether it also grows at every step.";
    o.holds = true;
    o.numbers = nlohmann::json::array();
    for (const Series& s : ParameterSeries(r, sweep)) {
      const bool h = NonDecreasing(s);
      bool strict = true;
      for (size_t i = 1; i < s.y.size(); ++i) strict = strict && s.y[i] > s.y[i - 1];
      o.holds = o.holds && h;
      nlohmann::json j = SeriesJson(s, h);
      j["strictly_increasing"] = strict;
      o.numbers.push_back(j);
    }
    obs.push_back(o);
  }
  {  // 7. PGR ≥ PCR
    JsonObservation o;
    o.id = "pgr_ge_pcr";
    o.figures = "4";
    o.statement = "PGR ≥ PCR for every number of synergies (Fig. 4).";
    o.holds = !r.fig4.empty();
    o.numbers = nlohmann::json::array();
    for (const auto& row : r.fig4) {
      const bool h = Ge(row.pgr.value, row.pcr.value);
      o.holds = o.holds && h;
      o.numbers.push_back({{"nz", row.nz}, {"pcr", row.pcr.value}, {"pgr", row.pgr.value}, {"holds", h}});
    }
    obs.push_back(o);
  }
  {  // 8. PGR > 0 with one synergy where PCR = 0
    JsonObservation o;
    o.id = "pgr_positive_where_pcr_zero";
    o.figures = "4";
    o.statement = "With one synergy the PCR is zero while the PGR is positive (Fig. 4, nz = 1).";
    o.holds = false;
    for (const auto& row : r.fig4) {
      if (row.nz != 1) continue;
      o.holds = IsZero(row.pcr.value) && row.pgr.value > kZero;
      o.numbers = {{"pcr", row.pcr.value},
                   {"pcr_status", row.pcr.status},
                   {"pgr", row.pgr.value},
                   {"pgr_best_combination", row.pgr.combination}};
    }
    obs.push_back(o);
  }
  {  // 9. non-decreasing in the number of synergies
    JsonObservation o;
    o.id = "nondecreasing_in_synergies";
    o.figures = "4, 5";
    o.statement = "PCR and PGR are non-decreasing in the number of activated synergies (the controllable "
                  "internal forces of nz synergies contain those of nz − 1): Fig. 4 and every grasp of Fig. 5.";
    o.holds = true;
    o.numbers = nlohmann::json::array();
    std::map<std::string, Series> series;
    for (const auto& row : r.fig4) {
      series["fig4 PCR precision5"].x.push_back(row.nz);
      series["fig4 PCR precision5"].y.push_back(row.pcr.value);
    }
    for (const auto& row : r.fig5) {
      Series& s = series["fig5 PGR " + row.grasp];
      s.x.push_back(row.nz);
      s.y.push_back(row.pgr.value);
    }
    for (auto& [name, s] : series) {
      s.name = name;
      const bool h = NonDecreasing(s);
      o.holds = o.holds && h;
      o.numbers.push_back(SeriesJson(s, h));
    }
    obs.push_back(o);
  }
  {  // 10.-12. underactuated vs fully actuated (Fig. 7)
    JsonObservation lower, trend, slight;
    lower.id = "underactuated_lower";
    lower.figures = "7";
    lower.statement = "Underactuation lowers the quality: Q_U ≤ Q_F and PGR(first synergies) ≤ PGR(fully actuated) "
                      "at every μ and f_max of Fig. 7.";
    trend.id = "underactuated_same_trend";
    trend.figures = "7";
    trend.statement = "Underactuated and fully actuated values follow the same trend: along each sweep of Fig. 7 every "
                      "step changes Q_U like Q_F and PGR(synergies) like PGR(full) in sign (up / flat within 1e-6 / down).";
    slight.id = "underactuated_slightly_lower";
    slight.figures = "7";
    slight.statement = "Underactuation lowers the quality only slightly: Q_U ≥ " + CsvNumber(kSlightlyLower) +
                       "·Q_F and PGR(synergies) ≥ " + CsvNumber(kSlightlyLower) +
                       "·PGR(full) wherever the fully actuated value is positive.";
    lower.holds = trend.holds = slight.holds = !r.fig7.empty();
    lower.numbers = slight.numbers = trend.numbers = nlohmann::json::array();
    double min_ratio_q = std::numeric_limits<double>::infinity(), min_ratio_pgr = min_ratio_q;
    for (const auto& row : r.fig7) {
      const bool hl = Ge(row.q_f.value, row.q_u.value) && Ge(row.pgr_full.value, row.pgr_synergies.value);
      lower.holds = lower.holds && hl;
      const double rq = row.q_f.value > kZero ? row.q_u.value / row.q_f.value : 1.0;
      const double rp = row.pgr_full.value > kZero ? row.pgr_synergies.value / row.pgr_full.value : 1.0;
      min_ratio_q = std::min(min_ratio_q, rq);
      min_ratio_pgr = std::min(min_ratio_pgr, rp);
      const bool hs = rq >= kSlightlyLower && rp >= kSlightlyLower;
      slight.holds = slight.holds && hs;
      const nlohmann::json point = {{"sweep", row.sweep},       {"mu", row.friction},
                                    {"f_max", row.max_force},   {"q_f", row.q_f.value},
                                    {"q_u", row.q_u.value},     {"pgr_full", row.pgr_full.value},
                                    {"pgr_synergies", row.pgr_synergies.value}};
      nlohmann::json pl = point;
      pl["holds"] = hl;
      lower.numbers.push_back(pl);
      nlohmann::json ps = point;
      ps["ratio_q"] = rq;
      ps["ratio_pgr"] = rp;
      ps["holds"] = hs;
      slight.numbers.push_back(ps);
    }
    slight.numbers = {{"smallest_ratio_q_u_over_q_f", min_ratio_q},
                      {"smallest_ratio_pgr_synergies_over_full", min_ratio_pgr},
                      {"points", slight.numbers}};
    auto sign = [](double a, double b) {  // step from a to b
      if (Ge(a, b) && Ge(b, a)) return 0;
      return b > a ? 1 : -1;
    };
    for (const std::string sweep : {"friction", "max_force"}) {
      const std::vector<Series> ps = ParameterSeries(r, sweep);
      auto find = [&](const std::string& name) -> const Series* {
        for (const auto& s : ps) {
          if (s.name == name) return &s;
        }
        return nullptr;
      };
      for (const auto& [full_name, under_name] :
           {std::pair<std::string, std::string>{"fig7 Q_F", "fig7 Q_U"}, {"fig7 PGR full", "fig7 PGR synergies"}}) {
        if (find(full_name) == nullptr || find(under_name) == nullptr) continue;  // no such sweep in the data
        const Series& full = *find(full_name);
        const Series& under = *find(under_name);
        bool h = full.y.size() == under.y.size();
        std::vector<int> sf, su;
        for (size_t i = 1; h && i < full.y.size(); ++i) {
          sf.push_back(sign(full.y[i - 1], full.y[i]));
          su.push_back(sign(under.y[i - 1], under.y[i]));
          h = h && sf.back() == su.back();
        }
        trend.holds = trend.holds && h;
        trend.numbers.push_back({{"sweep", sweep},
                                 {"x", full.x},
                                 {"fully_actuated", full.name},
                                 {"fully_actuated_values", full.y},
                                 {"fully_actuated_steps", sf},
                                 {"underactuated", under.name},
                                 {"underactuated_values", under.y},
                                 {"underactuated_steps", su},
                                 {"holds", h}});
      }
    }
    obs.push_back(lower);
    obs.push_back(trend);
    obs.push_back(slight);
  }
  std::vector<Observation> out;
  for (const auto& o : obs) out.push_back({o.id, o.figures, o.statement, o.holds, o.numbers.dump()});
  return out;
}

// ---------------------------------------------------------------------------------------------------
// Output

std::string Fig4Csv(const PaperStudyResult& r, bool header) {
  std::string s = header ? CsvLine({"setup", "nz", "pcr", "pcr_status", "pgr", "pgr_status", "pgr_best_combination",
                                    "pgr_evaluated"})
                         : "";
  for (const auto& row : r.fig4) {
    s += CsvLine({r.options.setup, std::to_string(row.nz), CsvNumber(row.pcr.value), row.pcr.status,
                  CsvNumber(row.pgr.value), row.pgr.status, row.pgr.combination, std::to_string(row.pgr.evaluated)});
  }
  return s;
}

std::string Fig5Csv(const PaperStudyResult& r, bool header) {
  std::string s = header ? CsvLine({"setup", "grasp", "contacts", "nz", "pgr", "pgr_status", "pgr_best_combination",
                                    "pgr_evaluated"})
                         : "";
  for (const auto& row : r.fig5) {
    s += CsvLine({r.options.setup, row.grasp, std::to_string(row.contacts), std::to_string(row.nz),
                  CsvNumber(row.pgr.value), row.pgr.status, row.pgr.combination, std::to_string(row.pgr.evaluated)});
  }
  return s;
}

std::string Fig6Csv(const PaperStudyResult& r, bool header) {
  std::string s = header ? CsvLine({"setup", "sweep", "friction", "max_force", "contacts", "grasp", "pgr", "pgr_status",
                                    "pgr_best_combination", "q_f", "q_f_status", "q_f_statics", "q_f_statics_status"})
                         : "";
  for (const auto& row : r.fig6) {
    s += CsvLine({r.options.setup, row.sweep, CsvNumber(row.friction), CsvNumber(row.max_force),
                  std::to_string(row.contacts), row.grasp, CsvNumber(row.pgr.value), row.pgr.status,
                  row.pgr.combination, CsvNumber(row.q_f.value), row.q_f.status, CsvNumber(row.q_f_statics.value),
                  row.q_f_statics.status});
  }
  return s;
}

std::string Fig7Csv(const PaperStudyResult& r, bool header) {
  std::string s = header ? CsvLine({"setup", "sweep", "friction", "max_force", "pgr_full", "pgr_full_status",
                                    "pgr_synergies", "pgr_synergies_status", "q_f", "q_f_status", "q_u", "q_u_status",
                                    "q_f_statics", "q_f_statics_status"})
                         : "";
  for (const auto& row : r.fig7) {
    s += CsvLine({r.options.setup, row.sweep, CsvNumber(row.friction), CsvNumber(row.max_force),
                  CsvNumber(row.pgr_full.value), row.pgr_full.status, CsvNumber(row.pgr_synergies.value),
                  row.pgr_synergies.status, CsvNumber(row.q_f.value), row.q_f.status, CsvNumber(row.q_u.value),
                  row.q_u.status, CsvNumber(row.q_f_statics.value), row.q_f_statics.status});
  }
  return s;
}

namespace {
nlohmann::json Vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
nlohmann::json RobustnessJson(const RobustnessValue& v) {
  nlohmann::json j = {{"value", v.value}, {"status", v.status}, {"seconds", v.seconds}};
  if (!v.combination.empty()) j["combination"] = v.combination;
  j["evaluated"] = v.evaluated;
  return j;
}
nlohmann::json EpsilonJson(const EpsilonValue& v) {
  return {{"value", v.value}, {"status", v.status}, {"seconds", v.seconds}};
}
}  // namespace

std::string PaperStudyJson(const PaperStudyResult& r, const std::vector<Observation>& observations) {
  const PaperStudyOptions& o = r.options;
  nlohmann::json j;
  j["format"] = "graspq.study.paper";
  j["version"] = 2;
  j["setup"] = o.setup;
  bool all = true;
  for (const auto& ob : observations) all = all && ob.holds;
  j["all_observations_hold"] = all;
  nlohmann::json obs = nlohmann::json::array();
  for (const auto& ob : observations) {
    obs.push_back({{"id", ob.id}, {"figures", ob.figures}, {"statement", ob.statement}, {"holds", ob.holds},
                   {"numbers", nlohmann::json::parse(ob.numbers_json)}});
  }
  j["observations"] = obs;
  nlohmann::json conv;
  conv["units"] = "SI: m, N, N·m, rad; PCR/PGR of the bicchi_cost method in N², of the exact method in N";
  conv["friction"] = o.friction;
  conv["min_force"] = o.min_force;
  conv["max_force"] = o.max_force;
  conv["friction_grid"] = o.friction_grid;
  conv["max_force_grid"] = o.max_force_grid;
  conv["synergies"] = {{"source", r.synergy_source}, {"columns", r.synergy_columns},
                       {"nz_max", std::min(o.max_synergies, r.synergy_columns)}, {"fig7_nz", o.fig7_synergies}};
  conv["contact_stiffness_N_per_m"] = o.contact_stiffness;
  conv["joint_stiffness_Nm_per_rad"] = o.joint_stiffness;
  conv["pcr_method"] = quality::PcrMethodName(o.pcr.method);
  conv["bicchi_k"] = o.pcr.bicchi_k;
  conv["external_wrench"] = std::vector<double>(6, 0.0);
  conv["setup"] = o.setup;
  conv["pgr_method"] = quality::PgrMethodName(o.pgr_method);
  conv["precision_alpha"] = o.precision_alpha;
  conv["pgr_reference_point"] =
      o.pgr_method == quality::PgrMethod::kSyngrasp
          ? "SynGrasp BruteForcePGR: virtual object re-made for every combination (centroid of the remaining "
            "contacts, normals towards it); a sliding contact keeps the world-z column, read as a normal force"
          : "contact centroid of the full grasp, kept for every contact-state combination";
  conv["q_f_statics"] = o.statics_force_limits
                            ? "Q_F with force_limits = statics: the hand's URDF joint torque limits and actuators at "
                              "q_m, no contact caps (f_max not used)"
                            : "not computed";
  conv["force_bound"] = quality::ToString(o.force_bound);
  conv["cone"] = {{"model", quality::ToString(o.cone.model)}, {"edges", o.cone.edges}};
  conv["torque_radius"] = "max_i |p_i - c| of each grasp (moments divided by it in Q_F, Q_U and G)";
  conv["virtual_object"] = "c = centroid of the contact points, inward normals n_i = (c - p_i)/|c - p_i|";
  conv["fig6_contacts"] = "2..5 = precision grasps thumb+index, +middle, +ring, +little; 6 = power grasp";
  j["conventions"] = conv;
  nlohmann::json grasps = nlohmann::json::array();
  for (size_t g = 0; g < r.grasps.size(); ++g) {
    nlohmann::json cs = nlohmann::json::array();
    const auto& geo = r.grasp_geometry[g];
    for (size_t i = 0; i < r.grasps[g].contacts.size(); ++i) {
      const auto& c = r.grasps[g].contacts[i];
      cs.push_back({{"finger", c.finger},
                    {"link", c.link},
                    {"link_name", geo.contacts[i].link},
                    {"alpha", c.alpha},
                    {"p_WC", Vec(geo.contacts[i].p_WC)},
                    {"n_WC", Vec(geo.contacts[i].n_WC)}});
    }
    grasps.push_back({{"name", r.grasps[g].name},
                      {"center", Vec(geo.center)},
                      {"torque_radius", geo.max_contact_distance},
                      {"contacts", cs}});
  }
  j["grasps"] = grasps;
  nlohmann::json a = nlohmann::json::array();
  for (int i = 0; i < r.actuation_fig7.rows(); ++i) a.push_back(Vec(r.actuation_fig7.row(i).transpose()));
  j["fig7_actuation"] = a;
  nlohmann::json f4 = nlohmann::json::array(), f5 = nlohmann::json::array(), f6 = nlohmann::json::array(),
                 f7 = nlohmann::json::array();
  for (const auto& row : r.fig4) f4.push_back({{"nz", row.nz}, {"pcr", RobustnessJson(row.pcr)}, {"pgr", RobustnessJson(row.pgr)}});
  for (const auto& row : r.fig5) {
    f5.push_back({{"grasp", row.grasp}, {"contacts", row.contacts}, {"nz", row.nz}, {"pgr", RobustnessJson(row.pgr)}});
  }
  for (const auto& row : r.fig6) {
    f6.push_back({{"sweep", row.sweep},
                  {"friction", row.friction},
                  {"max_force", row.max_force},
                  {"contacts", row.contacts},
                  {"grasp", row.grasp},
                  {"pgr", RobustnessJson(row.pgr)},
                  {"q_f", EpsilonJson(row.q_f)},
                  {"q_f_statics", EpsilonJson(row.q_f_statics)}});
  }
  for (const auto& row : r.fig7) {
    f7.push_back({{"sweep", row.sweep},
                  {"friction", row.friction},
                  {"max_force", row.max_force},
                  {"pgr_full", RobustnessJson(row.pgr_full)},
                  {"pgr_synergies", RobustnessJson(row.pgr_synergies)},
                  {"q_f", EpsilonJson(row.q_f)},
                  {"q_u", EpsilonJson(row.q_u)},
                  {"q_f_statics", EpsilonJson(row.q_f_statics)}});
  }
  j["figures"] = {{"fig4", f4}, {"fig5", f5}, {"fig6", f6}, {"fig7", f7}};
  j["seconds"] = r.seconds;
  return j.dump(2);
}

std::string PaperStudyComparisonJson(const std::vector<StudySetupRun>& runs) {
  GRASPQ_THROW_UNLESS(!runs.empty(), "study: no set-up to compare");
  std::vector<nlohmann::json> docs;
  std::vector<std::string> names;
  for (const StudySetupRun& run : runs) {
    docs.push_back(nlohmann::json::parse(PaperStudyJson(*run.result, run.observations)));
    names.push_back(run.result->options.setup);
  }
  nlohmann::json j;
  j["format"] = "graspq.study.paper.comparison";
  j["version"] = 1;
  j["setups"] = names;
  nlohmann::json all = nlohmann::json::object();
  for (size_t s = 0; s < docs.size(); ++s) all[names[s]] = docs[s]["all_observations_hold"];
  j["all_observations_hold"] = all;
  // Observations side by side, in the order of the first set-up.
  nlohmann::json obs = nlohmann::json::array();
  for (const auto& o : docs[0]["observations"]) {
    nlohmann::json row = {{"id", o["id"]}, {"figures", o["figures"]}, {"statement", o["statement"]}};
    for (size_t s = 0; s < docs.size(); ++s) {
      for (const auto& other : docs[s]["observations"]) {
        if (other["id"] == o["id"]) row[names[s]] = {{"holds", other["holds"]}, {"numbers", other["numbers"]}};
      }
    }
    obs.push_back(row);
  }
  j["observations"] = obs;
  // Figures side by side: rows paired by their keys (the set-ups share the grids).
  const std::vector<std::pair<std::string, std::vector<std::string>>> keys = {
      {"fig4", {"nz"}},
      {"fig5", {"grasp", "contacts", "nz"}},
      {"fig6", {"sweep", "friction", "max_force", "contacts", "grasp"}},
      {"fig7", {"sweep", "friction", "max_force"}}};
  nlohmann::json figures = nlohmann::json::object();
  for (const auto& [fig, key] : keys) {
    nlohmann::json rows = nlohmann::json::array();
    const auto& first = docs[0]["figures"][fig];
    for (size_t r = 0; r < first.size(); ++r) {
      nlohmann::json row;
      for (const auto& k : key) row[k] = first[r][k];
      for (size_t s = 0; s < docs.size(); ++s) {
        const auto& other = docs[s]["figures"][fig];
        bool found = false;
        for (const auto& cand : other) {
          bool same = true;
          for (const auto& k : key) same = same && cand[k] == row[k];
          if (!same) continue;
          nlohmann::json values = cand;
          for (const auto& k : key) values.erase(k);
          row[names[s]] = values;
          found = true;
          break;
        }
        if (!found) row[names[s]] = nullptr;
      }
      rows.push_back(row);
    }
    figures[fig] = rows;
  }
  j["figures"] = figures;
  nlohmann::json per = nlohmann::json::object();
  for (size_t s = 0; s < docs.size(); ++s) {
    nlohmann::json d = docs[s];
    d.erase("figures");
    d.erase("observations");
    per[names[s]] = d;  // conventions, grasps, actuation, timing
  }
  j["per_setup"] = per;
  return j.dump(2);
}

}  // namespace graspq::experiments
