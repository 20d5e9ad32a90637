#include "graspq/experiments/csv.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::experiments {
namespace {

TEST(CsvTest, FieldsAreQuotedOnlyWhenNeeded) {
  EXPECT_EQ(CsvField("plain"), "plain");
  EXPECT_EQ(CsvField("a,b"), "\"a,b\"");
  EXPECT_EQ(CsvField("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(CsvLine({"a", "b,c", ""}), "a,\"b,c\",\n");
}

TEST(CsvTest, NumbersRoundTrip) {
  const double v = 0.1 + 0.2;
  EXPECT_EQ(std::stod(CsvNumber(v)), v);
  EXPECT_EQ(CsvNumber(std::nan("")), "nan");
  EXPECT_EQ(CsvNumber(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(CsvNumber(3), "3");
}

TEST(CsvTest, ParseInvertsWrite) {
  const std::vector<std::vector<std::string>> rows = {{"x", "y,z", "q\"uote"}, {"", "multi\nline", "3"}};
  std::string text;
  for (const auto& r : rows) text += CsvLine(r);
  EXPECT_EQ(ParseCsv(text), rows);
  EXPECT_EQ(ParseCsv("a,b\r\n\r\nc,d"), (std::vector<std::vector<std::string>>{{"a", "b"}, {"c", "d"}}));
  EXPECT_EQ(ParseCsv("a,\n"), (std::vector<std::vector<std::string>>{{"a", ""}}));
}

TEST(CsvTest, UnclosedQuoteThrowsNamingTheLine) {
  try {
    ParseCsv("a,b\nc,\"d\n", "runs.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "runs.csv: line 2: quoted field is not closed");
  }
}

}  // namespace
}  // namespace graspq::experiments
