// The PGR (eq. (19)): a pruned best-first search over the contact-state combinations
// (docs/robustness.md, "PGR search" and "Bounds").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/common/parallel.h"
#include "graspq/quality/pgr_syngrasp.h"
#include "graspq/quality/robustness.h"
#include "robustness_internal.h"

namespace graspq::quality {

const char* PgrStatusName(PgrStatus status) {
  switch (status) {
    case PgrStatus::kOptimal: return "optimal";
    case PgrStatus::kEvaluationBudget: return "evaluation_budget";
    case PgrStatus::kTimeLimit: return "time_limit";
  }
  return "?";
}

void PgrOptions::Validate() const {
  pcr.Validate();
  GRASPQ_THROW_UNLESS(max_evaluations >= 0, "PGR: max_evaluations must be >= 0, got ",
                      max_evaluations);
  GRASPQ_THROW_UNLESS(std::isfinite(time_limit_seconds) && time_limit_seconds >= 0.0,
                      "PGR: time_limit_seconds must be >= 0, got ", time_limit_seconds);
  GRASPQ_THROW_UNLESS(threads >= 1, "PGR: threads must be >= 1, got ", threads);
  GRASPQ_THROW_UNLESS(batch_size >= 1, "PGR: batch_size must be >= 1, got ", batch_size);
}

namespace {

using internal::BicchiV;
using internal::BuildStructure;
using internal::AddInternalForceBasis;
using internal::EvaluateStructure;
using internal::GramMinEigenvalue;
using internal::kInf;
using internal::MarginBound;
using internal::Prepare;
using internal::Prepared;
using internal::Structure;

struct Leaf {
  std::int64_t index;
  double bound;  // valid upper bound on the leaf's PCR
};

class PgrSearch {
 public:
  PgrSearch(const RobustnessModel& model, const PgrOptions& opt)
      : opt_(opt), p_(Prepare(model, opt.pcr.grasp_rank_tolerance)), start_(Clock::now()) {
    nc_ = p_.nc;
    // State groups in order of first appearance (each contact its own group without labels).
    std::vector<int> labels;
    for (int i = 0; i < nc_; ++i) {
      const int label = model.pgr_groups.empty() ? i : model.pgr_groups[static_cast<std::size_t>(i)];
      const auto it = std::find(labels.begin(), labels.end(), label);
      if (it == labels.end()) {
        labels.push_back(label);
        groups_.emplace_back();
      }
      groups_[static_cast<std::size_t>(std::find(labels.begin(), labels.end(), label) - labels.begin())].push_back(i);
    }
    ng_ = static_cast<int>(groups_.size());
    GRASPQ_THROW_UNLESS(ng_ <= kMaxPgrGroups, "PGR: at most ", kMaxPgrGroups, " contact-state groups, got ", ng_,
                        " (", nc_, " contacts; give RobustnessModel::pgr_groups, e.g. one group per link)");
    total_ = 1;
    for (int g = 0; g < ng_; ++g) total_ *= 3;
    bicchi_ = opt.pcr.method == PcrMethod::kBicchiCost;
    // Per-group Gram contributions and their suffix sums (sticking).
    for (const auto& members : groups_) {
      Matrix6d stick = Matrix6d::Zero(), slide = Matrix6d::Zero();
      for (int i : members) {
        stick += p_.gram_stick[i];
        slide += p_.gram_slide[i];
      }
      group_stick_.push_back(stick);
      group_slide_.push_back(slide);
    }
    suffix_.assign(ng_ + 1, Matrix6d::Zero());
    for (int g = ng_ - 1; g >= 0; --g) suffix_[g] = suffix_[g + 1] + group_stick_[g];
    if (bicchi_ && p_.limit) {
      const BicchiV v(opt.pcr.bicchi_k);
      for (int i = 0; i < nc_; ++i) lb_v_.push_back(2.0 * v(-0.5 * (p_.fmax[i] - p_.fmin)));
    }
  }

  PgrResult Run() {
    PgrResult res;
    res.total = total_;
    // The all-sticking combination first: its optimum seeds the warm starts and the best value.
    const std::vector<ContactState> all(nc_, ContactState::kSticking);
    {
      const Structure s = BuildStructure(p_, all, opt_.pcr.internal_forces);
      best_ = EvaluateStructure(p_, s, opt_.pcr, Eigen::VectorXd());
      best_index_ = 0;
      best_value_ = std::max(0.0, best_.value);
      if (opt_.warm_start && best_.status == PcrStatus::kOptimal) warm_ = best_.force_world;
      ++evaluated_;
    }
    if (!s_full_rank(std::vector<ContactState>(ng_, ContactState::kSticking))) {
      // Every combination is a downgrade of the all-sticking one: all rank deficient.
      pruned_rank_ = total_ - 1;
      done_ = true;
    } else if (!opt_.prune) {
      Exhaustive();
    } else {
      std::vector<ContactState> st(ng_, ContactState::kSticking);
      Dfs(0, Matrix6d::Zero(), kInf, &st);
      collecting_done_ = true;
      if (!stopped_) Flush();
      if (!stopped_) done_ = true;
    }
    res.value = best_value_;
    res.best_index = best_index_;
    res.best_combination = ContactStates(best_index_);
    res.best = best_;
    res.evaluated = evaluated_;
    res.pruned_rank = pruned_rank_;
    res.pruned_bound = pruned_bound_;
    res.unexplored = total_ - evaluated_ - pruned_rank_ - pruned_bound_;
    res.status = stop_status_;
    if (res.unexplored == 0) res.status = PgrStatus::kOptimal;
    res.upper_bound = res.status == PgrStatus::kOptimal ? best_value_
                                                        : std::max(best_value_, remaining_bound_);
    res.seconds = Seconds();
    return res;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kChunk = 1 << 18;

  double Seconds() const {
    return std::chrono::duration<double>(Clock::now() - start_).count();
  }

  // Per-contact states of the group combination `index`.
  std::vector<ContactState> ContactStates(std::int64_t index) const {
    const std::vector<ContactState> group_states = CombinationFromIndex(index, ng_);
    std::vector<ContactState> st(static_cast<std::size_t>(nc_));
    for (int g = 0; g < ng_; ++g) {
      for (int i : groups_[g]) st[static_cast<std::size_t>(i)] = group_states[static_cast<std::size_t>(g)];
    }
    return st;
  }

  // Min over a group's contacts of their margin bounds in `state`.
  double GroupMarginBound(int g, ContactState state) const {
    double b = kInf;
    for (int i : groups_[g]) b = std::min(b, MarginBound(p_, i, state));
    return b;
  }

  // Rank test of a group combination.
  bool s_full_rank(const std::vector<ContactState>& group_states) const {
    Matrix6d gram = Matrix6d::Zero();
    for (int g = 0; g < ng_; ++g) {
      if (group_states[g] == ContactState::kSticking) gram += group_stick_[g];
      if (group_states[g] == ContactState::kSliding) gram += group_slide_[g];
    }
    return GramMinEigenvalue(gram) > p_.gram_threshold;
  }

  // The time budget, checked every 256 calls (DFS nodes) and between batches.
  bool TimeUp() {
    if (opt_.time_limit_seconds <= 0.0) return false;
    if ((++clock_calls_ & 255u) != 0 && !time_up_) return time_up_;
    time_up_ = time_up_ || Seconds() > opt_.time_limit_seconds;
    return time_up_;
  }

  // Upper bound of a leaf's value from its group states and λ_min of its Gram matrix.
  double LeafBound(const std::vector<ContactState>& group_states, double lambda_min) const {
    if (bicchi_) {
      if (!p_.limit) return kInf;
      double sum = 0.0;
      int na = 0;
      for (int g = 0; g < ng_; ++g) {
        if (group_states[g] == ContactState::kDetached) continue;
        for (int i : groups_[g]) {
          sum += lb_v_[i];
          ++na;
        }
      }
      return sum > 0.0 ? na / sum : kInf;
    }
    double b = kInf;
    for (int g = 0; g < ng_; ++g) b = std::min(b, GroupMarginBound(g, group_states[g]));
    if (!std::isfinite(b)) return kInf;
    return b * std::sqrt(std::max(0.0, lambda_min));
  }

  void Exhaustive() {
    for (std::int64_t idx = 1; idx < total_; ++idx) {
      chunk_.push_back({idx, kInf});
      if (chunk_.size() >= kChunk) {
        Flush();
        if (stopped_) return;
      }
    }
    collecting_done_ = true;
    Flush();
    if (!stopped_) done_ = true;
  }

  // Node: groups < i assigned (st), groups ≥ i sticking. `prefix` = Gram of the assigned part;
  // `bmin` = min margin bound over assigned active contacts.
  void Dfs(int i, const Matrix6d& prefix, double bmin, std::vector<ContactState>* st) {
    if (stopped_) return;
    if (i == ng_) return;
    if (TimeUp()) {
      Stop(PgrStatus::kTimeLimit, {}, 0);
      return;
    }
    for (int code = 0; code < 3; ++code) {
      if (stopped_) return;
      const ContactState s = static_cast<ContactState>(code);
      (*st)[i] = s;
      Matrix6d pre = prefix;
      if (s == ContactState::kSticking) pre += group_stick_[i];
      if (s == ContactState::kSliding) pre += group_slide_[i];
      const double b = std::min(bmin, GroupMarginBound(i, s));
      std::int64_t subtree = 1;
      for (int k = i + 1; k < ng_; ++k) subtree *= 3;
      const bool is_all_stick_node = s == ContactState::kSticking;  // same node as the parent
      double lmin = 0.0;
      if (!is_all_stick_node || i == ng_ - 1) {
        lmin = GramMinEigenvalue(pre + suffix_[i + 1]);
        if (!(lmin > p_.gram_threshold)) {
          pruned_rank_ += subtree;  // rank deficiency is inherited by every downgrade
          continue;
        }
        if (!bicchi_ && !is_all_stick_node) {
          // Subtree bound: every completion c has σ_min(G_c) ≤ σ_min(node) and min margin ≤ b (if
          // some assigned contact is active) or ≤ the largest single-contact bound of the suffix.
          double bs = b;
          if (!std::isfinite(bs)) {
            bs = -kInf;
            for (int k = i + 1; k < ng_; ++k) {  // ≥ the min over an active group's contacts
              for (int c : groups_[k]) bs = std::max(bs, MarginBound(p_, c, ContactState::kSliding));
            }
            if (i + 1 == ng_) bs = -kInf;  // no active contact at all (rank check caught it)
            if (!p_.limit) bs = kInf;
          }
          const double ub = bs * std::sqrt(std::max(0.0, lmin));
          if (ub < best_value_) {
            pruned_bound_ += subtree;
            continue;
          }
        }
      }
      if (i == ng_ - 1) {
        const std::int64_t idx = CombinationIndex(*st);
        if (idx != 0) {
          chunk_.push_back({idx, LeafBound(*st, lmin)});
          if (chunk_.size() >= kChunk) Flush();
        }
      } else {
        Dfs(i + 1, pre, b, st);
      }
    }
    (*st)[i] = ContactState::kSticking;
  }

  // Processes the collected leaves best bound first, in fixed-size batches.
  void Flush() {
    std::vector<Leaf> leaves;
    leaves.swap(chunk_);
    std::stable_sort(leaves.begin(), leaves.end(), [](const Leaf& a, const Leaf& b) {
      if (a.bound != b.bound) return a.bound > b.bound;
      return a.index < b.index;
    });
    const int B = opt_.batch_size;
    std::size_t pos = 0;
    while (pos < leaves.size()) {
      if (leaves[pos].bound < best_value_) {
        pruned_bound_ += static_cast<std::int64_t>(leaves.size() - pos);
        return;
      }
      if (opt_.time_limit_seconds > 0.0 && Seconds() > opt_.time_limit_seconds) {
        time_up_ = true;
        Stop(PgrStatus::kTimeLimit, leaves, pos);
        return;
      }
      std::size_t n = std::min<std::size_t>(B, leaves.size() - pos);
      if (opt_.max_evaluations > 0) {
        const std::int64_t left = opt_.max_evaluations - evaluated_;
        if (left <= 0) {
          Stop(PgrStatus::kEvaluationBudget, leaves, pos);
          return;
        }
        n = std::min<std::size_t>(n, static_cast<std::size_t>(left));
      }
      // Leaves of this batch with a bound below the best at batch start are pruned, not solved.
      const double best_at_start = best_value_;
      std::vector<PcrResult> out(n);
      std::vector<char> solved(n, 0), pruned(n, 0);
      ParallelFor(n, opt_.threads, [&](std::size_t k, int) {
        const Leaf& leaf = leaves[pos + k];
        if (leaf.bound < best_at_start) {
          pruned[k] = 1;
          return;
        }
        const std::vector<ContactState> st = ContactStates(leaf.index);
        // The basis E only after the bound prune below (it is the expensive part of the structure).
        Structure s = BuildStructure(p_, st, opt_.pcr.internal_forces, /*need_basis=*/false);
        if (!s.full_rank) {
          out[k] = EvaluateStructure(p_, s, opt_.pcr, warm_);
          solved[k] = 2;  // rank deficient (exhaustive mode)
          return;
        }
        if (opt_.prune && !bicchi_) {
          double b = kInf;
          for (int i = 0; i < nc_; ++i) b = std::min(b, MarginBound(p_, i, st[i]));
          if (b / s.sigma_max < best_at_start) {
            pruned[k] = 1;
            return;
          }
        }
        AddInternalForceBasis(p_, opt_.pcr.internal_forces, &s);
        out[k] = EvaluateStructure(p_, s, opt_.pcr, warm_);
        solved[k] = 1;
      });
      for (std::size_t k = 0; k < n; ++k) {
        if (pruned[k]) {
          ++pruned_bound_;
          continue;
        }
        if (solved[k] == 2 && opt_.prune) {
          ++pruned_rank_;
          continue;
        }
        ++evaluated_;
        const double v = std::max(0.0, out[k].value);
        const std::int64_t idx = leaves[pos + k].index;
        if (v > best_value_ || (v == best_value_ && v > 0.0 && idx < best_index_)) {
          best_value_ = v;
          best_index_ = idx;
          best_ = std::move(out[k]);
        }
      }
      pos += n;
    }
  }

  void Stop(PgrStatus status, const std::vector<Leaf>& leaves, std::size_t pos) {
    stopped_ = true;
    stop_status_ = status;
    // The bound of what is left is known only when the DFS had finished collecting.
    remaining_bound_ = collecting_done_ && pos < leaves.size() ? leaves[pos].bound : kInf;
  }

  const PgrOptions& opt_;
  Prepared p_;
  Clock::time_point start_;
  int nc_ = 0;
  int ng_ = 0;                                  // state groups
  std::vector<std::vector<int>> groups_;        // contacts of each group, in contact order
  std::vector<Matrix6d> group_stick_, group_slide_;
  unsigned clock_calls_ = 0;
  bool time_up_ = false;
  std::int64_t total_ = 0;
  bool bicchi_ = false;
  std::vector<Matrix6d> suffix_;
  std::vector<double> lb_v_;
  std::vector<Leaf> chunk_;
  Eigen::VectorXd warm_;
  PcrResult best_;
  double best_value_ = 0.0;
  std::int64_t best_index_ = 0;
  std::int64_t evaluated_ = 0, pruned_rank_ = 0, pruned_bound_ = 0;
  bool stopped_ = false, done_ = false, collecting_done_ = false;
  PgrStatus stop_status_ = PgrStatus::kOptimal;
  double remaining_bound_ = kInf;
};

}  // namespace

PgrResult ComputePgr(const RobustnessModel& model, const PgrOptions& options) {
  options.Validate();
  if (options.method == PgrMethod::kSyngrasp) return ComputeSyngraspPgr(model, options);
  PgrSearch search(model, options);
  return search.Run();
}

}  // namespace graspq::quality
