// experiments/line_reader.h: line numbers, CRLF, an unterminated last line.
#include "graspq/experiments/line_reader.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"

#include <fstream>

#include "scratch_dir.h"

namespace graspq::experiments {
namespace {

TEST(LineReader, LineNumbersCrLfAndAnUnterminatedLastLine) {
  const std::string path = test_support::ScratchDir() + "lines.txt";
  std::ofstream(path, std::ios::binary) << "a\r\n\nbc\nlast";
  LineReader r(path);
  std::string l;
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "a");
  EXPECT_EQ(r.line_number(), 1u);
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "");
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "bc");
  EXPECT_FALSE(r.last_line_unterminated());
  ASSERT_TRUE(r.Next(&l));
  EXPECT_EQ(l, "last");
  EXPECT_EQ(r.line_number(), 4u);
  EXPECT_TRUE(r.last_line_unterminated());
  EXPECT_FALSE(r.Next(&l));
  EXPECT_THROW(LineReader(path + ".missing"), InputError);
}

}  // namespace
}  // namespace graspq::experiments
