// The paper's qualitative observations checked on a study's numbers (CheckPaperObservations): one table
// row per observation (id, figures, statement, threshold, check function). docs/paper-study.md.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "graspq/experiments/csv.h"
#include "graspq/experiments/paper_study.h"

namespace graspq::experiments {

// ---------------------------------------------------------------------------------------------------
// Observations

namespace {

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

namespace {

/// What a check found: the verdict and the numbers it looked at.
struct Verdict {
  bool holds = false;
  nlohmann::json numbers;
};

/// The series every check may need, computed once.
struct ObservationData {
  const PaperStudyResult& r;
  std::vector<Series> fig6_nc;  // Fig. 6 over the number of contacts
  std::vector<Series> fig5_nc;  // Fig. 5 over the number of contacts
};

/// One row of the observation table: the paper's statement, where it is checked, how, and with which
/// threshold (the tolerance or the meaning given to a vague word).
struct ObservationSpec {
  const char* id;
  const char* figures;
  std::string statement;
  double threshold;
  Verdict (*check)(const ObservationData& data, double threshold);
};

Verdict AllNonDecreasing(const std::vector<Series>& series) {
  Verdict v{true, nlohmann::json::array()};
  for (const Series& s : series) {
    const bool h = NonDecreasing(s);
    v.holds = v.holds && h;
    v.numbers.push_back(SeriesJson(s, h));
  }
  return v;
}

Verdict NonDecreasingInContactsFig6(const ObservationData& d, double) { return AllNonDecreasing(d.fig6_nc); }
Verdict NonDecreasingInContactsFig5(const ObservationData& d, double) { return AllNonDecreasing(d.fig5_nc); }

Verdict ZeroWithTwoContacts(const ObservationData& d, double) {
  Verdict v{true, nlohmann::json::array()};
  for (const Series& s : d.fig6_nc) {
    const double x = ValueAt(s, 2);
    const bool h = IsZero(x);
    v.holds = v.holds && h;
    v.numbers.push_back({{"series", s.name}, {"value_nc2", x}, {"holds", h}});
  }
  return v;
}

Verdict LittleChangeFourToFive(const ObservationData& d, double threshold) {
  Verdict v{true, nullptr};
  nlohmann::json list = nlohmann::json::array();
  double worst = 0.0;
  for (const auto* series : {&d.fig5_nc, &d.fig6_nc}) {
    for (const Series& s : *series) {
      const double v4 = ValueAt(s, 4), v5 = ValueAt(s, 5);
      const double m = std::max(std::abs(v4), std::abs(v5));
      const double rel = m > kZero ? std::abs(v5 - v4) / m : 0.0;
      const bool h = rel <= threshold;
      worst = std::max(worst, rel);
      v.holds = v.holds && h;
      list.push_back({{"series", s.name}, {"v4", v4}, {"v5", v5}, {"relative_change", rel}, {"holds", h}});
    }
  }
  v.numbers = {{"worst_relative_change", worst}, {"series", list}};
  return v;
}

Verdict PowerGraspMuchHigher(const ObservationData& d, double threshold) {
  Verdict v{true, nullptr};
  nlohmann::json list = nlohmann::json::array();
  double smallest = std::numeric_limits<double>::infinity();
  for (const auto* series : {&d.fig5_nc, &d.fig6_nc}) {
    for (const Series& s : *series) {
      const double v5 = ValueAt(s, 5), v6 = ValueAt(s, 6);
      const double ratio =
          std::abs(v5) > kZero ? v6 / v5 : (v6 > kZero ? std::numeric_limits<double>::infinity() : 0.0);
      const bool h = v6 > kZero && v6 >= threshold * v5;
      smallest = std::min(smallest, ratio);
      v.holds = v.holds && h;
      list.push_back({{"series", s.name}, {"v5", v5}, {"v6", v6}, {"ratio", ratio}, {"holds", h}});
    }
  }
  v.numbers = {{"smallest_ratio", smallest}, {"series", list}};
  return v;
}

Verdict NonDecreasingInParameter(const ObservationData& d, const std::string& sweep) {
  Verdict v{true, nlohmann::json::array()};
  for (const Series& s : ParameterSeries(d.r, sweep)) {
    const bool h = NonDecreasing(s);
    bool strict = true;
    for (size_t i = 1; i < s.y.size(); ++i) strict = strict && s.y[i] > s.y[i - 1];
    v.holds = v.holds && h;
    nlohmann::json j = SeriesJson(s, h);
    j["strictly_increasing"] = strict;
    v.numbers.push_back(j);
  }
  return v;
}
Verdict NonDecreasingInFriction(const ObservationData& d, double) { return NonDecreasingInParameter(d, "friction"); }
Verdict NonDecreasingInMaxForce(const ObservationData& d, double) { return NonDecreasingInParameter(d, "max_force"); }

Verdict PgrAtLeastPcr(const ObservationData& d, double) {
  Verdict v{!d.r.fig4.empty(), nlohmann::json::array()};
  for (const auto& row : d.r.fig4) {
    const bool h = Ge(row.pgr.value, row.pcr.value);
    v.holds = v.holds && h;
    v.numbers.push_back({{"nz", row.nz}, {"pcr", row.pcr.value}, {"pgr", row.pgr.value}, {"holds", h}});
  }
  return v;
}

Verdict PgrPositiveWherePcrZero(const ObservationData& d, double) {
  Verdict v{false, nullptr};
  for (const auto& row : d.r.fig4) {
    if (row.nz != 1) continue;
    v.holds = IsZero(row.pcr.value) && row.pgr.value > kZero;
    v.numbers = {{"pcr", row.pcr.value},
                 {"pcr_status", row.pcr.status},
                 {"pgr", row.pgr.value},
                 {"pgr_best_combination", row.pgr.combination}};
  }
  return v;
}

Verdict NonDecreasingInSynergies(const ObservationData& d, double) {
  std::map<std::string, Series> series;
  for (const auto& row : d.r.fig4) {
    series["fig4 PCR precision5"].x.push_back(row.nz);
    series["fig4 PCR precision5"].y.push_back(row.pcr.value);
  }
  for (const auto& row : d.r.fig5) {
    Series& s = series["fig5 PGR " + row.grasp];
    s.x.push_back(row.nz);
    s.y.push_back(row.pgr.value);
  }
  std::vector<Series> list;
  for (auto& [name, s] : series) {
    s.name = name;
    list.push_back(s);
  }
  return AllNonDecreasing(list);
}

/// A Fig. 7 point as JSON (the values every underactuation check reports).
nlohmann::json Fig7Point(const Fig7Row& row) {
  return {{"sweep", row.sweep},         {"mu", row.friction},     {"f_max", row.max_force},
          {"q_f", row.q_f.value},       {"q_u", row.q_u.value},   {"pgr_full", row.pgr_full.value},
          {"pgr_synergies", row.pgr_synergies.value}};
}

Verdict UnderactuatedLower(const ObservationData& d, double) {
  Verdict v{!d.r.fig7.empty(), nlohmann::json::array()};
  for (const auto& row : d.r.fig7) {
    const bool h = Ge(row.q_f.value, row.q_u.value) && Ge(row.pgr_full.value, row.pgr_synergies.value);
    v.holds = v.holds && h;
    nlohmann::json p = Fig7Point(row);
    p["holds"] = h;
    v.numbers.push_back(p);
  }
  return v;
}

Verdict UnderactuatedSameTrend(const ObservationData& d, double) {
  Verdict v{!d.r.fig7.empty(), nlohmann::json::array()};
  auto sign = [](double a, double b) {  // step from a to b
    if (Ge(a, b) && Ge(b, a)) return 0;
    return b > a ? 1 : -1;
  };
  for (const std::string sweep : {"friction", "max_force"}) {
    const std::vector<Series> ps = ParameterSeries(d.r, sweep);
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
      v.holds = v.holds && h;
      v.numbers.push_back({{"sweep", sweep},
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
  return v;
}

Verdict UnderactuatedSlightlyLower(const ObservationData& d, double threshold) {
  Verdict v{!d.r.fig7.empty(), nullptr};
  nlohmann::json points = nlohmann::json::array();
  double min_ratio_q = std::numeric_limits<double>::infinity(), min_ratio_pgr = min_ratio_q;
  for (const auto& row : d.r.fig7) {
    const double rq = row.q_f.value > kZero ? row.q_u.value / row.q_f.value : 1.0;
    const double rp = row.pgr_full.value > kZero ? row.pgr_synergies.value / row.pgr_full.value : 1.0;
    min_ratio_q = std::min(min_ratio_q, rq);
    min_ratio_pgr = std::min(min_ratio_pgr, rp);
    const bool h = rq >= threshold && rp >= threshold;
    v.holds = v.holds && h;
    nlohmann::json p = Fig7Point(row);
    p["ratio_q"] = rq;
    p["ratio_pgr"] = rp;
    p["holds"] = h;
    points.push_back(p);
  }
  v.numbers = {{"smallest_ratio_q_u_over_q_f", min_ratio_q},
               {"smallest_ratio_pgr_synergies_over_full", min_ratio_pgr},
               {"points", points}};
  return v;
}

/// The paper's observations, one row each, in the order of docs/paper-study.md.
std::vector<ObservationSpec> ObservationTable() {
  const std::string little = CsvNumber(kLittleChange), much = CsvNumber(kMuchHigher),
                    slight = CsvNumber(kSlightlyLower);
  return {
      {"nondecreasing_in_contacts_fig5", "5",
       "Quality is non-decreasing in the number of contacts: for every nz of Fig. 5, "
       "PGR(3) ≤ PGR(4) ≤ PGR(5) ≤ PGR(6) (relative tolerance 1e-6).",
       kObservationTolerance, &NonDecreasingInContactsFig5},
      {"nondecreasing_in_contacts_fig6", "6",
       "Quality is non-decreasing in the number of contacts: for every μ and f_max series of "
       "Fig. 6, PGR and Q_F at nc+1 ≥ at nc (nc = 2..5; relative tolerance 1e-6).",
       kObservationTolerance, &NonDecreasingInContactsFig6},
      {"zero_with_two_contacts", "6",
       "With two contacts the quality is zero: PGR = 0 and Q_F = 0 at nc = 2 for every series of Fig. 6.", kZero,
       &ZeroWithTwoContacts},
      {"little_change_4_to_5", "5, 6",
       "Little change from 4 to 5 contacts: |v(5) − v(4)| ≤ " + little +
           "·max(v(4), v(5)) for every series of Fig. 5 and Fig. 6.",
       kLittleChange, &LittleChangeFourToFive},
      {"power_grasp_much_higher", "5, 6",
       "Much higher quality for the 6-contact power grasp: v(6) ≥ " + much +
           "·v(5) for every series of Fig. 5 and Fig. 6 (and v(6) > 0).",
       kMuchHigher, &PowerGraspMuchHigher},
      {"nondecreasing_in_friction", "6, 7",
       "Quality is higher with μ: every PGR, Q_F and Q_U series of Fig. 6 and 7 is non-decreasing in μ "
       "(relative tolerance 1e-6); `strictly_increasing` tells whether it also grows at every step.",
       kObservationTolerance, &NonDecreasingInFriction},
      {"nondecreasing_in_max_force", "6, 7",
       "Quality is higher with f_max: every PGR, Q_F and Q_U series of Fig. 6 and 7 is non-decreasing in f_max "
       "(relative tolerance 1e-6); `strictly_increasing` tells whether it also grows at every step.",
       kObservationTolerance, &NonDecreasingInMaxForce},
      {"pgr_ge_pcr", "4", "PGR ≥ PCR for every number of synergies (Fig. 4).", kObservationTolerance,
       &PgrAtLeastPcr},
      {"pgr_positive_where_pcr_zero", "4",
       "With one synergy the PCR is zero while the PGR is positive (Fig. 4, nz = 1).", kZero,
       &PgrPositiveWherePcrZero},
      {"nondecreasing_in_synergies", "4, 5",
       "PCR and PGR are non-decreasing in the number of activated synergies (the controllable "
       "internal forces of nz synergies contain those of nz − 1): Fig. 4 and every grasp of Fig. 5.",
       kObservationTolerance, &NonDecreasingInSynergies},
      {"underactuated_lower", "7",
       "Underactuation lowers the quality: Q_U ≤ Q_F and PGR(first synergies) ≤ PGR(fully actuated) "
       "at every μ and f_max of Fig. 7.",
       kObservationTolerance, &UnderactuatedLower},
      {"underactuated_same_trend", "7",
       "Underactuated and fully actuated values follow the same trend: along each sweep of Fig. 7 every "
       "step changes Q_U like Q_F and PGR(synergies) like PGR(full) in sign (up / flat within 1e-6 / down).",
       kObservationTolerance, &UnderactuatedSameTrend},
      {"underactuated_slightly_lower", "7",
       "Underactuation lowers the quality only slightly: Q_U ≥ " + slight + "·Q_F and PGR(synergies) ≥ " + slight +
           "·PGR(full) wherever the fully actuated value is positive.",
       kSlightlyLower, &UnderactuatedSlightlyLower},
  };
}

}  // namespace

std::vector<Observation> CheckPaperObservations(const PaperStudyResult& r) {
  const ObservationData data{r, Fig6ContactSeries(r), Fig5ContactSeries(r)};
  std::vector<Observation> out;
  for (const ObservationSpec& spec : ObservationTable()) {
    const Verdict v = spec.check(data, spec.threshold);
    out.push_back({spec.id, spec.figures, spec.statement, v.holds, v.numbers.dump(), spec.threshold});
  }
  return out;
}

}  // namespace graspq::experiments
