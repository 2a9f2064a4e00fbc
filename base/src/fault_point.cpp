#include "isim/base/fault_point.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <iostream>
#include <string>

namespace isim::fault {

namespace {

struct Armament {
  std::string point;  // empty: nothing armed
  long at = 0;        // the hit that kills
  std::atomic<long> hits{0};
};

Armament& Arm() {
  static Armament* a = [] {
    auto* x = new Armament;  // never destroyed: points may be hit during exit
    const char* v = std::getenv("ISIM_FAULT");
    if (!v || !*v) return x;
    const std::string s(v);
    const std::size_t colon = s.rfind(':');
    char* end = nullptr;
    const long n = colon == std::string::npos ? 0 : std::strtol(s.c_str() + colon + 1, &end, 10);
    if (colon == std::string::npos || colon == 0 || n < 1 || !end || *end != '\0') {
      std::cerr << "interceptsim: warning: ignoring ISIM_FAULT='" << s << "' (expected <point>:<n>, n >= 1)\n";
      return x;
    }
    x->point = s.substr(0, colon);
    x->at = n;
    return x;
  }();
  return *a;
}

}  // namespace

bool Armed(const char* point) {
  const Armament& a = Arm();
  return !a.point.empty() && a.point == point;
}

void Hit(const char* point) {
  Armament& a = Arm();
  if (a.point.empty() || a.point != point) return;
  if (a.hits.fetch_add(1) + 1 == a.at) {
    ::kill(::getpid(), SIGKILL);
    for (;;) ::pause();  // SIGKILL is delivered before kill() returns to user space, or soon after
  }
}

}  // namespace isim::fault
