#include "isim/base/serialize.hpp"

#include <cmath>

#include "isim/base/format.hpp"

namespace isim {

std::string Bounds::Describe() const {
  auto num = [](double v) {
    if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
    return ExactNumber(v);
  };
  return std::string(lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
}

std::string Bounds::Violation(double v, const std::string& text) const {
  const std::string shown = !text.empty() ? text : std::isnan(v) ? ".nan" : std::isinf(v) ? (v > 0 ? ".inf" : "-.inf")
                                                                                      : ExactNumber(v);
  if (std::isnan(v)) return allow_nan ? "" : "must be a number, got " + shown;
  if (std::isinf(v) && !allow_inf) return "must be finite, got " + shown;
  if (lo_open ? !(v > lo) : !(v >= lo)) return "value " + shown + " is out of range " + Describe();
  if (hi_open ? !(v < hi) : !(v <= hi)) return "value " + shown + " is out of range " + Describe();
  return "";
}

}  // namespace isim
