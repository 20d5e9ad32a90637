// experiments/shard.h: parsing I/N and the partition of indices.
#include "graspq/experiments/shard.h"

#include <gtest/gtest.h>

#include "graspq/common/error.h"

namespace graspq::experiments {
namespace {

TEST(Shard, ParsesAndPartitionsEveryIndexExactlyOnce) {
  const ShardSpec s = ParseShard("2/5");
  EXPECT_EQ(s.index, 2u);
  EXPECT_EQ(s.count, 5u);
  EXPECT_EQ(s.ToString(), "2/5");
  for (std::size_t i = 0; i < 100; ++i) {
    int owners = 0;
    for (std::size_t k = 0; k < 5; ++k) owners += ParseShard(std::to_string(k) + "/5").Contains(i);
    EXPECT_EQ(owners, 1) << i;
  }
  EXPECT_TRUE(ParseShard("0/1").Contains(12345));
  for (const char* bad : {"5/5", "1/0", "a/3", "1", "-1/3", "1/3/4", "", "/"}) {
    try {
      ParseShard(bad);
      ADD_FAILURE() << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--shard"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace graspq::experiments
