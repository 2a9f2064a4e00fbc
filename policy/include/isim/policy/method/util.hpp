// Small helpers of the method library: seed derivation, a tiny seeded generator, atomic writes.
#pragma once

#include <cstdint>
#include <string>

namespace isim::policy::method {

// A seed for stream `stream` of campaign/run seed `seed` (SplitMix64 mixing; conventions #7).
std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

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

// Uniform double in [0, 1) from 53 random bits (platform independent, unlike
// std::uniform_real_distribution).
template <class Rng>
double Uniform01(Rng* rng) {
  return static_cast<double>((*rng)() >> 11) * 0x1.0p-53;
}

// Writes `content` to `path` through a temporary file in the same folder and a rename, so a
// reader never sees a partial file. Throws std::runtime_error on I/O failure.
void WriteFileAtomic(const std::string& path, const std::string& content);

// Shortest text for a double that reads back to exactly the same value (std::to_chars).
std::string FormatDouble(double v);

}  // namespace isim::policy::method
