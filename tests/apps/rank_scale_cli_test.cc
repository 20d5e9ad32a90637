// `graspq rank` at dataset scale: 10^5 JSON Lines candidates are ranked with a peak resident set that does
// not grow with the number of candidates (measured on the child process with wait4's rusage). Not
// registered in the sanitizer build (ASan's shadow memory and quarantine make RSS meaningless there).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scratch_dir.h"

namespace graspq::testing {
namespace {

using nlohmann::json;

/// Peak resident set size bound of `graspq rank --stream` (docs/formats/candidates.md, "Memory"):
/// the growth from 10^3 to 10^5 candidates, and the absolute peak at 10^5 (today's whole-document
/// ranking needed about 32 KB per candidate: 3.2 GB for 10^5).
constexpr long kMaxGrowthKiB = 16 * 1024;
constexpr long kMaxPeakKiB = 160 * 1024;

struct ChildRun {
  int exit_code = -1;
  long max_rss_kib = 0;
};

/// Runs graspq with `args` (no shell), stdout and stderr to files, and returns its exit code and peak RSS.
ChildRun RunMeasured(const std::vector<std::string>& args, const std::string& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    std::freopen((log + ".err").c_str(), "w", stderr);
    std::vector<char*> argv;
    std::string exe = GRASPQ_CLI;
    argv.push_back(exe.data());
    std::vector<std::string> copy = args;
    for (auto& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(exe.c_str(), argv.data());
    ::_exit(127);
  }
  ChildRun r;
  int status = 0;
  struct rusage usage {};
  if (pid > 0 && ::wait4(pid, &status, 0, &usage) == pid) {
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.max_rss_kib = usage.ru_maxrss;  // Linux: KiB
  }
  return r;
}

/// n candidates: seeded random 2-contact sets (positions on a 5 cm sphere, inward normals, μ = 0.5): cheap to
/// score (rank-deficient, so Q_S stops early), so that the test measures the streaming, not the measure.
std::string WriteCandidates(std::size_t n, const std::string& path) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  std::ofstream out(path);
  for (std::size_t i = 0; i < n; ++i) {
    json contacts = json::array();
    for (int k = 0; k < 2; ++k) {
      double v[3] = {g(rng), g(rng), g(rng)};
      const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) + 1e-12;
      contacts.push_back({{"position", {0.05 * v[0] / norm, 0.05 * v[1] / norm, 0.05 * v[2] / norm}},
                          {"normal", {-v[0] / norm, -v[1] / norm, -v[2] / norm}},
                          {"friction", 0.5}});
    }
    out << json({{"id", i}, {"contacts", contacts}, {"cone", {{"model", "linear"}, {"edges", 4}}}}).dump() << "\n";
  }
  return path;
}

ChildRun RankStream(std::size_t n) {
  const std::string dir = test_support::ScratchDir();
  const std::string in = WriteCandidates(n, dir + "scale_" + std::to_string(n) + ".jsonl");
  const std::string prefix = dir + "scale_out_" + std::to_string(n);
  const ChildRun r = RunMeasured({"rank", in, "--measures", "Q_S", "--sort-by", "Q_S", "--threads", "2", "--quiet",
                                  "--stream", prefix},
                                 prefix + ".log");
  std::ifstream records(prefix + ".jsonl");
  std::size_t lines = 0;
  for (std::string l; std::getline(records, l);) ++lines;
  EXPECT_EQ(lines, n + 1) << "header + one record per candidate";
  return r;
}

TEST(RankScale, PeakMemoryDoesNotGrowWithTheNumberOfCandidates) {
  const ChildRun small = RankStream(1000);
  ASSERT_EQ(small.exit_code, 0);
  const ChildRun large = RankStream(100000);
  ASSERT_EQ(large.exit_code, 0);
  RecordProperty("peak_rss_kib_1e3", std::to_string(small.max_rss_kib));
  RecordProperty("peak_rss_kib_1e5", std::to_string(large.max_rss_kib));
  std::cout << "peak RSS: 10^3 candidates " << small.max_rss_kib << " KiB, 10^5 candidates " << large.max_rss_kib
            << " KiB\n";
  EXPECT_GT(small.max_rss_kib, 0);
  EXPECT_LE(large.max_rss_kib - small.max_rss_kib, kMaxGrowthKiB);
  EXPECT_LE(large.max_rss_kib, kMaxPeakKiB);
}

}  // namespace
}  // namespace graspq::testing
