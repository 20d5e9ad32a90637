// PCR front door: names, options, the margins of eq. (15) and their bounds, dispatch by method.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/quality/robustness.h"
#include "robustness_internal.h"

namespace graspq::quality {
namespace internal {

double MarginBound(const Prepared& p, int i, ContactState state) {
  if (!p.limit || state == ContactState::kDetached) return kInf;
  const double half = 0.5 * (p.fmax[i] - p.fmin);
  if (state == ContactState::kSliding) return half;
  const double mu = p.mu[i];
  return std::min(half, mu * p.fmax[i] / (mu + std::sqrt(1.0 + mu * mu)));
}

std::vector<Margin> EvaluateMargins(const Prepared& p, const Structure& s,
                                    const Eigen::VectorXd& lambda) {
  std::vector<Margin> out;
  for (std::size_t a = 0; a < s.active.size(); ++a) {
    const int i = s.active[a];
    const int o = s.offset[a];
    if (s.states[i] == ContactState::kSticking) {
      const Eigen::Vector3d f = lambda.segment<3>(o);
      const Eigen::Vector3d n = p.frame[i].col(2);
      const double fn = n.dot(f);
      const double ft = (p.frame[i].leftCols<2>().transpose() * f).norm();
      out.push_back({i, MarginKind::kNormalForce, fn - p.fmin, 0.0});
      out.push_back({i, MarginKind::kFriction,
                     (p.mu[i] * fn - ft) / std::sqrt(1.0 + p.mu[i] * p.mu[i]), 0.0});
      if (p.limit) out.push_back({i, MarginKind::kMaxForce, p.fmax[i] - f.norm(), 0.0});
    } else {
      const double fn = lambda[o];
      out.push_back({i, MarginKind::kNormalForce, fn - p.fmin, 0.0});
      if (p.limit) out.push_back({i, MarginKind::kMaxForce, p.fmax[i] - std::abs(fn), 0.0});
    }
  }
  return out;
}

double MinMargin(const std::vector<Margin>& margins) {
  double t = kInf;
  for (const Margin& m : margins) t = std::min(t, m.value);
  return t;
}

double ForceScale(const Prepared& p, const Structure& s) {
  double F = std::max(p.fmin, s.lambda0.size() ? s.lambda0.cwiseAbs().maxCoeff() : 0.0);
  if (p.limit) {
    for (int i : s.active) F = std::max(F, p.fmax[i]);
  }
  return F > 0.0 ? F : 1.0;
}

// Fills the result fields that describe the force at λ = λ0 + E y.
void FillForces(const Prepared& p, const Structure& s, const Eigen::VectorXd& y, PcrResult* r) {
  const Eigen::MatrixXd& E = s.E.basis;
  const Eigen::VectorXd internal = E * y;
  r->y = y;
  r->force_world = s.M * (s.lambda0 + internal);
  r->internal_force_world = s.M * internal;
  r->margins = EvaluateMargins(p, s, s.lambda0 + internal);
}

void MarkActive(double scale, PcrResult* r) {
  r->active.clear();
  const double t = MinMargin(r->margins);
  for (const Margin& m : r->margins) {
    if (m.value - t <= 1e-6 * scale) r->active.push_back(m);
  }
  std::stable_sort(r->active.begin(), r->active.end(),
                   [](const Margin& a, const Margin& b) { return a.value < b.value; });
}

PcrResult EvaluateStructure(const Prepared& p, const Structure& s, const PcrOptions& opt,
                            const Eigen::VectorXd& warm_world) {
  if (!s.full_rank) {
    PcrResult r;
    r.method = opt.method;
    r.status = PcrStatus::kRankDeficient;
    r.states = s.states;
    r.rank_grasp_matrix = s.rank;
    r.force_world = Eigen::VectorXd::Zero(3 * p.nc);
    r.internal_force_world = Eigen::VectorXd::Zero(3 * p.nc);
    return r;
  }
  return opt.method == PcrMethod::kExact ? SolveExact(p, s, opt, warm_world)
                                         : SolveBicchi(p, s, opt, warm_world);
}

}  // namespace internal

const char* PcrMethodName(PcrMethod method) {
  return method == PcrMethod::kExact ? "exact" : "bicchi_cost";
}

PcrMethod ParsePcrMethod(const std::string& text, const std::string& field) {
  if (text == "exact") return PcrMethod::kExact;
  if (text == "bicchi_cost") return PcrMethod::kBicchiCost;
  throw InputError(field + ": unknown PCR method '" + text + "' (expected exact or bicchi_cost)");
}

const char* PcrStatusName(PcrStatus status) {
  switch (status) {
    case PcrStatus::kOptimal: return "optimal";
    case PcrStatus::kNoFeasibleForce: return "no_feasible_force";
    case PcrStatus::kRankDeficient: return "rank_deficient";
    case PcrStatus::kUnbounded: return "unbounded";
    case PcrStatus::kSolverFailure: return "solver_failure";
    case PcrStatus::kCapped: return "capped";
  }
  return "?";
}

const char* MarginKindName(MarginKind kind) {
  switch (kind) {
    case MarginKind::kNormalForce: return "normal_force";
    case MarginKind::kFriction: return "friction";
    case MarginKind::kMaxForce: return "max_force";
  }
  return "?";
}

void PcrOptions::Validate() const {
  GRASPQ_THROW_UNLESS(std::isfinite(bicchi_k) && bicchi_k > 0.0,
                      "PCR: bicchi_k must be finite and > 0, got ", bicchi_k);
  GRASPQ_THROW_UNLESS(grasp_rank_tolerance >= 1e-7 && grasp_rank_tolerance < 1.0,
                      "PCR: grasp_rank_tolerance must be in [1e-7, 1), got ", grasp_rank_tolerance);
  GRASPQ_THROW_UNLESS(feasibility_tolerance >= 0.0 && feasibility_tolerance < 1.0,
                      "PCR: feasibility_tolerance must be in [0, 1), got ", feasibility_tolerance);
  GRASPQ_THROW_UNLESS(optimality_tolerance > 0.0 && optimality_tolerance < 1.0,
                      "PCR: optimality_tolerance must be in (0, 1), got ", optimality_tolerance);
  GRASPQ_THROW_UNLESS(recession_tolerance >= 0.0 && recession_tolerance < 1.0,
                      "PCR: recession_tolerance must be in [0, 1), got ", recession_tolerance);
  GRASPQ_THROW_UNLESS(std::isfinite(capped_radius) && capped_radius > 0.0,
                      "PCR: capped_radius must be finite and > 0, got ", capped_radius);
  internal_forces.Validate();
  socp.Validate();
}

PcrResult ComputePcr(const RobustnessModel& model, const PcrOptions& options) {
  return ComputeCombinationPcr(
      model, std::vector<ContactState>(model.contacts.size(), ContactState::kSticking), options);
}

PcrResult ComputeCombinationPcr(const RobustnessModel& model,
                                const std::vector<ContactState>& states,
                                const PcrOptions& options) {
  options.Validate();
  GRASPQ_THROW_UNLESS(states.size() == model.contacts.size(), "contact states: ", states.size(),
                      " states for ", model.contacts.size(), " contacts");
  const internal::Prepared p = internal::Prepare(model, options.grasp_rank_tolerance);
  const internal::Structure s = internal::BuildStructure(p, states, options.internal_forces);
  return internal::EvaluateStructure(p, s, options, Eigen::VectorXd());
}

}  // namespace graspq::quality
