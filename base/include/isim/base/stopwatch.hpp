// Wall-clock seconds for progress lines and the timing fields of result files (never for
// anything that is simulated).
#pragma once

#include <chrono>

namespace isim {

inline double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace isim
