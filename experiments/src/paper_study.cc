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
    obs.push_back({{"id", ob.id}, {"figures", ob.figures}, {"statement", ob.statement}, {"threshold", ob.threshold},
                   {"holds", ob.holds}, {"numbers", nlohmann::json::parse(ob.numbers_json)}});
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
    nlohmann::json row = {
        {"id", o["id"]}, {"figures", o["figures"]}, {"statement", o["statement"]}, {"threshold", o["threshold"]}};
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
