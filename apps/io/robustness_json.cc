#include "io/robustness_json.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "graspq/common/error.h"
#include "io/cli_checks.h"

namespace graspq::app {
namespace {

using nlohmann::json;
using quality::ContactStiffness;

std::string Field(const std::string& where, const std::string& name) {
  return where + ": " + name;
}

double Number(const json& j, const std::string& what) {
  GRASPQ_THROW_UNLESS(j.is_number(), what, ": expected a number, got ", j.dump());
  const double v = j.get<double>();
  GRASPQ_THROW_UNLESS(std::isfinite(v), what, ": not finite");
  return v;
}

Eigen::MatrixXd Matrix(const json& j, const std::string& what) {
  GRASPQ_THROW_UNLESS(j.is_array() && !j.empty(), what, ": expected a non-empty list of rows");
  const int rows = static_cast<int>(j.size());
  GRASPQ_THROW_UNLESS(j[0].is_array() && !j[0].empty(), what,
                      ": expected a list of rows (row 0 is not a non-empty list)");
  const int cols = static_cast<int>(j[0].size());
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    GRASPQ_THROW_UNLESS(j[r].is_array() && static_cast<int>(j[r].size()) == cols, what, ": row ", r,
                        " has ", j[r].is_array() ? j[r].size() : 0, " entries, expected ", cols);
    for (int c = 0; c < cols; ++c) {
      m(r, c) = Number(j[r][c], what + "[" + std::to_string(r) + "][" + std::to_string(c) + "]");
    }
  }
  return m;
}

json MatrixJson(const Eigen::MatrixXd& m) {
  json rows = json::array();
  for (int r = 0; r < m.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

json PerContact(const Eigen::VectorXd& f) {
  json out = json::array();
  for (int i = 0; i + 2 < f.size(); i += 3) out.push_back({f[i], f[i + 1], f[i + 2]});
  return out;
}

json MarginsJson(const std::vector<quality::Margin>& ms) {
  json out = json::array();
  for (const auto& m : ms) {
    out.push_back({{"contact", m.contact},
                   {"margin", quality::MarginKindName(m.kind)},
                   {"value_N", m.value}});
  }
  return out;
}

json Conventions(const quality::PcrOptions& o, double torque_scale) {
  json c = {{"margins", "d_c = f_n - f_min, d_f = (mu f_n - |f_t|)/sqrt(1+mu^2), d_max = f_max - |f|"},
            {"force", "f = -G_K^R w + E y, G_K^R = K G^T (G K G^T)^-1, K = (Ks^-1 + J Kq^-1 J^T)^-1"},
            {"torque_scale_m", torque_scale},
            {"reference", "Pozzi, Malvezzi, Prattichizzo, RA-L 2017, eqs. (15), (18)-(20)"}};
  if (o.method == quality::PcrMethod::kBicchiCost) c["bicchi_k_N"] = o.bicchi_k;
  return c;
}

}  // namespace

RobustnessInput ParseRobustnessFields(const json& grasp, const std::string& where, int nc,
                                      double length_to_m) {
  GRASPQ_THROW_UNLESS(grasp.is_object(), where, ": expected a JSON object");
  GRASPQ_THROW_UNLESS(std::isfinite(length_to_m) && length_to_m > 0.0, where,
                      ": bad length unit factor ", length_to_m);
  RobustnessInput in;
  const double L = length_to_m;
  if (grasp.contains("hand_jacobian")) {
    in.has_hand_jacobian = true;
    in.hand_jacobian = Matrix(grasp["hand_jacobian"], Field(where, "hand_jacobian")) * L;
    GRASPQ_THROW_UNLESS(in.hand_jacobian.rows() == 3 * nc, Field(where, "hand_jacobian"),
                        ": expected 3·nc = ", 3 * nc, " rows for ", nc, " contacts, got ",
                        in.hand_jacobian.rows(), " x ", in.hand_jacobian.cols());
  }
  const long nq = in.hand_jacobian.cols();
  if (grasp.contains("synergies")) {
    in.synergies = Matrix(grasp["synergies"], Field(where, "synergies"));
    GRASPQ_THROW_UNLESS(!in.has_hand_jacobian || in.synergies.rows() == nq,
                        Field(where, "synergies"), ": expected ", nq,
                        " rows (nq = columns of hand_jacobian), got ", in.synergies.rows());
  }
  if (grasp.contains("activated_synergies")) {
    const json& a = grasp["activated_synergies"];
    GRASPQ_THROW_UNLESS(a.is_number_integer(), Field(where, "activated_synergies"),
                        ": expected an integer, got ", a.dump());
    in.activated_synergies = a.get<int>();
    GRASPQ_THROW_UNLESS(in.synergies.size() > 0, Field(where, "activated_synergies"),
                        ": given without \"synergies\"");
    GRASPQ_THROW_UNLESS(in.activated_synergies >= 0 && in.activated_synergies <= in.synergies.cols(),
                        Field(where, "activated_synergies"), ": ", in.activated_synergies,
                        " is outside [0, ", in.synergies.cols(), "] (columns of synergies)");
  }
  if (grasp.contains("joint_stiffness")) {
    const json& k = grasp["joint_stiffness"];
    const std::string f = Field(where, "joint_stiffness");
    if (k.is_number()) {
      in.joint_stiffness = Number(k, f) * L * Eigen::MatrixXd::Identity(nq, nq);
    } else if (k.is_array() && !k.empty() && k[0].is_number()) {
      GRASPQ_THROW_UNLESS(static_cast<long>(k.size()) == nq, f, ": diagonal has ", k.size(),
                          " entries, expected nq = ", nq);
      in.joint_stiffness = Eigen::MatrixXd::Zero(nq, nq);
      for (long i = 0; i < nq; ++i) {
        in.joint_stiffness(i, i) = Number(k[i], f + "[" + std::to_string(i) + "]") * L;
      }
    } else {
      in.joint_stiffness = Matrix(k, f) * L;
    }
    quality::ValidateSpd(in.joint_stiffness, f.c_str());
  }
  if (grasp.contains("contact_stiffness")) {
    in.has_contact_stiffness = true;
    const json& k = grasp["contact_stiffness"];
    const std::string f = Field(where, "contact_stiffness");
    if (k.is_number()) {
      const double v = Number(k, f) / L;
      in.contact_stiffness = ContactStiffness::Uniform(v, v);
    } else if (k.is_object()) {
      GRASPQ_THROW_UNLESS(k.contains("tangential") && k.contains("normal"), f,
                          ": expected {\"tangential\": k_t, \"normal\": k_n}");
      in.contact_stiffness = ContactStiffness::Uniform(Number(k["tangential"], f + ".tangential") / L,
                                                       Number(k["normal"], f + ".normal") / L);
    } else {
      const Eigen::MatrixXd m = Matrix(k, f);
      if (m.cols() == 2 && m.rows() == nc) {
        for (int i = 0; i < nc; ++i) {
          in.contact_stiffness.per_contact.emplace_back(m(i, 0) / L, m(i, 1) / L);
        }
      } else {
        GRASPQ_THROW_UNLESS(m.rows() == 3 * nc && m.cols() == 3 * nc, f, ": expected nc = ", nc,
                            " pairs [k_t, k_n] or a ", 3 * nc, " x ", 3 * nc, " matrix, got ",
                            m.rows(), " x ", m.cols());
        in.contact_stiffness = ContactStiffness::Full(m / L);
      }
    }
  }
  if (grasp.contains("min_force")) {
    in.min_force = Number(grasp["min_force"], Field(where, "min_force"));
    GRASPQ_THROW_UNLESS(in.min_force >= 0.0, Field(where, "min_force"), ": must be >= 0, got ",
                        in.min_force);
  }
  if (grasp.contains("external_wrench")) {
    const json& w = grasp["external_wrench"];
    const std::string f = Field(where, "external_wrench");
    GRASPQ_THROW_UNLESS(w.is_array() && w.size() == 6, f,
                        ": expected [fx, fy, fz, mx, my, mz], got ", w.dump());
    for (int i = 0; i < 6; ++i) {
      in.external_wrench[i] = Number(w[i], f + "[" + std::to_string(i) + "]") * (i >= 3 ? L : 1.0);
    }
  }
  if (grasp.contains("pgr_groups")) {
    const json& g = grasp["pgr_groups"];
    const std::string f = Field(where, "pgr_groups");
    GRASPQ_THROW_UNLESS(g.is_array() && static_cast<int>(g.size()) == nc, f, ": expected ", nc,
                        " integer labels (one per contact), got ", g.dump());
    for (std::size_t i = 0; i < g.size(); ++i) {
      GRASPQ_THROW_UNLESS(g[i].is_number_integer(), f, "[", i, "]: expected an integer, got ", g[i].dump());
      in.pgr_groups.push_back(g[i].get<int>());
    }
  }
  if (grasp.contains("pcr_method")) {
    const json& m = grasp["pcr_method"];
    GRASPQ_THROW_UNLESS(m.is_string(), Field(where, "pcr_method"), ": expected a string");
    in.pcr_method = quality::ParsePcrMethod(m.get<std::string>(), Field(where, "pcr_method"));
  }
  if (grasp.contains("pgr_method")) {
    const json& m = grasp["pgr_method"];
    GRASPQ_THROW_UNLESS(m.is_string(), Field(where, "pgr_method"), ": expected a string");
    in.pgr_method = quality::ParsePgrMethod(m.get<std::string>(), Field(where, "pgr_method"));
  }
  if (grasp.contains("bicchi_k")) {
    in.bicchi_k = Number(grasp["bicchi_k"], Field(where, "bicchi_k"));
    GRASPQ_THROW_UNLESS(*in.bicchi_k > 0.0, Field(where, "bicchi_k"), ": must be > 0");
  }
  if (grasp.contains("pgr_budget")) {
    const json& b = grasp["pgr_budget"];
    const std::string f = Field(where, "pgr_budget");
    GRASPQ_THROW_UNLESS(b.is_object(), f, ": expected {\"max_evaluations\": n, \"time_limit_s\": s}");
    for (auto it = b.begin(); it != b.end(); ++it) {
      GRASPQ_THROW_UNLESS(it.key() == "max_evaluations" || it.key() == "time_limit_s", f,
                          ": unknown key \"", it.key(), "\"");
    }
    if (b.contains("max_evaluations")) {
      GRASPQ_THROW_UNLESS(b["max_evaluations"].is_number_integer() &&
                              b["max_evaluations"].get<std::int64_t>() >= 0,
                          f, ".max_evaluations: expected an integer >= 0");
      in.pgr_max_evaluations = b["max_evaluations"].get<std::int64_t>();
    }
    if (b.contains("time_limit_s")) {
      in.pgr_time_limit_s = Number(b["time_limit_s"], f + ".time_limit_s");
      GRASPQ_THROW_UNLESS(*in.pgr_time_limit_s >= 0.0, f, ".time_limit_s: must be >= 0");
    }
  }
  return in;
}

quality::RobustnessModel MakeRobustnessModel(const std::vector<quality::Contact>& contacts,
                                             const Eigen::Vector3d& reference_point,
                                             double torque_scale, const RobustnessInput& input,
                                             const std::string& where) {
  GRASPQ_THROW_UNLESS(input.has_hand_jacobian, where,
                      ": the robustness measures need \"hand_jacobian\"");
  quality::RobustnessModel m;
  m.contacts = contacts;
  m.reference_point = reference_point;
  m.torque_scale = torque_scale;
  m.hand_jacobian = input.hand_jacobian;
  m.joint_stiffness = input.joint_stiffness;
  if (input.has_contact_stiffness) m.contact_stiffness = input.contact_stiffness;
  m.synergies = input.synergies;
  m.activated_synergies = input.activated_synergies;
  m.min_force = input.min_force;
  m.external_wrench = input.external_wrench;
  m.pgr_groups = input.pgr_groups;
  try {
    m.Validate();
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return m;
}

json RobustnessFieldsToJson(const quality::RobustnessModel& m) {
  json j;
  j["hand_jacobian"] = MatrixJson(m.hand_jacobian);
  if (m.synergies.size() > 0) {
    j["synergies"] = MatrixJson(m.synergies);
    if (m.activated_synergies >= 0) j["activated_synergies"] = m.activated_synergies;
  }
  if (m.joint_stiffness.size() > 0) j["joint_stiffness"] = MatrixJson(m.joint_stiffness);
  const ContactStiffness& k = m.contact_stiffness;
  if (k.full) {
    j["contact_stiffness"] = MatrixJson(*k.full);
  } else if (!k.per_contact.empty()) {
    json pairs = json::array();
    for (const auto& p : k.per_contact) pairs.push_back({p[0], p[1]});
    j["contact_stiffness"] = pairs;
  } else {
    j["contact_stiffness"] = {{"tangential", k.tangential}, {"normal", k.normal}};
  }
  j["min_force"] = m.min_force;
  if (!m.pgr_groups.empty()) j["pgr_groups"] = m.pgr_groups;
  if (!m.external_wrench.isZero(0.0)) {
    j["external_wrench"] = std::vector<double>(m.external_wrench.data(), m.external_wrench.data() + 6);
  }
  return j;
}

json PcrToJson(const quality::PcrResult& r, const quality::PcrOptions& o, double torque_scale) {
  json j;
  j["value"] = std::isinf(r.value) ? json(nullptr) : json(r.value);
  j["method"] = quality::PcrMethodName(r.method);
  j["status"] = quality::PcrStatusName(r.status);
  j["units"] = r.method == quality::PcrMethod::kExact
                   ? "N (wrench components N and N*m/torque_scale)"
                   : "N^2 (1 / mean Bicchi cost)";
  j["min_margin_N"] = r.min_margin;
  j["sigma_max_GKR"] = r.sigma_max_right_inverse;
  j["internal_force_dimension"] = r.internal_force_dimension;
  j["rank_grasp_matrix"] = r.rank_grasp_matrix;
  if (r.method == quality::PcrMethod::kBicchiCost) j["bicchi_cost"] = r.bicchi_cost;
  // The certificate behind the status (exact solve; docs/robustness.md "Status").
  j["certificate"] = {{"dual_bound_N", std::isfinite(r.dual_bound) ? json(r.dual_bound) : json(nullptr)},
                      {"gap_N", std::isfinite(r.gap) ? json(r.gap) : json(nullptr)},
                      {"primal_residual_N", r.primal_residual},
                      {"dual_residual", r.dual_residual},
                      {"solver_status", quality::SocpStatusName(r.solver_status)},
                      {"optimality_tolerance", o.optimality_tolerance}};
  j["active_constraints"] = MarginsJson(r.active);
  j["force_world_N"] = PerContact(r.force_world);
  j["internal_force_world_N"] = PerContact(r.internal_force_world);
  j["conventions"] = Conventions(o, torque_scale);
  return j;
}

json PgrToJson(const quality::PgrResult& r, const quality::PgrOptions& o, double torque_scale) {
  json j;
  const bool syngrasp = o.method == quality::PgrMethod::kSyngrasp;
  j["value"] = r.value;
  j["method"] = quality::PcrMethodName(syngrasp ? quality::PcrMethod::kBicchiCost : o.pcr.method);
  j["pgr_method"] = quality::PgrMethodName(o.method);
  j["status"] = quality::PgrStatusName(r.status);
  json combo = json::array();
  for (auto s : r.best_combination) combo.push_back(quality::ContactStateName(s));
  j["best_combination"] = combo;
  j["best_index"] = r.best_index;
  quality::PcrOptions best_options = o.pcr;
  if (syngrasp) best_options.method = quality::PcrMethod::kBicchiCost;
  j["best_pcr"] = PcrToJson(r.best, best_options, torque_scale);
  j["combinations"] = {{"total", r.total},
                       {"evaluated", r.evaluated},
                       {"pruned_rank", r.pruned_rank},
                       {"pruned_bound", r.pruned_bound},
                       {"unexplored", r.unexplored}};
  j["upper_bound"] = std::isinf(r.upper_bound) ? json(nullptr) : json(r.upper_bound);
  j["budget"] = {{"max_evaluations", o.max_evaluations}, {"time_limit_s", o.time_limit_seconds}};
  j["seconds"] = r.seconds;
  if (syngrasp) {
    j["conventions"] = {
        {"states", "SynGrasp BruteForcePGR: sticking: 3 world components; sliding: the world-z component "
                   "(column G_i e_z, stiffness e_z^T Ks_i e_z) read as a force along n_i by the cost; "
                   "detached: removed"},
        {"reference_point", "re-made for every combination: centroid of the remaining contacts, normals "
                            "n_i = unit(c - p_i) (SGmakeObject); the grasp's c and normals are not used"},
        {"pcr", "1/(V*/n_a), Bicchi's cost over the sticking and sliding contacts (SGVcost_PGR), minimised "
                "to convergence; G_K^R with K = Ks; every combination evaluated"},
        {"reference", "SynGrasp 2.2 BruteForcePGR.m / SGVcost_PGR.m (Pozzi, Malvezzi, Prattichizzo, RA-L 2017 code)"}};
  } else {
    j["conventions"] = {
        {"states", "sticking: 3-D force; sliding: normal force only (column G_i n_i, stiffness "
                   "1/(n^T Ks_i^-1 n)); detached: removed"},
        {"reference_point", "fixed (no re-centring after detachment)"}};
  }
  return j;
}

json InternalForcesToJson(const quality::InternalForceBasis& b) {
  json j;
  j["dimension"] = b.dimension;
  j["basis_world"] = b.basis.rows() ? MatrixJson(b.basis) : json::array();
  j["rank_grasp_matrix"] = b.rank_grasp_matrix;
  json sv = json::array();
  for (int i = 0; i < b.singular_values.size(); ++i) sv.push_back(b.singular_values[i]);
  j["singular_values"] = sv;
  j["threshold"] = b.threshold;
  j["components"] = "world x, y, z per contact, contact-major; orthonormal columns";
  return j;
}

void AddRobustnessOptions(CLI::App& cmd, RobustnessCliOptions* o) {
  cmd.add_option("--pcr-method", o->pcr_method,
                 "PCR method: exact (eq. 18, default) or bicchi_cost (SynGrasp); overrides pcr_method")
      ->check(CLI::IsMember({"exact", "bicchi_cost"}));
  cmd.add_option("--pgr-method", o->pgr_method,
                 "PGR definition: graspq (default) or syngrasp (the SynGrasp toolbox's BruteForcePGR, "
                 "reproduced with its quirks); overrides pgr_method")
      ->check(CLI::IsMember({"graspq", "syngrasp"}));
  cmd.add_option("--pgr-max-evaluations", o->pgr_max_evaluations,
                 "PGR budget: at most N combination PCRs (0 = no limit; overrides pgr_budget)")
      ->check(app::NonNegative());
  cmd.add_option("--pgr-time-limit", o->pgr_time_limit_s,
                 "PGR budget in seconds (0 = no limit; overrides pgr_budget)")
      ->check(app::NonNegative());
  cmd.add_option("--pgr-threads", o->threads, "Threads for the PGR search (result is the same)")
      ->check(app::Positive());
  cmd.add_flag("--no-pgr", o->no_pgr, "Skip the PGR search (PCR and internal forces only)");
}

json AddRobustnessMeasures(const json& doc, const std::string& source,
                           const std::vector<quality::Contact>& contacts,
                           const Eigen::Vector3d& reference_point, double torque_scale,
                           double length_to_m, const RobustnessCliOptions& cli, json* measures) {
  if (!doc.is_object() || !doc.contains("hand_jacobian")) return json();
  const int nc = static_cast<int>(contacts.size());
  const RobustnessInput in = ParseRobustnessFields(doc, source, nc, length_to_m);
  const quality::RobustnessModel model =
      MakeRobustnessModel(contacts, reference_point, torque_scale, in, source);
  quality::PgrOptions pgr;
  if (in.pcr_method) pgr.pcr.method = *in.pcr_method;
  if (!cli.pcr_method.empty()) pgr.pcr.method = quality::ParsePcrMethod(cli.pcr_method, "--pcr-method");
  if (in.pgr_method) pgr.method = *in.pgr_method;
  if (!cli.pgr_method.empty()) pgr.method = quality::ParsePgrMethod(cli.pgr_method, "--pgr-method");
  if (in.bicchi_k) pgr.pcr.bicchi_k = *in.bicchi_k;
  if (in.pgr_max_evaluations) pgr.max_evaluations = *in.pgr_max_evaluations;
  if (in.pgr_time_limit_s) pgr.time_limit_seconds = *in.pgr_time_limit_s;
  if (cli.pgr_max_evaluations >= 0) pgr.max_evaluations = cli.pgr_max_evaluations;
  if (cli.pgr_time_limit_s >= 0.0) pgr.time_limit_seconds = cli.pgr_time_limit_s;
  pgr.threads = std::max(1, cli.threads);
  const quality::PcrResult pcr = quality::ComputePcr(model, pgr.pcr);
  (*measures)["PCR"] = PcrToJson(pcr, pgr.pcr, torque_scale);
  if (!cli.no_pgr) {
    (*measures)["PGR"] = PgrToJson(quality::ComputePgr(model, pgr), pgr, torque_scale);
  }
  json forces = InternalForcesToJson(quality::ComputeInternalForces(model, pgr.pcr.internal_forces));
  forces["activated_synergies"] = model.ActiveSynergyCount();
  forces["fully_actuated"] = model.synergies.size() == 0;
  return forces;
}

std::string RobustnessTable(const quality::PcrResult& pcr, const quality::PgrResult* pgr,
                            const quality::InternalForceBasis& basis) {
  std::ostringstream o;
  o << "PCR (" << quality::PcrMethodName(pcr.method) << ")  " << pcr.value << "  ["
    << quality::PcrStatusName(pcr.status) << "]  min margin " << pcr.min_margin << " N\n";
  if (pgr) {
    o << "PGR  " << pgr->value << "  [" << quality::PgrStatusName(pgr->status) << "]  best:";
    for (auto s : pgr->best_combination) o << ' ' << quality::ContactStateName(s);
    o << "  (" << pgr->evaluated << " evaluated, " << pgr->pruned_rank << " rank-pruned, "
      << pgr->pruned_bound << " bound-pruned of " << pgr->total << ")\n";
  }
  o << "internal forces: dimension " << basis.dimension << "\n";
  return o.str();
}

}  // namespace graspq::app
