// The SynGrasp toolbox's PGR (BruteForcePGR.m, SGVcost_PGR.m), reproduced; see pgr_syngrasp.h.
#include "graspq/quality/pgr_syngrasp.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "graspq/common/error.h"
#include "graspq/common/parallel.h"
#include "graspq/quality/grasp_matrix.h"
#include "graspq/quality/internal_forces.h"
#include "graspq/quality/stiffness.h"

namespace graspq::quality {
namespace {

using Clock = std::chrono::steady_clock;

// Everything that does not depend on the combination.
struct Setup {
  int nc = 0;
  Eigen::MatrixXd Ks;     // 3nc × 3nc world
  Eigen::MatrixXd Kq;     // nq × nq
  Eigen::MatrixXd S;      // nq × nz (identity when fully actuated)
  Vector6d w = Vector6d::Zero();  // external wrench, moment / ρ
};

Setup MakeSetup(const RobustnessModel& model) {
  model.Validate();
  GRASPQ_THROW_UNLESS(model.limit_force_magnitude,
                      "PGR method syngrasp: limit_force_magnitude must be true (SGVcost_PGR always "
                      "bounds |f| by f_max)");
  Setup s;
  s.nc = static_cast<int>(model.contacts.size());
  const int nq = static_cast<int>(model.hand_jacobian.cols());
  s.Ks = ContactStiffnessMatrix(model.contacts, model.contact_stiffness);
  s.Kq = model.joint_stiffness.size() == 0 ? Eigen::MatrixXd::Identity(nq, nq) : model.joint_stiffness;
  s.S = model.synergies.size() == 0 ? Eigen::MatrixXd::Identity(nq, nq)
                                    : Eigen::MatrixXd(model.synergies.leftCols(model.ActiveSynergyCount()));
  s.w.head<3>() = model.external_wrench.head<3>();
  s.w.tail<3>() = model.external_wrench.tail<3>() / model.torque_scale;
  return s;
}

// Bicchi's v(σ) (Gabiccini et al. 2011) with its first and second derivatives; C² at σ = −k.
struct BicchiV {
  double k, a, b, c;
  explicit BicchiV(double kk)
      : k(kk), a(1.5 / std::pow(kk, 4)), b(4.0 / std::pow(kk, 3)), c(3.0 / (kk * kk)) {}
  double operator()(double s, double* d1, double* d2) const {
    if (s < -k) {
      const double s2 = s * s;
      *d1 = -1.0 / (s2 * s);
      *d2 = 3.0 / (s2 * s2);
      return 0.5 / s2;
    }
    *d1 = 2.0 * a * s + b;
    *d2 = 2.0 * a;
    return (a * s + b) * s + c;
  }
};

// One combination with the re-made virtual object.
struct Combination {
  std::vector<ContactState> states;
  std::vector<int> active;   // contact indices (not detached), in contact order
  std::vector<int> offset;   // reduced offset of each active contact
  std::vector<Eigen::Vector3d> normal;  // re-made normal of each active contact
  std::vector<double> mu, fmax;         // of each active contact
  int m = 0;
  int rank = 0;
  bool feasible = false;     // rank(G_c) = 6
  Eigen::MatrixXd M;         // 3nc × m selection (sticking I₃, sliding e_z)
  Eigen::MatrixXd E;         // m × d
  Eigen::VectorXd lambda0;   // −G_K^R w with K = Ks_c
};

Combination Build(const RobustnessModel& model, const Setup& su, const std::vector<ContactState>& states,
                  const PcrOptions& opt) {
  Combination c;
  c.states = states;
  std::vector<Contact> remaining;
  for (int i = 0; i < su.nc; ++i) {
    if (states[i] == ContactState::kDetached) continue;
    c.active.push_back(i);
    c.offset.push_back(c.m);
    c.m += states[i] == ContactState::kSticking ? 3 : 1;
    remaining.push_back(model.contacts[i]);
    c.mu.push_back(model.contacts[i].friction);
    c.fmax.push_back(model.contacts[i].max_force);
  }
  if (c.m < 6) return c;  // fewer than 6 force coordinates: rank(G_c) < 6
  // SGmakeObject: centre = centroid of the remaining contacts, normals towards it.
  const Eigen::Vector3d center = ContactCentroid(remaining);
  for (const Contact& k : remaining) {
    const Eigen::Vector3d d = center - k.p_WC;
    if (!(d.norm() > 0.0)) return c;  // a contact at the centroid: no normal (degenerate, rejected)
    c.normal.push_back(d / d.norm());
  }
  // The full-contact grasp matrix of the remaining contacts and the selection (SelectionMatrix.m).
  const Eigen::MatrixXd Gr = ComputeGraspMatrix(remaining, center, model.torque_scale);
  c.M = Eigen::MatrixXd::Zero(3 * su.nc, c.m);
  Eigen::MatrixXd Mr = Eigen::MatrixXd::Zero(3 * static_cast<int>(remaining.size()), c.m);
  for (std::size_t a = 0; a < c.active.size(); ++a) {
    const int i = c.active[a];
    const int r = 3 * static_cast<int>(a);
    if (states[i] == ContactState::kSticking) {
      c.M.block<3, 3>(3 * i, c.offset[a]).setIdentity();
      Mr.block<3, 3>(r, c.offset[a]).setIdentity();
    } else {
      c.M(3 * i + 2, c.offset[a]) = 1.0;  // world z, whatever the normal
      Mr(r + 2, c.offset[a]) = 1.0;
    }
  }
  const Eigen::MatrixXd Gc = Gr * Mr;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Gc);
  const Eigen::VectorXd sv = svd.singularValues();
  const double cut = opt.grasp_rank_tolerance * (sv.size() ? sv[0] : 0.0);
  for (int k = 0; k < sv.size(); ++k) c.rank += sv[k] > cut ? 1 : 0;
  c.feasible = c.rank == 6;
  if (!c.feasible) return c;
  // Feasibility and G_K^R with K = Ks_c (BruteForcePGR's "simplifying hypothesis").
  const Eigen::MatrixXd Ksc = c.M.transpose() * su.Ks * c.M;
  const Eigen::MatrixXd KGt = Ksc * Gc.transpose();
  const Eigen::LLT<Eigen::MatrixXd> gkg(Gc * KGt);
  c.lambda0 = -KGt * gkg.solve(su.w);
  // SGquasistaticMaps_PGR's P with Ks_c and Kq: its range is E with K = (Ks_c⁻¹ + J_c Kq⁻¹ J_cᵀ)⁻¹.
  const Eigen::MatrixXd Jc = c.M.transpose() * model.hand_jacobian;
  const Eigen::MatrixXd compliance =
      Ksc.llt().solve(Eigen::MatrixXd::Identity(c.m, c.m)) + Jc * su.Kq.llt().solve(Jc.transpose());
  Eigen::MatrixXd Keq = compliance.llt().solve(Eigen::MatrixXd::Identity(c.m, c.m));
  Keq = (0.5 * (Keq + Keq.transpose())).eval();
  c.E = ComputeControllableInternalForces(Gc, Keq, Jc * su.S, opt.internal_forces).basis;
  return c;
}

// SGVcost_PGR's V at λ = λ0 + E y, with gradient and Hessian in y (when asked), and the largest σ.
double Cost(const Combination& c, const RobustnessModel& model, const BicchiV& v, const Eigen::VectorXd& y,
            Eigen::VectorXd* grad, Eigen::MatrixXd* hess, double* sigma_max) {
  const Eigen::VectorXd lambda = c.lambda0 + c.E * y;
  Eigen::VectorXd gl = Eigen::VectorXd::Zero(c.m);
  Eigen::MatrixXd Hl = Eigen::MatrixXd::Zero(c.m, c.m);
  double V = 0.0, d1 = 0.0, d2 = 0.0;
  double smax = -std::numeric_limits<double>::infinity();
  const double fmin = model.min_force;
  for (std::size_t a = 0; a < c.active.size(); ++a) {
    const int o = c.offset[a];
    const Eigen::Vector3d& n = c.normal[a];
    if (c.states[c.active[a]] == ContactState::kSticking) {
      const Eigen::Vector3d f = lambda.segment<3>(o);
      const double nf = f.norm();
      const double fn = n.dot(f);
      const double alpha = 1.0 / std::sqrt(1.0 + c.mu[a] * c.mu[a]);
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      Eigen::Matrix3d Pn = Eigen::Matrix3d::Zero();
      if (nf > 0.0) {
        u = f / nf;
        Pn = (Eigen::Matrix3d::Identity() - u * u.transpose()) / nf;
      }
      const double s1 = fmin - fn, s2 = nf - c.fmax[a], s3 = alpha * nf - fn;
      smax = std::max({smax, s1, s2, s3});
      V += v(s1, &d1, &d2);
      gl.segment<3>(o) -= d1 * n;
      Hl.block<3, 3>(o, o) += d2 * n * n.transpose();
      V += v(s2, &d1, &d2);
      gl.segment<3>(o) += d1 * u;
      Hl.block<3, 3>(o, o) += d2 * u * u.transpose() + d1 * Pn;
      V += v(s3, &d1, &d2);
      const Eigen::Vector3d g = alpha * u - n;
      gl.segment<3>(o) += d1 * g;
      Hl.block<3, 3>(o, o) += d2 * g * g.transpose() + d1 * alpha * Pn;
    } else {
      // The coordinate (world z in G and J) is read as a force s along the re-made normal: s n·n = s.
      const double s = lambda[o];
      const double s1 = fmin - s, s2 = std::abs(s) - c.fmax[a];
      smax = std::max({smax, s1, s2});
      V += v(s1, &d1, &d2);
      gl[o] -= d1;
      Hl(o, o) += d2;
      V += v(s2, &d1, &d2);
      gl[o] += d1 * (s >= 0.0 ? 1.0 : -1.0);
      Hl(o, o) += d2;
    }
  }
  if (grad) *grad = c.E.transpose() * gl;
  if (hess) *hess = c.E.transpose() * Hl * c.E;
  if (sigma_max) *sigma_max = smax;
  return V;
}

// Minimises the convex V by damped Newton (Armijo backtracking) from y = 0. Returns whether it converged.
bool Minimise(const Combination& c, const RobustnessModel& model, const BicchiV& v, Eigen::VectorXd* y_out,
              double* V_out, int* steps) {
  const int d = static_cast<int>(c.E.cols());
  Eigen::VectorXd y = Eigen::VectorXd::Zero(d);
  Eigen::VectorXd g;
  Eigen::MatrixXd H;
  double V = Cost(c, model, v, y, &g, &H, nullptr);
  bool converged = d == 0;
  int it = 0;
  for (; it < 500 && d > 0; ++it) {
    Eigen::LDLT<Eigen::MatrixXd> ldlt(H);
    Eigen::VectorXd dy = -ldlt.solve(g);
    if (ldlt.info() != Eigen::Success || !dy.allFinite() || g.dot(dy) >= 0.0) {
      Eigen::MatrixXd Hr = H;
      Hr.diagonal().array() += 1e-12 * std::max(1.0, H.diagonal().cwiseAbs().maxCoeff());
      dy = -Hr.ldlt().solve(g);
      if (!dy.allFinite() || g.dot(dy) >= 0.0) dy = -g;
    }
    const double dec = -g.dot(dy);  // Newton decrement² (or the gradient's squared norm)
    if (dec <= 1e-11 * V) {  // V − V* ≈ dec/2: V* to ~5e-12 relative
      converged = true;
      break;
    }
    double step = 1.0, Vn = V;
    Eigen::VectorXd yn;
    int bt = 0;
    for (; bt < 60; ++bt) {
      yn = y + step * dy;
      Vn = Cost(c, model, v, yn, nullptr, nullptr, nullptr);
      if (std::isfinite(Vn) && Vn <= V - 1e-4 * step * dec) break;
      step *= 0.5;
    }
    if (bt == 60) {  // no measurable decrease: at the minimum to machine precision unless dec is large
      converged = dec <= 1e-8 * V;
      break;
    }
    y = yn;
    V = Cost(c, model, v, y, &g, &H, nullptr);
  }
  *y_out = y;
  *V_out = V;
  *steps = it;
  return converged;
}

PcrResult Evaluate(const RobustnessModel& model, const Setup& su, const Combination& c, const PcrOptions& opt) {
  PcrResult r;
  r.method = PcrMethod::kBicchiCost;
  r.states = c.states;
  r.rank_grasp_matrix = c.rank;
  r.force_world = Eigen::VectorXd::Zero(3 * su.nc);
  r.internal_force_world = Eigen::VectorXd::Zero(3 * su.nc);
  if (!c.feasible) {
    r.status = PcrStatus::kRankDeficient;
    return r;
  }
  const BicchiV v(opt.bicchi_k);
  Eigen::VectorXd y;
  double V = 0.0, smax = 0.0;
  int steps = 0;
  const bool ok = Minimise(c, model, v, &y, &V, &steps);
  Cost(c, model, v, y, nullptr, nullptr, &smax);
  const double na = static_cast<double>(c.active.size());
  r.internal_force_dimension = static_cast<int>(c.E.cols());
  r.y = y;
  r.newton_steps = steps;
  r.bicchi_cost = V / na;
  r.value = na / V;
  r.status = !ok ? PcrStatus::kSolverFailure : smax < -opt.bicchi_k ? PcrStatus::kOptimal : PcrStatus::kNoFeasibleForce;
  // Forces as the cost read them, and graspq's margins of eq. (15) with the re-made normals.
  const Eigen::VectorXd lambda = c.lambda0 + c.E * y;
  const Eigen::VectorXd internal = c.E * y;
  double t = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < c.active.size(); ++a) {
    const int i = c.active[a];
    const int o = c.offset[a];
    const Eigen::Vector3d& n = c.normal[a];
    Eigen::Vector3d f, fi;
    if (c.states[i] == ContactState::kSticking) {
      f = lambda.segment<3>(o);
      fi = internal.segment<3>(o);
    } else {
      f = lambda[o] * n;
      fi = internal[o] * n;
    }
    r.force_world.segment<3>(3 * i) = f;
    r.internal_force_world.segment<3>(3 * i) = fi;
    const double fn = n.dot(f);
    r.margins.push_back({i, MarginKind::kNormalForce, fn - model.min_force, 0.0});
    if (c.states[i] == ContactState::kSticking) {
      const double ft = (f - fn * n).norm();
      r.margins.push_back({i, MarginKind::kFriction, (c.mu[a] * fn - ft) / std::sqrt(1.0 + c.mu[a] * c.mu[a]), 0.0});
    }
    r.margins.push_back({i, MarginKind::kMaxForce, c.fmax[a] - f.norm(), 0.0});
  }
  for (const Margin& m : r.margins) t = std::min(t, m.value);
  r.min_margin = t;
  const double scale = std::max(1.0, *std::max_element(c.fmax.begin(), c.fmax.end()));
  for (const Margin& m : r.margins) {
    if (m.value - t <= 1e-6 * scale) r.active.push_back(m);
  }
  std::stable_sort(r.active.begin(), r.active.end(), [](const Margin& a, const Margin& b) { return a.value < b.value; });
  return r;
}

}  // namespace

PcrResult ComputeSyngraspCombinationPcr(const RobustnessModel& model, const std::vector<ContactState>& states,
                                        const PcrOptions& options) {
  options.Validate();
  GRASPQ_THROW_UNLESS(states.size() == model.contacts.size(), "contact states: ", states.size(), " states for ",
                      model.contacts.size(), " contacts");
  const Setup su = MakeSetup(model);
  return Evaluate(model, su, Build(model, su, states, options), options);
}

PgrResult ComputeSyngraspPgr(const RobustnessModel& model, const PgrOptions& options) {
  const auto t0 = Clock::now();
  options.Validate();
  const Setup su = MakeSetup(model);
  // State groups in order of first appearance (each contact its own group without labels).
  std::vector<int> labels, group_of(static_cast<std::size_t>(su.nc));
  for (int i = 0; i < su.nc; ++i) {
    const int label = model.pgr_groups.empty() ? i : model.pgr_groups[static_cast<std::size_t>(i)];
    auto it = std::find(labels.begin(), labels.end(), label);
    if (it == labels.end()) it = labels.insert(labels.end(), label);
    group_of[static_cast<std::size_t>(i)] = static_cast<int>(it - labels.begin());
  }
  const int ng = static_cast<int>(labels.size());
  GRASPQ_THROW_UNLESS(ng <= kMaxPgrGroups, "PGR: at most ", kMaxPgrGroups, " contact-state groups, got ", ng);
  std::int64_t total = 1;
  for (int g = 0; g < ng; ++g) total *= 3;
  auto contact_states = [&](std::int64_t index) {
    const std::vector<ContactState> gs = CombinationFromIndex(index, ng);
    std::vector<ContactState> st(static_cast<std::size_t>(su.nc));
    for (int i = 0; i < su.nc; ++i) st[static_cast<std::size_t>(i)] = gs[static_cast<std::size_t>(group_of[static_cast<std::size_t>(i)])];
    return st;
  };
  auto seconds = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };

  PgrResult res;
  res.total = total;
  res.best_combination = contact_states(0);
  bool have_best = false;
  const std::int64_t batch = std::max(1, options.batch_size) * std::max(1, options.threads);
  std::int64_t next = 0;
  while (next < total) {
    if (options.time_limit_seconds > 0.0 && seconds() > options.time_limit_seconds) {
      res.status = PgrStatus::kTimeLimit;
      break;
    }
    if (options.max_evaluations > 0 && res.evaluated >= options.max_evaluations) {
      res.status = PgrStatus::kEvaluationBudget;
      break;
    }
    const std::int64_t end = std::min(total, next + batch);
    const std::size_t n = static_cast<std::size_t>(end - next);
    std::vector<Combination> combos(n);
    std::vector<PcrResult> out(n);
    ParallelFor(n, options.threads, [&](std::size_t k, int) {
      combos[k] = Build(model, su, contact_states(next + static_cast<std::int64_t>(k)), options.pcr);
    });
    // Which of them are evaluated: the feasible ones, in index order, within the evaluation budget.
    std::vector<char> run(n, 0);
    std::int64_t budget_left = options.max_evaluations > 0 ? options.max_evaluations - res.evaluated : -1;
    std::size_t stop = n;
    for (std::size_t k = 0; k < n; ++k) {
      if (!combos[k].feasible) continue;
      if (budget_left == 0) {
        stop = k;
        break;
      }
      run[k] = 1;
      if (budget_left > 0) --budget_left;
    }
    ParallelFor(stop, options.threads, [&](std::size_t k, int) {
      if (run[k]) out[k] = Evaluate(model, su, combos[k], options.pcr);
    });
    for (std::size_t k = 0; k < stop; ++k) {
      if (!run[k]) {
        ++res.pruned_rank;
        continue;
      }
      ++res.evaluated;
      const double value = out[k].value;
      if (!have_best || value > res.value) {
        have_best = true;
        res.value = value;
        res.best_index = next + static_cast<std::int64_t>(k);
        res.best = std::move(out[k]);
      }
    }
    next += static_cast<std::int64_t>(stop);
    if (stop < n) {
      res.status = PgrStatus::kEvaluationBudget;
      break;
    }
  }
  if (!have_best) {  // every combination rejected (or none evaluated): value 0, all sticking
    res.best = ComputeSyngraspCombinationPcr(model, contact_states(0), options.pcr);
    res.best.value = 0.0;
  }
  res.best_combination = contact_states(res.best_index);
  res.unexplored = total - res.evaluated - res.pruned_rank;
  if (res.unexplored == 0) res.status = PgrStatus::kOptimal;
  if (res.status == PgrStatus::kOptimal) {
    res.upper_bound = res.value;
  } else {
    double fmax = 0.0;
    for (const Contact& k : model.contacts) fmax = std::max(fmax, k.max_force);
    const BicchiV v(options.pcr.bicchi_k);
    double d1 = 0.0, d2 = 0.0;
    res.upper_bound = std::max(res.value, 1.0 / (2.0 * v(-0.5 * (fmax - model.min_force), &d1, &d2)));
  }
  res.seconds = seconds();
  return res;
}

}  // namespace graspq::quality
