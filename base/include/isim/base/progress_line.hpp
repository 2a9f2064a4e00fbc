// Progress of a long command (a batch, a dataset) on stderr.
#pragma once

#include <chrono>
#include <cstddef>

namespace isim {

// A bar with the rate and ETA rewritten in place on a terminal, about ten plain lines otherwise
// (logs, CI).
class ProgressLine {
 public:
  ProgressLine(bool on, int total, std::size_t todo);
  void Done(std::size_t k);  // the k-th (0-based) of the runs to do is written

 private:
  bool on_;
  int total_;
  std::size_t todo_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace isim
