// core/hashing.hpp: the values are part of the tool's outputs, so they are pinned here.
#include "core/hashing.hpp"

#include <gtest/gtest.h>

namespace preylab::core {
namespace {

TEST(Hashing, Fnv1aMatchesThePublishedTestVectors) {
  EXPECT_EQ(fnv1a_64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(fnv1a_64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(fnv1a_64("foobar"), 0x85944171f73967e8ULL);
  EXPECT_EQ(fnv1a_64_hex("foobar"), "85944171f73967e8");
  EXPECT_EQ(fnv1a_64_hex(""), "cbf29ce484222325");
}

TEST(Hashing, SplitMix64IsThePublishedGenerator) {
  // First outputs of SplitMix64 seeded with 0 (Vigna's reference implementation).
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(splitmix64(state), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(mix64(0), 0u);
}

TEST(Hashing, TheTwoSeedDerivationsKeepTheirValues) {
  // Fixed: analyze's, validate's and plan's seeds and the checks' bootstrap seeds rest on them.
  EXPECT_EQ(derive_seed(1, "forecast"), 10603151871228298278ULL);
  EXPECT_EQ(derive_seed(20050101, "rank|efficiency"), 11583560223576224198ULL);
  EXPECT_EQ(derive_check_seed(1, "sim-real|x"), 14069352932809651316ULL);
  EXPECT_NE(derive_seed(1, "a"), derive_check_seed(1, "a"));
  EXPECT_NE(derive_seed(1, "a"), derive_seed(2, "a"));
  EXPECT_NE(derive_seed(1, "a"), derive_seed(1, "b"));
}

}  // namespace
}  // namespace preylab::core
