// Serialization vocabulary for config structs (Drake-style, conventions #6).
//
// A config struct exposes
//     template <class Archive> void Serialize(Archive* a) {
//       a->Visit("mass_kg", &mass_kg, Bounds::Positive());
//       a->Visit("drag", &drag);            // nested struct with its own Serialize
//     }
// sim/ never sees YAML: the archives that read and write files live in scenarios/. Readers
// reject unknown keys and check Bounds, naming the file, line and key; writers emit every field
// so a resolved config holds all defaults.
#pragma once

#include <limits>

namespace isim {

// Allowed numeric range of a field; checked by readers, ignored by writers.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // true: value must be > lo (not >=)
  bool hi_open = false;  // true: value must be < hi
  bool allow_nan = false; // true: NaN (YAML .nan) is accepted, e.g. as "not set"

  static Bounds Any() { return {}; }
  static Bounds Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Bounds NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Bounds Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Bounds Open(double lo, double hi) { return {lo, hi, true, true}; }
  // Any finite or infinite value, or NaN meaning "not set".
  static Bounds AnyOrNaN() {
    Bounds b;
    b.allow_nan = true;
    return b;
  }

  bool Contains(double v) const {
    if (!(v == v)) return allow_nan;  // NaN only where it means "not set"
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
};

}  // namespace isim
