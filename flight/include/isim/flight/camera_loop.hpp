// The camera in the closed loop: an observer that captures the scenario's world at the camera
// rate with the configured sensor (oracle or rendered + detector) and keeps the track of what
// reached the onboard computer (gimbal coordinates, capture time, attitude used).
#pragma once

#include <memory>
#include <random>
#include <vector>

#include "isim/flight/run_world.hpp"
#include "isim/render/sensor.hpp"
#include "isim/scenarios/scenario.hpp"
#include "isim/sim/environment.hpp"
#include "isim/sim/runner.hpp"

namespace isim::flight {

using scenarios::Scenario;

class CameraObserver final : public sim::RunObserver {
 public:
  // Throws InputError / std::runtime_error as render::CameraSensor does.
  CameraObserver(const Scenario& s, const RunWorld& world, std::uint64_t seed);
  int rate_hz() const override { return rate_hz_; }
  std::optional<sim::Termination> Tick(const sim::TickContext& ctx) override;

  // One entry per camera tick: the newest output available at that tick.
  const std::vector<render::SensorOutput>& track() const { return track_; }
  render::CameraSensor& sensor() { return *sensor_; }

 private:
  const Scenario& s_;
  const RunWorld& world_;
  std::unique_ptr<render::CameraSensor> sensor_;
  std::mt19937_64 rng_;
  int rate_hz_;
  std::vector<render::SensorOutput> track_;
};

// World sample of the scenario at a vehicle state.
render::WorldSample MakeWorldSample(const Scenario& s, const RunWorld& world, double t_s,
                                    const sim::PlantState& x);

}  // namespace isim::flight
