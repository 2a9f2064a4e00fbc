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

#include <cmath>
#include <limits>
#include <string>

namespace isim {

// Allowed numeric range of a field; checked by readers, ignored by writers. Every field is finite
// unless its Bounds allow infinity (none of the shipped config fields do): `.inf` where a
// positive number is expected is an input error, not a value that breaks a loop later.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false;  // true: value must be > lo (not >=)
  bool hi_open = false;  // true: value must be < hi
  bool allow_nan = false; // true: NaN (YAML .nan) is accepted, e.g. as "not set"
  bool allow_inf = false; // true: +-infinity is accepted when within [lo, hi]

  static Bounds Any() { return {}; }
  static Bounds Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Bounds NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false, false}; }
  static Bounds Closed(double lo, double hi) { return {lo, hi, false, false}; }
  static Bounds Open(double lo, double hi) { return {lo, hi, true, true}; }
  // The physical bounds of lengths: a position's coordinates lie within kMaxWorldExtent_m of the
  // origin (a scene is a few km across), a size (the radius or height of a target, an obstacle,
  // the vehicle) is positive and at most kMaxObjectSize_m, a distance at most the world's extent.
  static constexpr double kMaxWorldExtent_m = 1e5;
  static constexpr double kMaxObjectSize_m = 100.0;
  static Bounds Position() { return Closed(-kMaxWorldExtent_m, kMaxWorldExtent_m); }
  static Bounds Size() { return {0.0, kMaxObjectSize_m, true, false}; }
  static Bounds Distance() { return {0.0, kMaxWorldExtent_m, true, false}; }
  // Any finite or infinite value, or NaN meaning "not set".
  static Bounds AnyOrNaN() {
    Bounds b;
    b.allow_nan = true;
    return b;
  }

  bool Contains(double v) const { return Violation(v).empty(); }

  // Why `v` is not allowed ("" when it is), e.g. "must be finite, got .inf" or "value 3 is out
  // of range (0, 1]"; `text` is the value as the user wrote it (empty: formatted from v).
  std::string Violation(double v, const std::string& text = "") const;
  // The range as a message shows it, e.g. "(0, inf)" or "[0.05, 0.9]".
  std::string Describe() const;
};

}  // namespace isim
