#include "graspq/planner/refine.h"

#include <nlopt.h>

#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <vector>

#include "graspq/common/error.h"

namespace graspq::planner {
namespace {

nlopt_algorithm ToNlopt(RefineAlgorithm a) {
  switch (a) {
    case RefineAlgorithm::kSbplx: return NLOPT_LN_SBPLX;
    case RefineAlgorithm::kBobyqa: return NLOPT_LN_BOBYQA;
    case RefineAlgorithm::kCobyla: return NLOPT_LN_COBYLA;
    case RefineAlgorithm::kNelderMead: return NLOPT_LN_NELDERMEAD;
  }
  return NLOPT_LN_SBPLX;
}

std::string ResultName(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "success";
    case NLOPT_STOPVAL_REACHED: return "stopval_reached";
    case NLOPT_FTOL_REACHED: return "ftol_reached";
    case NLOPT_XTOL_REACHED: return "xtol_reached";
    case NLOPT_MAXEVAL_REACHED: return "maxeval_reached";
    case NLOPT_MAXTIME_REACHED: return "maxtime_reached";
    case NLOPT_FAILURE: return "failure";
    case NLOPT_INVALID_ARGS: return "invalid_args";
    case NLOPT_OUT_OF_MEMORY: return "out_of_memory";
    case NLOPT_ROUNDOFF_LIMITED: return "roundoff_limited";
    case NLOPT_FORCED_STOP: return "forced_stop";
    default: return "unknown(" + std::to_string(static_cast<int>(r)) + ")";
  }
}

struct CallbackData {
  const std::function<double(const Eigen::VectorXd&)>* f = nullptr;
  nlopt_opt opt = nullptr;
  int evaluations = 0;
  int max_evaluations = 0;
  double best_value = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd best_x;
  std::exception_ptr error;
};

double Callback(unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  (void)grad;  // derivative-free algorithms only
  if (d->error || d->evaluations >= d->max_evaluations) {
    nlopt_force_stop(d->opt);
    return d->best_value;
  }
  Eigen::VectorXd xv = Eigen::Map<const Eigen::VectorXd>(x, n);
  double v = -std::numeric_limits<double>::infinity();
  try {
    v = (*d->f)(xv);
  } catch (...) {
    d->error = std::current_exception();
    nlopt_force_stop(d->opt);
    return 0.0;
  }
  ++d->evaluations;
  if (!std::isfinite(v)) v = -std::numeric_limits<double>::infinity();
  if (v > d->best_value) {
    d->best_value = v;
    d->best_x = xv;
  }
  // NLopt dislikes infinities: report a large negative finite number instead.
  return std::isfinite(v) ? v : -1e300;
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};

}  // namespace

std::string RefineAlgorithmName(RefineAlgorithm a) {
  switch (a) {
    case RefineAlgorithm::kSbplx: return "sbplx";
    case RefineAlgorithm::kBobyqa: return "bobyqa";
    case RefineAlgorithm::kCobyla: return "cobyla";
    case RefineAlgorithm::kNelderMead: return "neldermead";
  }
  return "sbplx";
}

RefineAlgorithm ParseRefineAlgorithm(const std::string& name) {
  for (RefineAlgorithm a : {RefineAlgorithm::kSbplx, RefineAlgorithm::kBobyqa, RefineAlgorithm::kCobyla,
                            RefineAlgorithm::kNelderMead}) {
    if (RefineAlgorithmName(a) == name) return a;
  }
  throw InputError("unknown refinement algorithm '" + name + "' (expected sbplx, bobyqa, cobyla or neldermead)");
}

void RefineOptions::Validate() const {
  GRASPQ_THROW_UNLESS(max_evaluations >= 1, "refine.max_evaluations must be >= 1, got ", max_evaluations);
  GRASPQ_THROW_UNLESS(std::isfinite(xtol_rel) && xtol_rel >= 0, "refine.xtol_rel must be finite and >= 0, got ",
                      xtol_rel);
}

RefineResult MaximizeInBox(const std::function<double(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x0,
                           const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                           const Eigen::VectorXd& initial_step, const RefineOptions& options) {
  options.Validate();
  const Eigen::Index n = x0.size();
  GRASPQ_THROW_UNLESS(n >= 1, "refine: empty parameter vector");
  GRASPQ_THROW_UNLESS(lower.size() == n && upper.size() == n && initial_step.size() == n,
                      "refine: sizes differ: x0 ", n, ", lower ", lower.size(), ", upper ", upper.size(),
                      ", initial_step ", initial_step.size());
  for (Eigen::Index i = 0; i < n; ++i) {
    GRASPQ_THROW_UNLESS(std::isfinite(lower[i]) && std::isfinite(upper[i]) && lower[i] <= upper[i],
                        "refine: bad box at coordinate ", i, ": [", lower[i], ", ", upper[i], "]");
    GRASPQ_THROW_UNLESS(std::isfinite(initial_step[i]) && initial_step[i] > 0,
                        "refine: initial_step[", i, "] must be > 0, got ", initial_step[i]);
  }
  Eigen::VectorXd x = x0.cwiseMax(lower).cwiseMin(upper);

  RefineResult result;
  CallbackData data;
  data.f = &f;
  data.max_evaluations = options.max_evaluations;
  const double v0 = f(x);
  data.evaluations = 1;
  data.best_value = std::isfinite(v0) ? v0 : -std::numeric_limits<double>::infinity();
  data.best_x = x;
  result.initial_value = v0;

  std::string stop = "maxeval_reached";
  if (options.max_evaluations > 1) {
    std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter> opt(
        nlopt_create(ToNlopt(options.algorithm), static_cast<unsigned>(n)));
    GRASPQ_DEMAND(opt != nullptr, "nlopt_create failed for n = ", n);
    data.opt = opt.get();
    // Points where lower == upper are fixed: NLopt handles equal bounds, but give them a tiny step.
    std::vector<double> lo(lower.data(), lower.data() + n), hi(upper.data(), upper.data() + n);
    std::vector<double> step(initial_step.data(), initial_step.data() + n);
    nlopt_set_lower_bounds(opt.get(), lo.data());
    nlopt_set_upper_bounds(opt.get(), hi.data());
    nlopt_set_initial_step(opt.get(), step.data());
    nlopt_set_max_objective(opt.get(), &Callback, &data);
    // The evaluation at x0 above counts; NLopt evaluates x0 again, which costs one call.
    nlopt_set_maxeval(opt.get(), options.max_evaluations - 1);
    nlopt_set_xtol_rel(opt.get(), options.xtol_rel);
    std::vector<double> xs(x.data(), x.data() + n);
    double fval = 0;
    const nlopt_result r = nlopt_optimize(opt.get(), xs.data(), &fval);
    stop = ResultName(r);
    if (data.error) std::rethrow_exception(data.error);
    if (r == NLOPT_FORCED_STOP && data.evaluations >= data.max_evaluations) stop = "maxeval_reached";
  }
  result.x = data.best_x;
  result.value = data.best_value;
  result.evaluations = data.evaluations;
  result.stop_reason = stop;
  return result;
}

}  // namespace graspq::planner
