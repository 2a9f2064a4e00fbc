// Seeds and portable random numbers (conventions #7): every generator is seeded from (campaign
// seed, run index) or a named stream of it, and draws through fully specified algorithms, so
// results are the same on every platform and standard library.
#pragma once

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

// Uniform double in [0, 1) from 53 random bits (platform independent, unlike
// std::uniform_real_distribution).
template <class Rng>
double Uniform01(Rng* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

}  // namespace isim
