#include "isim/base/random.hpp"

namespace isim {

std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream) {
  SplitMix64 a(seed ^ 0x6a09e667f3bcc908ULL);
  std::uint64_t s = a();
  SplitMix64 b(s + 0x9e3779b97f4a7c15ULL * (stream + 1));
  return b();
}

SplitMix64::result_type SplitMix64::operator()() {
  std::uint64_t z = (s_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace isim
