#include "core/base/seeded_random.h"

#include <cmath>
#include <cstdint>

#include "gtest/gtest.h"

namespace samp::base {
namespace {

TEST(SeededRandomTest, SplitMix64MatchesItsPublishedFirstOutputs) {
  // SplitMix64 seeded with 0: the first outputs of the reference
  // implementation (Vigna's splitmix64.c).
  SeededRandom random(0);
  EXPECT_EQ(random.NextBits(), 0xe220a8397b1dcdafull);
  EXPECT_EQ(random.NextBits(), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(random.NextBits(), 0x06c45d188009454full);
}

TEST(SeededRandomTest, SameSeedSameStreamDifferentSeedDifferentStream) {
  SeededRandom a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t bits = a.NextBits();
    EXPECT_EQ(bits, b.NextBits());
    EXPECT_NE(bits, c.NextBits());
  }
}

TEST(SeededRandomTest, UniformStaysInItsRange) {
  SeededRandom random(7);
  for (int i = 0; i < 10000; ++i) {
    const float u = random.Uniform(-2.0f, 3.0f);
    EXPECT_GE(u, -2.0f);
    EXPECT_LT(u, 3.0f);
    const int k = random.UniformInt(3, 5);
    EXPECT_GE(k, 3);
    EXPECT_LE(k, 5);
  }
}

TEST(SeededRandomTest, NormalHasUnitMomentsAndIsFinite) {
  SeededRandom random(11);
  constexpr int kDraws = 200000;
  double sum = 0, sum_sq = 0, sum_4 = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double x = random.Normal();
    ASSERT_TRUE(std::isfinite(x));
    sum += x;
    sum_sq += x * x;
    sum_4 += x * x * x * x;
  }
  const double mean = sum / kDraws;
  const double variance = sum_sq / kDraws - mean * mean;
  // Standard errors at 200k draws: mean 0.0022, variance 0.0032, 4th moment 0.055.
  EXPECT_NEAR(mean, 0.0, 0.01);
  EXPECT_NEAR(variance, 1.0, 0.015);
  EXPECT_NEAR(sum_4 / kDraws, 3.0, 0.25);
}

}  // namespace
}  // namespace samp::base
