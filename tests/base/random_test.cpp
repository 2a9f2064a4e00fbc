// The portable distributions of base/random.hpp: golden values from an independent
// implementation (tests/base/random_golden.py, Python integers and floats), moments, ranges.
#include "isim/base/random.hpp"

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace isim {
namespace {

TEST(Random, EngineIsTheStandardsMt19937_64) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64.
  std::mt19937_64 r;
  r.discard(9999);
  EXPECT_EQ(r(), 9981545732273789042ULL);
}

TEST(Random, Uniform01GoldenValues) {
  std::mt19937_64 r(42);
  for (double want : {0x1.82a3befaddcbcp-1, 0x1.472f1f73724a0p-1, 0x1.81192cfe1cbcfp-1, 0x1.171621fc50d68p-3})
    EXPECT_EQ(Uniform01(&r), want);
}

TEST(Random, UniformRealGoldenValues) {
  std::mt19937_64 r(42);
  for (double want : {0x1.05477df5bb978p+2, 0x1.1cbc7dcdc9280p+1, 0x1.023259fc3979ep+2})
    EXPECT_EQ(UniformReal(&r, -8.0, 8.0), want);
}

TEST(Random, UniformIndexGoldenValues) {
  std::mt19937_64 r(42);
  for (std::uint64_t want : {6, 3, 5, 4, 6, 6, 4, 0, 4, 3, 1, 0}) EXPECT_EQ(UniformIndex(&r, 7), want);
}

TEST(Random, Normal01GoldenValues) {
  std::mt19937_64 r(42);
  for (double want : {0x1.4b37d0b4daa8fp+0, 0x1.978762f4a05dcp-2, 0x1.1e599fb914974p+0, -0x1.7e03e64e8ab37p+0,
                      -0x1.3c385727c9302p-2, 0x1.69d267030b341p+0})
    EXPECT_EQ(Normal01(&r), want);
}

TEST(Random, NormalMoments) {
  // Mean and standard deviation of 2e5 draws within 5 standard errors of (3, 2).
  std::mt19937_64 r(2026);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = Normal(&r, 3.0, 2.0);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 3.0, 5 * 2.0 / std::sqrt(n));
  EXPECT_NEAR(sd, 2.0, 5 * 2.0 / std::sqrt(2.0 * n));
}

TEST(Random, UniformIndexIsUnbiasedAndInRange) {
  // Counts of 7 values in 7e4 draws: a chi-square with 6 degrees of freedom below 22.5 (p = 0.001).
  std::mt19937_64 r(7);
  std::vector<int> count(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t k = UniformIndex(&r, 7);
    ASSERT_LT(k, 7u);
    ++count[k];
  }
  double chi2 = 0;
  for (int c : count) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 22.5);
  EXPECT_EQ(UniformIndex(&r, 1), 0u);
  // n = 2^63 + 1: 2^64 mod n = 2^63 - 1, the rejection threshold is large and still terminates.
  const std::uint64_t big = (std::uint64_t{1} << 63) + 1;
  for (int i = 0; i < 100; ++i) EXPECT_LT(UniformIndex(&r, big), big);
}

TEST(Random, UniformRealStaysInRange) {
  SplitMix64 r(1);
  for (int i = 0; i < 10000; ++i) {
    const double x = UniformReal(&r, -0.5, 0.25);
    ASSERT_GE(x, -0.5);
    ASSERT_LE(x, 0.25);
  }
}

}  // namespace
}  // namespace isim
