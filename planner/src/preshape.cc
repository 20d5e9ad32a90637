#include "graspq/planner/preshape.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "graspq/common/error.h"

namespace graspq::planner {
namespace {
constexpr int kDefaultSynergies = 2;  // nz when PreshapeOptions::synergies = 0, limited to the basis.
}  // namespace

void PreshapeOptions::Validate() const {
  GRASPQ_THROW_UNLESS(!mode.empty(), "preshape.mode must not be empty (auto, actuators or a synergy basis name)");
  GRASPQ_THROW_UNLESS(synergies >= 0, "preshape.synergies must be >= 0 (0 = min(2, basis columns)), got ",
                      synergies);
  GRASPQ_THROW_UNLESS(std::isfinite(synergy_sigmas) && synergy_sigmas > 0, "preshape.synergy_sigmas must be > 0, got ",
                      synergy_sigmas);
  GRASPQ_THROW_UNLESS(std::isfinite(synergy_range) && synergy_range > 0, "preshape.synergy_range must be > 0, got ",
                      synergy_range);
  GRASPQ_THROW_UNLESS(actuator_fraction > 0 && actuator_fraction <= 1,
                      "preshape.actuator_fraction must be in (0, 1], got ", actuator_fraction);
}

PreshapeModel::PreshapeModel(const kinematics::HandModel& hand, const PreshapeOptions& options) {
  options.Validate();
  const int nq = hand.nq();
  GRASPQ_THROW_UNLESS(nq >= 1, "hand ", hand.name, " has no movable joint");
  q_lower_ = kinematics::LowerLimits(hand);
  q_upper_ = kinematics::UpperLimits(hand);
  const kinematics::SynergyBasis* basis = nullptr;
  if (options.mode == "auto") {
    if (!hand.synergies.empty()) basis = &hand.synergies.front();
  } else if (options.mode != "actuators") {
    basis = &hand.Synergy(options.mode);  // throws listing the available names
  }
  if (basis != nullptr) {
    kind_ = PreshapeKind::kSynergy;
    basis_ = basis->name;
    const int nz_max = static_cast<int>(basis->S.cols());
    GRASPQ_THROW_UNLESS(options.synergies <= nz_max, "preshape.synergies = ", options.synergies, " but synergy basis '",
                        basis->name, "' of hand ", hand.name, " has ", nz_max, " columns");
    GRASPQ_THROW_UNLESS(nz_max >= 1, "synergy basis '", basis->name, "' of hand ", hand.name, " has no column");
    const int nz = options.synergies > 0 ? options.synergies : std::min(kDefaultSynergies, nz_max);
    base_ = basis->q0;
    matrix_ = basis->S.leftCols(nz);
    lower_.resize(nz);
    upper_.resize(nz);
    for (int i = 0; i < nz; ++i) {
      double half = options.synergy_range;
      if (basis->explained_variance.size() > i && basis->explained_variance[i] > 0) {
        half = options.synergy_sigmas * std::sqrt(basis->explained_variance[i]);
      }
      lower_[i] = -half;
      upper_[i] = half;
      labels_.push_back(basis->name + "[" + std::to_string(i) + "]");
    }
    open_ = Eigen::VectorXd::Zero(nz);
  } else {
    kind_ = PreshapeKind::kActuator;
    const int na = hand.na();
    GRASPQ_THROW_UNLESS(na >= 1, "hand ", hand.name, " has no actuator");
    base_ = hand.open_posture.size() == nq ? hand.open_posture : Eigen::VectorXd::Zero(nq);
    base_ = base_.cwiseMax(q_lower_).cwiseMin(q_upper_);
    matrix_.resize(nq, na);
    lower_ = Eigen::VectorXd::Zero(na);
    upper_.resize(na);
    for (int a = 0; a < na; ++a) {
      const auto& act = hand.actuators[static_cast<std::size_t>(a)];
      const bool closing = act.closing_sign != 0;
      matrix_.col(a) = (closing ? act.closing_sign : 1.0) * act.ratios;
      // Range of u keeping every driven joint inside its limits (u = 0 is the open posture).
      double u_lo = -std::numeric_limits<double>::infinity(), u_hi = std::numeric_limits<double>::infinity();
      for (int k = 0; k < nq; ++k) {
        const double rate = matrix_(k, a);
        if (rate == 0) continue;
        const double to_upper = std::isfinite(q_upper_[k]) ? (q_upper_[k] - base_[k]) / rate : M_PI / 2 / std::abs(rate);
        const double to_lower = std::isfinite(q_lower_[k]) ? (q_lower_[k] - base_[k]) / rate : -M_PI / 2 / std::abs(rate);
        u_hi = std::min(u_hi, std::max(to_upper, to_lower));
        u_lo = std::max(u_lo, std::min(to_upper, to_lower));
      }
      if (!std::isfinite(u_hi) || !std::isfinite(u_lo) || u_hi < u_lo) u_lo = u_hi = 0;
      if (closing) {
        // Closing actuators: from the open posture up to a fraction of the way to the closing limit.
        lower_[a] = 0;
        upper_[a] = options.actuator_fraction * std::max(0.0, u_hi);
      } else {
        // Non-closing actuators (spread, scissor): anywhere in their range.
        lower_[a] = std::min(0.0, u_lo);
        upper_[a] = std::max(0.0, u_hi);
      }
      labels_.push_back(act.name);
    }
    open_ = Eigen::VectorXd::Zero(na);
  }
  open_ = open_.cwiseMax(lower_).cwiseMin(upper_);
}

std::string PreshapeModel::kind_name() const { return kind_ == PreshapeKind::kSynergy ? "synergy" : "actuator"; }

Eigen::VectorXd PreshapeModel::JointValues(const Eigen::VectorXd& z) const {
  GRASPQ_THROW_UNLESS(z.size() == dimension(), "pre-shape activation has ", z.size(), " entries, expected ",
                      dimension());
  GRASPQ_THROW_UNLESS(z.allFinite(), "pre-shape activation is not finite: ", z.transpose());
  const Eigen::VectorXd q = base_ + matrix_ * z;
  return q.cwiseMax(q_lower_).cwiseMin(q_upper_);
}

}  // namespace graspq::planner
