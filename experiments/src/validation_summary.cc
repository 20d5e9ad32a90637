// Statistics and CSV files of the validation study (validation_study.h).
#include <algorithm>
#include <cmath>

#include "graspq/common/error.h"
#include "graspq/experiments/csv.h"
#include "graspq/experiments/rank_correlation.h"
#include "graspq/experiments/validation_study.h"

namespace graspq::experiments {
namespace {

// The usable rows of `object` ("" = all).
std::vector<const ValidationRow*> Select(const std::vector<ValidationRow>& rows,
                                         const std::string& object) {
  std::vector<const ValidationRow*> out;
  for (const ValidationRow& r : rows) {
    if (r.Usable() && (object.empty() || r.object == object)) out.push_back(&r);
  }
  return out;
}

double Spearman(const std::vector<const ValidationRow*>& rows, std::size_t measure) {
  std::vector<double> q, held;
  for (const ValidationRow* r : rows) {
    q.push_back(r->measures.values[measure]);
    held.push_back(r->HeldFraction());
  }
  return SpearmanCorrelation(q, held);
}

// Mean over the objects of TopKMean(measure, outcome, k) within each object.
double MeanTopK(const std::vector<std::vector<const ValidationRow*>>& per_object,
                std::size_t measure, int k, bool success) {
  double sum = 0;
  int n = 0;
  for (const auto& rows : per_object) {
    if (rows.empty()) continue;
    std::vector<double> q, outcome;
    for (const ValidationRow* r : rows) {
      q.push_back(r->measures.values[measure]);
      outcome.push_back(success ? (r->success ? 1.0 : 0.0) : r->HeldFraction());
    }
    sum += TopKMean(q, outcome, static_cast<std::size_t>(k));
    ++n;
  }
  return n > 0 ? sum / n : std::nan("");
}

}  // namespace

bool ValidationRow::Usable() const {
  if (!simulated || !error.empty() || tests == 0) return false;
  return std::all_of(measures.values.begin(), measures.values.end(),
                     [](double v) { return std::isfinite(v); });
}

ValidationStatistics ComputeValidationStatistics(const std::vector<ValidationRow>& rows,
                                                 const std::vector<int>& top_k) {
  for (int k : top_k) GRASPQ_THROW_UNLESS(k >= 1, "--top-k: every k must be >= 1, got ", k);
  ValidationStatistics s;
  s.top_k = top_k;
  for (const ValidationRow& r : rows) {
    if (std::find(s.objects.begin(), s.objects.end(), r.object) == s.objects.end())
      s.objects.push_back(r.object);
  }
  const std::vector<const ValidationRow*> all = Select(rows, "");
  std::vector<std::vector<const ValidationRow*>> per_object;
  for (const std::string& o : s.objects) per_object.push_back(Select(rows, o));
  s.rows = static_cast<int>(rows.size());
  s.usable = static_cast<int>(all.size());
  for (const ValidationRow* r : all) {
    s.successes += r->success ? 1 : 0;
    s.mean_held_fraction += r->HeldFraction();
  }
  s.success_rate = s.usable > 0 ? static_cast<double>(s.successes) / s.usable : std::nan("");
  s.mean_held_fraction = s.usable > 0 ? s.mean_held_fraction / s.usable : std::nan("");
  int objects_with_rows = 0;
  for (const auto& rows_o : per_object) {
    if (rows_o.empty()) continue;
    double n = 0;
    for (const ValidationRow* r : rows_o) n += r->success ? 1 : 0;
    s.object_success_rate += n / static_cast<double>(rows_o.size());
    ++objects_with_rows;
  }
  s.object_success_rate =
      objects_with_rows > 0 ? s.object_success_rate / objects_with_rows : std::nan("");
  const std::vector<std::string>& names = ValidationMeasureNames();
  for (std::size_t m = 0; m < names.size(); ++m) {
    MeasureStatistics ms;
    ms.measure = names[m];
    ms.spearman = Spearman(all, m);
    for (const auto& rows_o : per_object) ms.spearman_object.push_back(Spearman(rows_o, m));
    for (int k : top_k) {
      ms.top_k_success.push_back(MeanTopK(per_object, m, k, true));
      ms.top_k_held.push_back(MeanTopK(per_object, m, k, false));
    }
    s.measures.push_back(ms);
  }
  return s;
}

std::string ValidationCsv(const std::vector<ValidationRow>& rows) {
  std::vector<std::string> header = {"object", "grasp", "candidate", "contacts"};
  for (const std::string& n : ValidationMeasureNames()) {
    header.push_back(n);
    header.push_back(n + "_status");
  }
  for (const char* h : {"pgr_evaluated", "pgr_budget_hit", "simulated", "tests", "held",
                        "held_fraction", "success", "max_displacement", "settle_displacement",
                        "error", "measure_seconds", "simulation_seconds"}) {
    header.push_back(h);
  }
  std::string out = CsvLine(header);
  for (const ValidationRow& r : rows) {
    std::vector<std::string> f = {r.object, std::to_string(r.grasp), std::to_string(r.candidate),
                                  std::to_string(r.contacts)};
    for (std::size_t m = 0; m < ValidationMeasureNames().size(); ++m) {
      const bool has = m < r.measures.values.size();
      f.push_back(has ? CsvNumber(r.measures.values[m]) : "nan");
      f.push_back(has ? r.measures.status[m] : "not_computed");
    }
    for (const std::string& v :
         {std::to_string(r.measures.pgr_evaluated),
          std::string(r.measures.pgr_budget_hit ? "1" : "0"), std::string(r.simulated ? "1" : "0"),
          std::to_string(r.tests), std::to_string(r.held), CsvNumber(r.HeldFraction()),
          std::string(r.success ? "1" : "0"), CsvNumber(r.max_displacement),
          CsvNumber(r.settle_displacement), r.error, CsvNumber(r.measure_seconds),
          CsvNumber(r.simulation_seconds)}) {
      f.push_back(v);
    }
    out += CsvLine(f);
  }
  return out;
}

std::string ValidationTopKCsv(const ValidationStatistics& s) {
  std::vector<std::string> header = {"k"};
  for (const MeasureStatistics& m : s.measures) header.push_back(m.measure);
  header.push_back("all");
  std::string out = CsvLine(header);
  for (std::size_t i = 0; i < s.top_k.size(); ++i) {
    std::vector<std::string> f = {std::to_string(s.top_k[i])};
    for (const MeasureStatistics& m : s.measures) f.push_back(CsvNumber(m.top_k_success[i]));
    f.push_back(CsvNumber(s.object_success_rate));
    out += CsvLine(f);
  }
  return out;
}

}  // namespace graspq::experiments
