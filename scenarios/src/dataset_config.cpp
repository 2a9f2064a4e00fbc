#include "isim/scenarios/dataset_config.hpp"

#include <string>

#include "isim/base/errors.hpp"

namespace isim::scenarios {

namespace {

template <class T>
void CheckRange(const std::vector<T>& r, const char* name) {
  const std::string key = std::string("dataset.") + name;
  if (r.size() != 2) throw FieldError(key, "expected [lo, hi], got " + std::to_string(r.size()) + " values");
  if (!(r[0] <= r[1])) throw FieldError(key, "lo must not exceed hi");
}

}  // namespace

void ValidateDatasetConfig(const DatasetConfig& d) {
  CheckRange(d.distance_m, "distance_m");
  CheckRange(d.speed_mps, "speed_mps");
  CheckRange(d.distractors, "distractors");
  CheckRange(d.radius_m, "radius_m");
  CheckRange(d.balloon_value, "balloon_value");
  CheckRange(d.sun_elevation_deg, "sun_elevation_deg");
  CheckRange(d.ambient, "ambient");
  CheckRange(d.exposure_gain, "exposure_gain");
  CheckRange(d.read_noise_e, "read_noise_e");
  CheckRange(d.turbidity, "turbidity");
  CheckRange(d.cloud_cover, "cloud_cover");
  CheckRange(d.haze_per_m, "haze_per_m");
  CheckRange(d.birds, "birds");
  const int m = d.msaa_samples;
  if (m != 1 && m != 2 && m != 4 && m != 8)
    throw FieldError("dataset.msaa_samples", "expected 1, 2, 4 or 8, got " + std::to_string(m));
}

}  // namespace isim::scenarios
