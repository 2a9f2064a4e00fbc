#include "isim/base/progress_line.hpp"

#include "isim/base/stopwatch.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>

namespace isim {

ProgressLine::ProgressLine(bool on, std::string what, std::string unit, int total, std::size_t todo)
    : on_(on),
      what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      todo_(todo),
      tty_(isatty(STDERR_FILENO)) {}

void ProgressLine::Done(std::size_t k) {
  if (!on_ || !(tty_ || (k + 1) % std::max<std::size_t>(1, todo_ / 10) == 0 || k + 1 == todo_)) return;
  const double el = SecondsSince(t0_);
  const double rate = (k + 1) / std::max(el, 1e-9);
  const double eta = (todo_ - k - 1) / rate;
  const int done = total_ - static_cast<int>(todo_ - k - 1);
  char line[300];
  std::snprintf(line, sizeof line, "%s: %d/%d %s, %.1f %s/s, ETA %.0f s", what_.c_str(), done, total_, unit_.c_str(),
                rate, unit_.c_str(), eta);
  if (!tty_) {
    std::cerr << line << "\n" << std::flush;
    return;
  }
  constexpr int kWidth = 30;
  const int filled = total_ > 0 ? static_cast<int>(kWidth * static_cast<double>(done) / total_) : kWidth;
  const std::string bar = "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] ";
  std::cerr << "\r" << bar << line << "\x1b[K" << (k + 1 < todo_ ? "" : "\n") << std::flush;
}

}  // namespace isim
