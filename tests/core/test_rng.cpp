#include <gtest/gtest.h>

#include <set>

#include "gtamp/core/rng.hpp"

namespace gtamp {
namespace {

TEST(MixSeed, IsDeterministic) {
  EXPECT_EQ(mix_seed(1, 2), mix_seed(1, 2));
  EXPECT_EQ(mix_seed(123456789, 0), mix_seed(123456789, 0));
}

TEST(MixSeed, DistinctOverAGridOfSeedsAndSalts) {
  std::set<std::uint64_t> seen;
  int n = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed)
    for (std::uint64_t salt = 0; salt < 200; ++salt, ++n) seen.insert(mix_seed(seed, salt));
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(n));
}

TEST(MixSeed, DistinctFromTheInputsAndOrderMatters) {
  for (std::uint64_t s = 1; s < 100; ++s) {
    EXPECT_NE(mix_seed(s, 0), s);
    EXPECT_NE(mix_seed(s, s), s);
    EXPECT_NE(mix_seed(s, s + 1), mix_seed(s + 1, s));
  }
}

TEST(MixSeed, LargeSeedsStayDistinct) {
  std::set<std::uint64_t> seen;
  const std::uint64_t big = 0xffffffffffffff00ULL;
  for (std::uint64_t i = 0; i < 256; ++i) seen.insert(mix_seed(big + i, 3));
  for (std::uint64_t i = 0; i < 256; ++i) seen.insert(mix_seed(5, big + i));
  EXPECT_EQ(seen.size(), 512u);
}

TEST(MixSeed, BitsAreWellMixed) {
  // Neighbouring salts should differ in roughly half of the 64 bits.
  double total = 0;
  for (std::uint64_t salt = 0; salt < 1000; ++salt)
    total += __builtin_popcountll(mix_seed(42, salt) ^ mix_seed(42, salt + 1));
  const double mean = total / 1000;
  EXPECT_GT(mean, 24.0);
  EXPECT_LT(mean, 40.0);
}

TEST(Rng, SameSeedSameStreamAndBounds) {
  Rng a(9), b(9), c(10);
  bool any_diff = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.uniform(-2.0, 3.0);
    EXPECT_EQ(x, b.uniform(-2.0, 3.0));
    EXPECT_GE(x, -2.0);
    EXPECT_LT(x, 3.0);
    any_diff = any_diff || x != c.uniform(-2.0, 3.0);
    const std::size_t k = a.index(7);
    EXPECT_EQ(k, b.index(7));
    c.index(7);
    EXPECT_LT(k, 7u);
  }
  EXPECT_TRUE(any_diff);
}

}  // namespace
}  // namespace gtamp
