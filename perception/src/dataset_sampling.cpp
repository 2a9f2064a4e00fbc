// The draw of one dataset frame (dataset.hpp): camera placement and attitude, vehicle motion,
// the randomised scene.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "isim/base/errors.hpp"
#include "isim/base/random.hpp"
#include "isim/perception/dataset.hpp"

namespace isim::perception {

namespace {

using Rng = std::mt19937_64;
constexpr double kDeg = M_PI / 180.0;

double U(Rng* rng, const std::vector<double>& range) { return UniformReal(rng, range[0], range[1]); }

Eigen::Vector3d Clamp01(const Eigen::Vector3d& v) { return v.cwiseMax(0.0).cwiseMin(1.0); }

// HSV (hue in degrees, s and v in [0, 1]) to RGB in [0, 1].
Eigen::Vector3d HsvToRgb(double h_deg, double s, double v) {
  h_deg = std::fmod(std::fmod(h_deg, 360.0) + 360.0, 360.0);
  const double c = v * s, hp = h_deg / 60.0, x = c * (1.0 - std::abs(std::fmod(hp, 2.0) - 1.0));
  Eigen::Vector3d rgb;
  if (hp < 1) rgb = {c, x, 0};
  else if (hp < 2) rgb = {x, c, 0};
  else if (hp < 3) rgb = {0, c, x};
  else if (hp < 4) rgb = {0, x, c};
  else if (hp < 5) rgb = {x, 0, c};
  else rgb = {c, 0, x};
  return rgb + Eigen::Vector3d::Constant(v - c);
}

Eigen::Vector3d RgbToHsv(const Eigen::Vector3d& rgb) {
  const double mx = rgb.maxCoeff(), mn = rgb.minCoeff(), d = mx - mn;
  double h = 0.0;
  if (d > 1e-12) {
    if (mx == rgb.x()) h = 60.0 * std::fmod((rgb.y() - rgb.z()) / d, 6.0);
    else if (mx == rgb.y()) h = 60.0 * ((rgb.z() - rgb.x()) / d + 2.0);
    else h = 60.0 * ((rgb.x() - rgb.y()) / d + 4.0);
  }
  return {h, mx > 0 ? d / mx : 0.0, mx};
}

// A unit vector within `cone_rad` of `axis`, uniform over the spherical cap.
Eigen::Vector3d InCone(const Eigen::Vector3d& axis, double cone_rad, Rng* rng) {
  const double cos_t = 1.0 - Uniform01(rng) * (1.0 - std::cos(cone_rad));
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const double phi = UniformReal(rng, 0.0, 2.0 * M_PI);
  const Eigen::Vector3d any = std::abs(axis.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e1 = axis.cross(any).normalized(), e2 = axis.cross(e1);
  return (cos_t * axis + sin_t * (std::cos(phi) * e1 + std::sin(phi) * e2)).normalized();
}

// Camera rotation (camera → NED) whose optical axis is `forward`, image x to the right of it and
// y towards the ground (no roll).
Eigen::Matrix3d LevelCamera(const Eigen::Vector3d& forward) {
  const Eigen::Vector3d down(0, 0, 1);
  Eigen::Vector3d right = down.cross(forward);
  if (right.norm() < 1e-6) right = Eigen::Vector3d::UnitY();  // looking straight up or down
  right.normalize();
  Eigen::Matrix3d R;
  R.col(0) = right;
  R.col(1) = forward.cross(right);
  R.col(2) = forward;
  return R;
}

render::DistractorConfig RandomDistractor(Rng* rng, const Eigen::Vector3d& base_W, bool reddish) {
  render::DistractorConfig d;
  const double kind = Uniform01(rng);
  d.kind = kind < 0.5 ? "pole" : kind < 0.8 ? "tree" : "sphere";
  if (d.kind == "sphere") reddish = false;  // a red ball is a balloon, not a distractor
  d.base_W_m = base_W;
  if (d.kind == "pole") {
    d.height_m = UniformReal(rng, 3.0, 12.0);
    d.radius_m = UniformReal(rng, 0.08, 0.4);
  } else if (d.kind == "tree") {
    d.height_m = UniformReal(rng, 5.0, 14.0);
    d.radius_m = UniformReal(rng, 0.15, 0.4);
    d.canopy_radius_m = UniformReal(rng, 1.5, 4.0);
    d.trunk_rgb = HsvToRgb(UniformReal(rng, 20, 40), UniformReal(rng, 0.3, 0.6), UniformReal(rng, 0.2, 0.4));
  } else {
    d.radius_m = UniformReal(rng, 0.3, 1.5);
    d.height_m = 2.0 * d.radius_m + UniformReal(rng, 0.0, 3.0);
  }
  if (reddish) {
    const double hue = Uniform01(rng) < 0.5 ? UniformReal(rng, 10.0, 30.0) : UniformReal(rng, 330.0, 350.0);
    d.rgb = HsvToRgb(hue, UniformReal(rng, 0.4, 0.9), UniformReal(rng, 0.3, 0.8));
  } else if (d.kind == "tree") {
    d.rgb = HsvToRgb(UniformReal(rng, 80, 150), UniformReal(rng, 0.4, 0.8), UniformReal(rng, 0.2, 0.5));
  } else {
    d.rgb = HsvToRgb(UniformReal(rng, 40.0, 320.0), UniformReal(rng, 0.0, 0.8), UniformReal(rng, 0.2, 0.9));
  }
  return d;
}

// A red of the balloon's hue band (what an HSV threshold takes for it), or any other colour.
Eigen::Vector3d BoxColour(Rng* rng, bool red) {
  if (red) {
    const double hue = UniformReal(rng, -12.0, 12.0);
    return HsvToRgb(hue < 0.0 ? hue + 360.0 : hue, UniformReal(rng, 0.55, 0.9), UniformReal(rng, 0.35, 0.85));
  }
  return HsvToRgb(UniformReal(rng, 0.0, 360.0), UniformReal(rng, 0.0, 0.8), UniformReal(rng, 0.2, 0.95));
}

// A box distractor standing at `foot` (dataset.box_fraction): a house with a roof (red when
// `red`), a vehicle, or a sign board on a post turned to face along `sight`. Appends its parts.
void AppendRandomBox(Rng* rng, const Eigen::Vector3d& foot, bool red, const Eigen::Vector3d& sight,
                     std::vector<render::DistractorConfig>* out) {
  render::DistractorConfig d;
  d.kind = "box";
  d.base_W_m = foot;
  const double kind = Uniform01(rng);
  if (kind < 1.0 / 3.0) {  // house
    d.size_m = {UniformReal(rng, 6.0, 14.0), UniformReal(rng, 6.0, 14.0), UniformReal(rng, 2.5, 7.0)};
    d.height_m = d.size_m.z();
    d.rgb = HsvToRgb(UniformReal(rng, 20.0, 50.0), UniformReal(rng, 0.0, 0.25), UniformReal(rng, 0.55, 0.9));
    render::DistractorConfig roof = d;
    roof.size_m = {d.size_m.x() + 0.6, d.size_m.y() + 0.6, UniformReal(rng, 0.3, 0.8)};
    roof.height_m = d.size_m.z() + roof.size_m.z();
    roof.rgb = red ? BoxColour(rng, true)
                   : HsvToRgb(UniformReal(rng, 20.0, 40.0), UniformReal(rng, 0.1, 0.4), UniformReal(rng, 0.2, 0.5));
    out->push_back(d);
    out->push_back(roof);
  } else if (kind < 2.0 / 3.0) {  // vehicle
    d.size_m = {UniformReal(rng, 3.8, 5.0), UniformReal(rng, 1.6, 2.0), UniformReal(rng, 1.3, 1.9)};
    if (Uniform01(rng) < 0.5) std::swap(d.size_m.x(), d.size_m.y());
    d.height_m = d.size_m.z();
    d.rgb = BoxColour(rng, red);
    out->push_back(d);
  } else {  // sign board on a post
    const double thin = UniformReal(rng, 0.08, 0.2), wide = UniformReal(rng, 0.8, 3.0);
    const double tall = UniformReal(rng, 0.6, 2.0);
    d.size_m = std::abs(sight.x()) >= std::abs(sight.y()) ? Eigen::Vector3d(thin, wide, tall)
                                                          : Eigen::Vector3d(wide, thin, tall);
    d.height_m = tall + UniformReal(rng, 1.5, 4.5);
    d.rgb = BoxColour(rng, red);
    render::DistractorConfig post;
    post.kind = "pole";
    post.base_W_m = foot;
    post.radius_m = UniformReal(rng, 0.04, 0.1);
    post.height_m = d.height_m - tall;
    post.rgb = HsvToRgb(0.0, 0.0, UniformReal(rng, 0.3, 0.7));
    out->push_back(d);
    out->push_back(post);
  }
}

// A power line (dataset.wire_fraction) across the line of sight from p_C to p_T: two poles 30-80 m
// apart either side of a point 20-90 % of the way, the line turned 50-130 degrees from the sight,
// with 1-3 parallel wires 0.5-1.2 m apart below the poles' tops, each sagging 0.3-3 m. The wires
// may pass in front of the balloon: the labels ray-cast them.
void AppendPowerLine(Rng* rng, const Eigen::Vector3d& p_C, const Eigen::Vector3d& p_T, double ground,
                     std::vector<render::DistractorConfig>* out) {
  Eigen::Vector3d q = p_C + UniformReal(rng, 0.2, 0.9) * (p_T - p_C);
  q.z() = ground;
  Eigen::Vector2d sight = (p_T - p_C).head<2>();
  sight = sight.norm() > 1e-6 ? sight.normalized() : Eigen::Vector2d(1.0, 0.0);
  const double turn = UniformReal(rng, 50.0, 130.0) * M_PI / 180.0;
  const Eigen::Vector2d along = Eigen::Rotation2Dd(turn) * sight;
  const double half = 0.5 * UniformReal(rng, 30.0, 80.0), shift = UniformReal(rng, -0.4, 0.4) * half;
  const Eigen::Vector3d a = q + Eigen::Vector3d(along.x(), along.y(), 0.0) * (shift - half);
  const Eigen::Vector3d b = q + Eigen::Vector3d(along.x(), along.y(), 0.0) * (shift + half);
  const double top = UniformReal(rng, 6.0, 14.0);
  const Eigen::Vector3d grey = HsvToRgb(UniformReal(rng, 20.0, 40.0), UniformReal(rng, 0.0, 0.3), UniformReal(rng, 0.25, 0.6));
  for (const Eigen::Vector3d& foot : {a, b}) {
    render::DistractorConfig pole;
    pole.kind = "pole";
    pole.base_W_m = foot;
    pole.height_m = top;
    pole.radius_m = UniformReal(rng, 0.1, 0.2);
    pole.rgb = grey;
    out->push_back(pole);
  }
  const int wires = static_cast<int>(UniformIndex(rng, 3)) + 1;
  const double spacing = UniformReal(rng, 0.5, 1.2);
  const Eigen::Vector3d dark = HsvToRgb(0.0, 0.0, UniformReal(rng, 0.05, 0.35));
  for (int k = 0; k < wires; ++k) {
    render::DistractorConfig w;
    w.kind = "wire";
    w.base_W_m = a;
    w.end_W_m = b;
    w.height_m = top - 0.3 - k * spacing;
    w.sag_m = std::min(UniformReal(rng, 0.3, 3.0), 0.5 * w.height_m);
    w.radius_m = UniformReal(rng, 0.006, 0.02);
    w.rgb = dark;
    out->push_back(w);
  }
}

}  // namespace

DatasetFrameSpec SampleDatasetFrame(const scenarios::Scenario& base,
                                    const scenarios::CampaignSpec& campaign, std::uint64_t seed,
                                    int index, int frames) {
  if (!base.target.present) throw InputError(base.source_path + ": key 'target.present': a dataset needs a target");
  const scenarios::DatasetConfig& cfg = base.dataset;
  scenarios::CampaignSpec c = campaign;
  c.seed = seed;
  const scenarios::Scenario s = scenarios::ScenarioForRun(base, c, scenarios::PlanRun(c, index % c.total_runs()));
  Rng rng(DeriveSeed(seed, 0x6461746173ULL + static_cast<std::uint64_t>(index)));

  DatasetFrameSpec f;
  f.index = index;
  const int n_val = static_cast<int>(std::ceil(cfg.val_fraction * frames));
  f.val = index >= frames - n_val;
  f.scene = s.scene;
  f.effects = s.sensor.effects;
  const double ground = s.scene.ground.ground_down_m;

  // The line of sight: within the cone about the approach, at a log-uniform distance.
  const Eigen::Vector3d p_T = s.target.position_ned_m;
  Eigen::Vector3d approach = p_T - s.initial.position_ned_m;
  approach = approach.norm() > 1e-6 ? approach.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d los = InCone(approach, cfg.approach_cone_deg * kDeg, &rng);
  const double distance = std::exp(UniformReal(&rng, std::log(cfg.distance_m[0]), std::log(cfg.distance_m[1])));
  Eigen::Vector3d p_C = p_T - distance * los;
  p_C.z() = std::min(p_C.z(), ground - 0.5);
  const Eigen::Vector3d sight = (p_T - p_C).normalized();

  // The attitude: the balloon's centre on a chosen pixel, the camera rolled.
  const render::Intrinsics K = render::IntrinsicsOf(s.camera);
  const double mu = cfg.image_margin * K.width_px, mv = cfg.image_margin * K.height_px;
  const double u = UniformReal(&rng, -0.5 - mu, K.width_px - 0.5 + mu);
  const double v = UniformReal(&rng, -0.5 - mv, K.height_px - 0.5 + mv);
  const Eigen::Vector3d d_C = Eigen::Vector3d((u - K.cx_px) / K.focal_px, (v - K.cy_px) / K.focal_px, 1.0).normalized();
  const double roll = UniformReal(&rng, -cfg.roll_deg, cfg.roll_deg) * kDeg;
  Eigen::Matrix3d R_WC = LevelCamera(sight) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                         Eigen::Quaterniond::FromTwoVectors(d_C, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f.balloon_in_view = Uniform01(&rng) >= cfg.empty_fraction;
  if (!f.balloon_in_view) {
    const double yaw = UniformReal(&rng, 70.0, 180.0) * kDeg * (Uniform01(&rng) < 0.5 ? -1.0 : 1.0);
    R_WC = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_WC;
  }

  // The vehicle: the body pose behind that camera pose, flying towards the balloon.
  const Eigen::Matrix3d R_WB = R_WC * render::MountRotation_BS(s.camera).transpose();
  f.world.t_s = 0.0;
  f.world.q_WB = Eigen::Quaterniond(R_WB).normalized();
  f.world.p_WB_W = p_C - R_WB * s.camera.mount_offset_B_m;
  f.world.v_WB_W = U(&rng, cfg.speed_mps) * sight;
  f.world.w_WB_B = Eigen::Vector3d(Normal(&rng, 0.0, cfg.body_rate_sd_radps), Normal(&rng, 0.0, cfg.body_rate_sd_radps),
                                   Normal(&rng, 0.0, cfg.body_rate_sd_radps));
  f.world.target_present = true;
  f.world.p_WT_W = p_T;
  f.world.target_radius_m = U(&rng, cfg.radius_m);

  // Light, sky, ground and the balloon's look.
  render::SkyConfig& sky = f.scene.sky;
  auto jitter = [&](const Eigen::Vector3d& rgb) {
    return Clamp01(rgb + Eigen::Vector3d(UniformReal(&rng, -1, 1), UniformReal(&rng, -1, 1), UniformReal(&rng, -1, 1)) *
                             cfg.sky_jitter);
  };
  sky.zenith_rgb = jitter(sky.zenith_rgb);
  sky.horizon_rgb = jitter(sky.horizon_rgb);
  sky.sun_elevation_deg = U(&rng, cfg.sun_elevation_deg);
  sky.sun_azimuth_deg = UniformReal(&rng, 0.0, 360.0);
  sky.ambient = U(&rng, cfg.ambient);
  render::GroundConfig& g = f.scene.ground;
  g.grass_rgb = jitter(g.grass_rgb);
  g.grass_alt_rgb = jitter(g.grass_alt_rgb);
  g.pattern = Uniform01(&rng) < 0.7 ? "field" : "plain";
  const Eigen::Vector3d hsv = RgbToHsv(f.scene.balloon.rgb);
  f.scene.balloon.rgb = HsvToRgb(hsv.x() + UniformReal(&rng, -cfg.balloon_hue_deg, cfg.balloon_hue_deg), hsv.y(),
                                 std::clamp(hsv.z() * U(&rng, cfg.balloon_value), 0.0, 1.0));
  f.scene.balloon.specular = UniformReal(&rng, 0.0, 0.5);

  // Distractors in view: at the ground point seen through a random pixel, 4-150 m away.
  const int count = static_cast<int>(UniformIndex(&rng, static_cast<std::uint64_t>(cfg.distractors[1] - cfg.distractors[0] + 1))) +
                    cfg.distractors[0];
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector2d px(UniformReal(&rng, 0.0, K.width_px), UniformReal(&rng, 0.0, K.height_px));
    const bool reddish = Uniform01(&rng) < cfg.reddish_fraction;
    const Eigen::Vector3d ray = (R_WC * Eigen::Vector3d((px.x() - K.cx_px) / K.focal_px, (px.y() - K.cy_px) / K.focal_px, 1.0)).normalized();
    if (!(ray.z() > 1e-3)) continue;  // above the horizon: no ground there
    const double t = (ground - p_C.z()) / ray.z();
    if (t < 4.0 || t > 150.0) continue;
    Eigen::Vector3d foot = p_C + t * ray;
    foot.z() = ground;
    if (cfg.box_fraction > 0.0 && Uniform01(&rng) < cfg.box_fraction) {
      // A box around the camera would fill the frame with its walls: leave that one out.
      std::vector<render::DistractorConfig> parts;
      AppendRandomBox(&rng, foot, reddish, sight, &parts);
      const auto around_camera = [&](const render::DistractorConfig& d) {
        const Eigen::Vector3d half(0.5 * d.size_m.x() + 0.5, 0.5 * d.size_m.y() + 0.5, 0.0);
        const double top = ground - d.height_m - 0.5;
        return d.kind == "box" && std::abs(p_C.x() - d.base_W_m.x()) < half.x() &&
               std::abs(p_C.y() - d.base_W_m.y()) < half.y() && p_C.z() > top;
      };
      if (std::none_of(parts.begin(), parts.end(), around_camera))
        f.scene.distractors.insert(f.scene.distractors.end(), parts.begin(), parts.end());
    } else
      f.scene.distractors.push_back(RandomDistractor(&rng, foot, reddish));
  }

  // A pole across the line of sight, covering part or all of the balloon.
  if (Uniform01(&rng) < cfg.occluder_probability) {
    const double frac = UniformReal(&rng, 0.25, 0.85);
    const Eigen::Vector3d q = p_C + frac * (p_T - p_C);
    Eigen::Vector3d across(-sight.y(), sight.x(), 0.0);
    across = across.norm() > 1e-6 ? across.normalized() : Eigen::Vector3d::UnitY();
    render::DistractorConfig pole = RandomDistractor(&rng, q, Uniform01(&rng) < cfg.reddish_fraction);
    pole.kind = "pole";
    pole.radius_m = UniformReal(&rng, 0.1, 0.6);
    const double reach = pole.radius_m + frac * f.world.target_radius_m;
    pole.base_W_m = q + UniformReal(&rng, -1.0, 1.0) * reach * across;
    pole.base_W_m.z() = ground;
    pole.height_m = (ground - q.z()) + UniformReal(&rng, 1.0, 6.0);
    f.occluder = static_cast<int>(f.scene.distractors.size());
    f.scene.distractors.push_back(pole);
  }

  // Exposure and sensor noise.
  f.noise_seed = DeriveSeed(seed, 0x6e6f697365ULL + static_cast<std::uint64_t>(index));
  if (cfg.noise) {
    f.exposure_gain = U(&rng, cfg.exposure_gain);
    f.read_noise_e = U(&rng, cfg.read_noise_e);
    f.effects.noise.enabled = true;
    f.effects.noise.gain = f.exposure_gain;
    f.effects.noise.read_noise_e = f.read_noise_e;
  }

  // The new world's parameters, drawn last and only when asked for (datasets without them are
  // drawn as before): haze, the outdoor scene (terrain and the daylight sky), multisampling,
  // sun shadows.
  if (cfg.haze_per_m[1] > 0.0) sky.haze_per_m = U(&rng, cfg.haze_per_m);
  if (cfg.outdoor_fraction > 0.0 && Uniform01(&rng) < cfg.outdoor_fraction) {
    g.pattern = "terrain";
    g.terrain.seed = static_cast<int>(UniformIndex(&rng, 1000000)) + 1;
    g.terrain.bump = UniformReal(&rng, 0.2, 0.8);
    g.terrain.path_width_m = UniformReal(&rng, 0.0, 4.0);
    sky.model = "daylight";
    sky.turbidity = U(&rng, cfg.turbidity);
    sky.cloud_cover = U(&rng, cfg.cloud_cover);
  }
  if (cfg.msaa_samples != 1) f.scene.msaa_samples = cfg.msaa_samples;
  if (cfg.shadow_fraction > 0.0 && Uniform01(&rng) < cfg.shadow_fraction) f.scene.shadows.enabled = true;
  if (cfg.wire_fraction > 0.0 && Uniform01(&rng) < cfg.wire_fraction)
    AppendPowerLine(&rng, p_C, p_T, ground, &f.scene.distractors);
  if (cfg.birds[1] > 0) {
    // Circling over the box around the camera and the balloon (grown by 30 m), 2-30 m above the
    // camera's height, at a random time of their flight.
    render::BirdsConfig& b = f.scene.birds;
    b.count = static_cast<int>(UniformIndex(&rng, static_cast<std::uint64_t>(cfg.birds[1] - cfg.birds[0] + 1))) + cfg.birds[0];
    b.seed = static_cast<int>(UniformIndex(&rng, 1000000)) + 1;
    const Eigen::Vector3d lo = p_C.cwiseMin(p_T), hi = p_C.cwiseMax(p_T);
    b.north_m = {lo.x() - 30.0, hi.x() + 30.0};
    b.east_m = {lo.y() - 30.0, hi.y() + 30.0};
    const double h_cam = ground - p_C.z();
    b.height_m = {std::max(1.0, h_cam - 10.0), h_cam + 30.0};
    f.world.t_s = UniformReal(&rng, 0.0, 100.0);
  }
  if (cfg.tether_fraction > 0.0 && Uniform01(&rng) < cfg.tether_fraction) {
    f.scene.balloon.tether.enabled = true;
    f.scene.balloon.tether.radius_m = UniformReal(&rng, 0.002, 0.008);
    f.scene.balloon.tether.rgb = HsvToRgb(UniformReal(&rng, 0.0, 360.0), UniformReal(&rng, 0.0, 0.3),
                                          UniformReal(&rng, 0.5, 0.95));
  }
  return f;
}

}  // namespace isim::perception
