#include "isim/base/serialize.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "isim/base/format.hpp"

namespace isim {

namespace {
// The shortest plain decimal text that reads back to v: "0.1", "0.0005", "10", not ExactNumber's
// 0.10000000000000001 nor to_chars' 5e-04 and 1e+01 (which it gives for very large or small v).
std::string Shortest(double v) {
  const double a = std::abs(v);
  if (a >= 1e15 || (a > 0.0 && a < 1e-5)) return FormatDouble(v);
  const int int_digits = a >= 1.0 ? static_cast<int>(std::floor(std::log10(a))) + 1 : 1;
  char buf[40];
  for (int digits = int_digits; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}
}  // namespace

std::string Bounds::Describe() const {
  auto num = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    return Shortest(v);
  };
  return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
}

std::string Bounds::Violation(double v, const std::string& text) const {
  const std::string shown = !text.empty() ? text : std::isnan(v) ? ".nan" : std::isinf(v) ? (v > 0 ? ".inf" : "-.inf")
                                                                                      : Shortest(v);
  if (std::isnan(v)) return allow_nan ? "" : "must be a number, got " + shown;
  if (std::isinf(v) && !allow_inf) return "must be finite, got " + shown;
  if (lo_open ? !(v > lo) : !(v >= lo)) return "value " + shown + " is out of range " + Describe();
  if (hi_open ? !(v < hi) : !(v <= hi)) return "value " + shown + " is out of range " + Describe();
  return "";
}

}  // namespace isim
