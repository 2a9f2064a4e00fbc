// Progress of a long command (a batch, a dataset) on stderr.
#pragma once

#include <chrono>
#include <cstddef>
#include <string>

namespace isim {

// A bar with the rate and ETA rewritten in place on a terminal, about ten plain lines otherwise
// (logs, CI): "<what>: N/M <unit>, R <unit>/s, ETA E s" (e.g. "batch: 3/8 runs, ...",
// "dataset: 16/20 frames, ...").
class ProgressLine {
 public:
  // `total` items, of which `todo` are done by this command (a resumed batch does fewer).
  ProgressLine(bool on, std::string what, std::string unit, int total, std::size_t todo);
  void Done(std::size_t k);  // the k-th (0-based) of the items to do is done

 private:
  bool on_;
  std::string what_, unit_;
  int total_;
  std::size_t todo_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace isim
