#include "graspq/experiments/external_sort.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <queue>
#include <vector>

#include "graspq/common/error.h"
#include "graspq/experiments/top_k.h"

namespace graspq::experiments {
namespace {

struct Keyed {
  double score;
  std::size_t index;
  std::string line;
};

bool KeyedBefore(const Keyed& a, const Keyed& b) { return RanksBefore(a.score, a.index, b.score, b.index); }

/// Run files hold "<score as %a>\t<index>\t<line>" so that the merge does not re-parse the lines; %a
/// round-trips doubles exactly.
std::string RunLine(const Keyed& k) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a\t%zu\t", k.score, k.index);
  return std::string(buf) + k.line + "\n";
}

bool ReadRunLine(std::ifstream& in, Keyed* k, const std::string& path) {
  std::string text;
  if (!std::getline(in, text)) {
    GRASPQ_THROW_UNLESS(!in.bad(), "external sort: error while reading '", path, "'");
    return false;
  }
  const std::size_t t1 = text.find('\t');
  const std::size_t t2 = t1 == std::string::npos ? t1 : text.find('\t', t1 + 1);
  GRASPQ_THROW_UNLESS(t2 != std::string::npos, "external sort: corrupt temporary file '", path, "'");
  k->score = std::strtod(text.substr(0, t1).c_str(), nullptr);
  k->index = static_cast<std::size_t>(std::strtoull(text.substr(t1 + 1, t2 - t1 - 1).c_str(), nullptr, 10));
  k->line = text.substr(t2 + 1);
  return true;
}

/// Temporary run files, removed when this goes out of scope.
class RunFiles {
 public:
  explicit RunFiles(std::string dir) : dir_(std::move(dir)) {}
  ~RunFiles() {
    for (const auto& p : paths_) std::remove(p.c_str());
  }
  RunFiles(const RunFiles&) = delete;
  RunFiles& operator=(const RunFiles&) = delete;
  std::string Create() {
    static std::atomic<unsigned long> counter{0};
    const std::string p = (std::filesystem::path(dir_) / ("graspq_sort_" + std::to_string(::getpid()) + "_" +
                                                          std::to_string(counter++) + ".run"))
                              .string();
    paths_.push_back(p);
    return p;
  }
  void Remove(const std::string& p) {
    std::remove(p.c_str());
    paths_.erase(std::remove(paths_.begin(), paths_.end(), p), paths_.end());
  }

 private:
  std::string dir_;
  std::vector<std::string> paths_;
};

void WriteRun(std::vector<Keyed>* chunk, const std::string& path) {
  std::sort(chunk->begin(), chunk->end(), KeyedBefore);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  GRASPQ_THROW_UNLESS(out.good(), "external sort: cannot write temporary file '", path, "'");
  for (const Keyed& k : *chunk) out << RunLine(k);
  out.flush();
  GRASPQ_THROW_UNLESS(out.good(), "external sort: cannot write temporary file '", path, "' (disk full?)");
  chunk->clear();
}

/// k-way merge of sorted run files into `sink`.
void Merge(const std::vector<std::string>& runs, const std::function<void(const Keyed&)>& sink) {
  std::vector<std::unique_ptr<std::ifstream>> in;
  struct Head {
    Keyed k;
    std::size_t run;
  };
  auto after = [](const Head& a, const Head& b) { return KeyedBefore(b.k, a.k); };
  std::priority_queue<Head, std::vector<Head>, decltype(after)> heap(after);
  for (std::size_t r = 0; r < runs.size(); ++r) {
    in.push_back(std::make_unique<std::ifstream>(runs[r], std::ios::binary));
    GRASPQ_THROW_UNLESS(in.back()->good(), "external sort: cannot read temporary file '", runs[r], "'");
    Head h{{}, r};
    if (ReadRunLine(*in.back(), &h.k, runs[r])) heap.push(std::move(h));
  }
  while (!heap.empty()) {
    Head h = heap.top();
    heap.pop();
    sink(h.k);
    if (ReadRunLine(*in[h.run], &h.k, runs[h.run])) heap.push(std::move(h));
  }
}

}  // namespace

void ExternalSortOptions::Validate() const {
  GRASPQ_THROW_UNLESS(max_lines_in_memory >= 1, "external sort: max_lines_in_memory must be >= 1");
  GRASPQ_THROW_UNLESS(fan_in >= 2, "external sort: fan_in must be >= 2, got ", fan_in);
  GRASPQ_THROW_UNLESS(temp_dir.empty() || std::filesystem::is_directory(temp_dir), "external sort: temporary "
                      "directory '", temp_dir, "' is not a directory");
}

ExternalSortStats ExternalSortLines(const std::function<bool(std::string*)>& next,
                                    const std::function<std::pair<double, std::size_t>(const std::string&)>& key,
                                    const std::function<void(const std::string&)>& emit,
                                    const ExternalSortOptions& options) {
  options.Validate();
  ExternalSortStats stats;
  RunFiles files(options.temp_dir.empty() ? std::filesystem::temp_directory_path().string() : options.temp_dir);
  std::vector<std::string> runs;
  std::vector<Keyed> chunk;
  std::string line;
  while (next(&line)) {
    const auto [score, index] = key(line);
    chunk.push_back(Keyed{score, index, line});
    ++stats.lines;
    if (chunk.size() == options.max_lines_in_memory) {
      runs.push_back(files.Create());
      WriteRun(&chunk, runs.back());
    }
  }
  if (runs.empty()) {  // everything fitted in memory
    std::sort(chunk.begin(), chunk.end(), KeyedBefore);
    for (const Keyed& k : chunk) emit(k.line);
    return stats;
  }
  if (!chunk.empty()) {
    runs.push_back(files.Create());
    WriteRun(&chunk, runs.back());
  }
  stats.runs = runs.size();
  while (runs.size() > options.fan_in) {  // intermediate passes
    std::vector<std::string> merged;
    for (std::size_t first = 0; first < runs.size(); first += options.fan_in) {
      const std::vector<std::string> group(runs.begin() + static_cast<std::ptrdiff_t>(first),
                                           runs.begin() + static_cast<std::ptrdiff_t>(
                                                              std::min(runs.size(), first + options.fan_in)));
      merged.push_back(files.Create());
      std::ofstream out(merged.back(), std::ios::binary | std::ios::trunc);
      GRASPQ_THROW_UNLESS(out.good(), "external sort: cannot write temporary file '", merged.back(), "'");
      Merge(group, [&](const Keyed& k) { out << RunLine(k); });
      out.flush();
      GRASPQ_THROW_UNLESS(out.good(), "external sort: cannot write temporary file '", merged.back(), "'");
      for (const auto& g : group) files.Remove(g);
    }
    runs = std::move(merged);
    ++stats.merge_passes;
  }
  ++stats.merge_passes;
  Merge(runs, [&](const Keyed& k) { emit(k.line); });
  return stats;
}

}  // namespace graspq::experiments
