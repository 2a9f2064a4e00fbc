#include "isim/render/scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "isim/base/errors.hpp"
#include "isim/base/random.hpp"

namespace isim::render {

std::vector<DistractorConfig> DefaultDistractors() {
  std::vector<DistractorConfig> d;
  auto add = [&d](const std::string& kind, double n, double e, double h, double r,
                  const Eigen::Vector3d& rgb) {
    DistractorConfig c;
    c.kind = kind;
    c.base_W_m = {n, e, 0.0};
    c.height_m = h;
    c.radius_m = r;
    c.rgb = rgb;
    d.push_back(c);
  };
  add("tree", 58.0, -16.0, 10.0, 0.25, {0.16, 0.36, 0.12});
  d.back().canopy_radius_m = 3.0;
  add("tree", 75.0, 22.0, 12.0, 0.3, {0.20, 0.40, 0.15});
  d.back().canopy_radius_m = 3.5;
  add("pole", 45.0, 11.0, 9.0, 0.15, {0.62, 0.62, 0.64});          // grey
  add("pole", 64.0, -3.0, 11.0, 0.18, {0.20, 0.32, 0.78});         // blue
  add("pole", 42.0, -11.0, 12.0, 0.22, {0.55, 0.27, 0.17});        // reddish-brown, hue ~16 deg
  add("sphere", 90.0, 6.0, 4.0, 0.8, {0.25, 0.35, 0.85});          // blue ball
  return d;
}

std::vector<Eigen::Vector3d> WirePoints(const DistractorConfig& w) {
  const Eigen::Vector3d up(0, 0, -w.height_m);
  const Eigen::Vector3d a = w.base_W_m + up, b = w.end_W_m + up;
  std::vector<Eigen::Vector3d> p(kWireSegments + 1);
  for (int k = 0; k <= kWireSegments; ++k) {
    const double t = static_cast<double>(k) / kWireSegments;
    p[k] = (1.0 - t) * a + t * b + Eigen::Vector3d(0, 0, 4.0 * w.sag_m * t * (1.0 - t));
  }
  return p;
}

bool TetherOf(const SceneConfig& scene, const SceneState& state, TetherSpan* span) {
  const TetherConfig& t = scene.balloon.tether;
  if (!t.enabled || !state.target_present || !(state.target_radius_m > 0.0)) return false;
  const double top = state.p_WT_W.z() + state.target_radius_m, bottom = scene.ground.ground_down_m;
  if (!(bottom > top)) return false;
  span->ne_m = state.p_WT_W.head<2>();
  span->top_m = top;
  span->bottom_m = bottom;
  span->radius_m = t.radius_m;
  return true;
}

std::vector<SceneMarker> BirdMarkers(const SceneConfig& scene, double t_s) {
  const BirdsConfig& b = scene.birds;
  std::vector<SceneMarker> out;
  out.reserve(2 * static_cast<std::size_t>(b.count));
  for (int i = 0; i < b.count; ++i) {
    // Bird i's own stream: its circle does not depend on the count.
    SplitMix64 rng(DeriveSeed(static_cast<std::uint64_t>(b.seed), 0x62697264ULL + static_cast<std::uint64_t>(i)));
    const double cn = UniformReal(&rng, b.north_m[0], b.north_m[1]);
    const double ce = UniformReal(&rng, b.east_m[0], b.east_m[1]);
    const double h = UniformReal(&rng, b.height_m[0], b.height_m[1]);
    const double r = UniformReal(&rng, 5.0, 30.0), v = UniformReal(&rng, 8.0, 15.0);
    const double phase = UniformReal(&rng, 0.0, 2.0 * M_PI), way = Uniform01(&rng) < 0.5 ? -1.0 : 1.0;
    const double a = phase + way * v / r * t_s;
    const Eigen::Vector3d c(cn + r * std::cos(a), ce + r * std::sin(a), scene.ground.ground_down_m - h);
    SceneMarker body, wings;
    body.centre_W_m = wings.centre_W_m = c;
    body.half_size_m = Eigen::Vector3d(0.12, 0.12, 0.07);
    wings.half_size_m = Eigen::Vector3d(0.5 * b.span_m, 0.5 * b.span_m, 0.02);
    body.rgb = wings.rgb = b.rgb;
    out.push_back(body);
    out.push_back(wings);
  }
  return out;
}

SceneConfig DrawnScene(const SceneConfig& scene) {
  SceneConfig s = scene;
  if (s.quality == "medium") {
    s.msaa_samples = std::min(s.msaa_samples, 2);
    s.shadows.map_px = std::min(s.shadows.map_px, 1024);
  } else if (s.quality == "low") {
    s.msaa_samples = 1;
    s.shadows.enabled = false;
    s.sky.cloud_cover = 0.0;
  }
  s.quality = "high";
  return s;
}

void ValidateSceneConfig(const SceneConfig& s) {
  if (s.quality != "high" && s.quality != "medium" && s.quality != "low")
    throw FieldError("scene.quality", "expected high, medium or low, got '" + s.quality + "'");
  if (!(s.sky.fog_end_m > s.sky.fog_start_m))
    throw FieldError("scene.sky.fog_end_m", "must be greater than fog_start_m");
  if (s.ground.pattern != "field" && s.ground.pattern != "plain" && s.ground.pattern != "terrain")
    throw FieldError("scene.ground.pattern",
                     "expected field, plain or terrain, got '" + s.ground.pattern + "'");
  if (s.sky.model != "gradient" && s.sky.model != "daylight")
    throw FieldError("scene.sky.model", "expected gradient or daylight, got '" + s.sky.model + "'");
  if (s.sky.cloud_cover > 0.0 && s.sky.model != "daylight")
    throw FieldError("scene.sky.cloud_cover", "clouds need sky.model daylight");
  const int m = s.msaa_samples;
  if (m != 1 && m != 2 && m != 4 && m != 8)
    throw FieldError("scene.msaa_samples", "expected 1, 2, 4 or 8, got " + std::to_string(m));
  auto check_range = [](const std::vector<double>& r, const std::string& key) {
    if (r.size() != 2) throw FieldError(key, "expected [lo, hi], got " + std::to_string(r.size()) + " values");
    if (!(r[0] <= r[1])) throw FieldError(key, "lo must not exceed hi");
  };
  check_range(s.birds.north_m, "scene.birds.north_m");
  check_range(s.birds.east_m, "scene.birds.east_m");
  check_range(s.birds.height_m, "scene.birds.height_m");
  for (std::size_t i = 0; i < s.distractors.size(); ++i) {
    const DistractorConfig& d = s.distractors[i];
    const std::string key = "scene.distractors[" + std::to_string(i) + "]";
    if (d.kind != "pole" && d.kind != "tree" && d.kind != "sphere" && d.kind != "box" && d.kind != "wire")
      throw FieldError(key + ".kind", "expected pole, tree, sphere, box or wire, got '" + d.kind + "'");
    if (d.kind == "wire") {
      if (!d.end_W_m.allFinite()) throw FieldError(key + ".end_W_m", "must be finite");
      if (!((d.end_W_m - d.base_W_m).norm() >= 0.1))
        throw FieldError(key + ".end_W_m", "a wire needs its ends at least 0.1 m apart");
      // Over level ground the middle, the lowest point, then stays above the ground.
      if (!(d.sag_m < d.height_m))
        throw FieldError(key + ".sag_m", "a wire needs sag_m < height_m (it would touch the ground)");
    }
    if (!(d.height_m > 0.0) || !(d.radius_m > 0.0) || !(d.canopy_radius_m > 0.0))
      throw FieldError(key, "height_m, radius_m and canopy_radius_m must be > 0");
    if (d.kind == "sphere" && !(d.height_m >= 2.0 * d.radius_m))
      throw FieldError(key + ".height_m", "a sphere needs height_m >= 2 radius_m");
    if (d.kind == "box" && !(d.size_m.minCoeff() > 0.0))
      throw FieldError(key + ".size_m", "a box needs every extent > 0");  // scenes built in code
    if (d.kind == "box" && !(d.height_m >= d.size_m.z()))
      throw FieldError(key + ".height_m", "a box needs height_m >= size_m[2] (its top above its bottom)");
    if (!d.base_W_m.allFinite()) throw FieldError(key + ".base_W_m", "must be finite");
  }
}

}  // namespace isim::render
