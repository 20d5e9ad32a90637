// experiments/external_sort.h: equals an in-memory sort, with runs on disk and multi-pass merges, and
// removes its temporary files.
#include "graspq/experiments/external_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>

#include "graspq/experiments/top_k.h"
#include "scratch_dir.h"

namespace graspq::experiments {
namespace {

/// Lines "score index payload" with the score parsed back by the key function.
std::vector<std::string> MakeLines(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> v(0, 20);
  std::vector<std::string> lines;
  for (std::size_t i = 0; i < n; ++i) {
    const int s = v(rng);
    lines.push_back((s == 0 ? std::string("nan") : std::to_string(0.1 * s)) + " " + std::to_string(i) + " \tpayload\t" +
                    std::to_string(i * 31 % 7));
  }
  std::shuffle(lines.begin(), lines.end(), rng);  // input order is not index order
  return lines;
}

std::pair<double, std::size_t> Key(const std::string& line) {
  const std::size_t sp = line.find(' ');
  const double s = line.compare(0, 3, "nan") == 0 ? std::nan("") : std::stod(line.substr(0, sp));
  return {s, std::stoul(line.substr(sp + 1))};
}

std::vector<std::string> Reference(std::vector<std::string> lines) {
  std::sort(lines.begin(), lines.end(), [](const std::string& a, const std::string& b) {
    const auto ka = Key(a), kb = Key(b);
    return RanksBefore(ka.first, ka.second, kb.first, kb.second);
  });
  return lines;
}

TEST(ExternalSort, EqualsAnInMemorySortInEveryRegime) {
  const std::string dir = test_support::ScratchDir() + "extsort";
  std::filesystem::create_directories(dir);
  const std::vector<std::string> lines = MakeLines(1000, 3);
  const std::vector<std::string> want = Reference(lines);
  struct Case {
    std::size_t chunk, fan_in, runs, passes;
  };
  for (const Case& c : {Case{5000, 64, 0, 0}, Case{100, 64, 10, 1}, Case{7, 3, 143, 5}, Case{1, 2, 1000, 10}}) {
    std::size_t i = 0;
    std::vector<std::string> got;
    ExternalSortOptions o;
    o.max_lines_in_memory = c.chunk;
    o.fan_in = c.fan_in;
    o.temp_dir = dir;
    const ExternalSortStats st = ExternalSortLines(
        [&](std::string* l) {
          if (i == lines.size()) return false;
          *l = lines[i++];
          return true;
        },
        Key, [&](const std::string& l) { got.push_back(l); }, o);
    EXPECT_EQ(got, want) << "chunk " << c.chunk;
    EXPECT_EQ(st.lines, lines.size());
    EXPECT_EQ(st.runs, c.runs) << "chunk " << c.chunk;
    EXPECT_EQ(st.merge_passes, c.passes) << "chunk " << c.chunk;
    EXPECT_TRUE(std::filesystem::is_empty(dir)) << "temporary files left behind";
  }
}

TEST(ExternalSort, RemovesTemporaryFilesWhenTheConsumerThrows) {
  const std::string dir = test_support::ScratchDir() + "extsort_throw";
  std::filesystem::create_directories(dir);
  const std::vector<std::string> lines = MakeLines(100, 5);
  std::size_t i = 0;
  ExternalSortOptions o;
  o.max_lines_in_memory = 10;
  o.temp_dir = dir;
  EXPECT_THROW(ExternalSortLines(
                   [&](std::string* l) {
                     if (i == lines.size()) return false;
                     *l = lines[i++];
                     return true;
                   },
                   Key, [](const std::string&) { throw std::runtime_error("consumer"); }, o),
               std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  o.fan_in = 1;
  EXPECT_THROW(o.Validate(), InputError);
  o.fan_in = 2;
  o.temp_dir = dir + "/missing";
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace graspq::experiments
