// Seeds and portable random numbers (conventions #7): every generator is seeded from (campaign
// seed, run index) or a named stream of it, and draws through fully specified algorithms, so
// results are the same on every platform and standard library.
#pragma once

#include <cmath>
#include <cstdint>

namespace isim {

// SplitMix64: tiny, fast, fully specified (same numbers on every platform).
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64(std::uint64_t seed) : s_(seed) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()();

 private:
  std::uint64_t s_;
};

// The first output of SplitMix64 seeded with x: a 64-bit mixing (hash) function.
inline std::uint64_t SplitMix64Mix(std::uint64_t x) { return SplitMix64(x)(); }

// A seed for stream `stream` of campaign/run seed `seed` (SplitMix64 mixing).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

// The distributions every campaign, sensor noise, wind and dropout draw from. The <random>
// engines (std::mt19937_64) are specified to the bit, but std::uniform_real_distribution,
// std::normal_distribution and std::uniform_int_distribution are not: each standard library has
// its own algorithm, so the same seed would give other runs with libc++ or MSVC. These are fully
// specified here; `Rng` is a 64-bit engine (mt19937_64, SplitMix64). Normal01 also calls std::log
// and std::sqrt: sqrt is exact by IEEE 754, log is as good as the platform's libm (glibc's is
// within one ulp; a last-bit difference there is the one way two platforms can still differ).

// Uniform double in [0, 1) from the top 53 bits of one draw.
template <class Rng>
double Uniform01(Rng* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

// Uniform double in [lo, hi): lo + (hi - lo) * Uniform01 (one draw; hi itself only by rounding).
template <class Rng>
double UniformReal(Rng* rng, double lo, double hi) {
  return lo + (hi - lo) * Uniform01(rng);
}

// Uniform integer in [0, n) for n >= 1, unbiased: draws below 2^64 mod n are rejected, then the
// draw is reduced mod n (one draw except with probability < n / 2^64).
template <class Rng>
std::uint64_t UniformIndex(Rng* rng, std::uint64_t n) {
  const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
  std::uint64_t x = (*rng)();
  while (x < threshold) x = (*rng)();
  return x % n;
}

// Standard normal deviate by Marsaglia's polar method: (u, v) uniform in the unit disc from two
// Uniform01 draws each (rejecting s = u^2 + v^2 outside (0, 1)), returning u sqrt(-2 ln s / s).
// The second deviate of the pair is not kept, so a draw depends on no hidden state.
template <class Rng>
double Normal01(Rng* rng) {
  double u = 0, v = 0, s = 0;
  do {
    u = 2.0 * Uniform01(rng) - 1.0;
    v = 2.0 * Uniform01(rng) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  return u * std::sqrt(-2.0 * std::log(s) / s);
}

// Normal deviate with mean `mean` and standard deviation `sd` (>= 0): mean + sd * Normal01.
template <class Rng>
double Normal(Rng* rng, double mean, double sd) {
  return mean + sd * Normal01(rng);
}

}  // namespace isim
