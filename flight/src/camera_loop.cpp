#include "isim/flight/camera_loop.hpp"

#include <cmath>
#include <filesystem>

#include "isim/flight/renderer_cache.hpp"

namespace isim::flight {

render::WorldSample MakeWorldSample(const Scenario& s, const RunWorld& world, double t_s,
                                    const sim::PlantState& x) {
  render::WorldSample w;
  w.t_s = t_s;
  w.p_WB_W = x.p_W_m;
  w.q_WB = x.q_WB.normalized();
  w.v_WB_W = x.v_W_mps;
  w.w_WB_B = x.w_B_radps;
  w.target_present = s.target.present;
  w.p_WT_W = world.target.Position(t_s);
  w.v_WT_W = world.target.Velocity(t_s);
  w.target_radius_m = s.target.radius_m;
  return w;
}

namespace {

// The scenario's sensor config, a relative detector model resolved beside the scenario file
// (as scenario validation resolved it).
render::SensorConfig SensorOf(const Scenario& s) {
  render::SensorConfig c = s.sensor;
  c.base_dir = std::filesystem::path(s.source_path).parent_path().string();
  return c;
}

}  // namespace

CameraObserver::CameraObserver(const Scenario& s, const RunWorld& world, std::uint64_t seed)
    : s_(s),
      world_(world),
      sensor_(std::make_unique<render::CameraSensor>(
          s.camera, SensorOf(s), s.scene,
          s.sensor.source == "render" ? CameraRenderer(s.sensor.render, s.camera, s.scene) : nullptr)),
      rng_(seed),
      rate_hz_(static_cast<int>(std::lround(s.camera.rate_hz))) {}

std::optional<sim::Termination> CameraObserver::Tick(const sim::TickContext& ctx) {
  const sim::PlantState& x = *ctx.truth;
  sensor_->RecordAttitude(ctx.t_s, x.q_WB.normalized());
  while (sensor_->NextCaptureTime() <= ctx.t_s + 1e-9)
    sensor_->Capture(MakeWorldSample(s_, world_, sensor_->NextCaptureTime(), x), &rng_);
  track_.push_back(sensor_->Latest(ctx.t_s));
  return std::nullopt;
}

}  // namespace isim::flight
