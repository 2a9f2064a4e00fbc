// Headless MP4 videos of a flown run: the onboard strapdown view (re-rendered at every camera
// capture, with the detection the sensor produced for that frame and a HUD) and an external
// chase view following the vehicle. Rendering uses the scenario's GL back-end choice (EGL or
// OSMesa; "null" cannot draw videos) whatever the sensor source was (oracle runs get videos too).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "isim/render/sensor.hpp"
#include "isim/flight/policy_trace.hpp"
#include "isim/scenarios/scenario.hpp"
#include "isim/sim/runner.hpp"

namespace isim::flight {

using scenarios::Scenario;

struct VideoOptions {
  double playback_fps = 0.0;          // frames per second of the file; 0: the camera rate
  std::string backend;                // "" : the scenario's sensor.render.backend
  int chase_width_px = 960, chase_height_px = 540;
  double chase_focal_px = 620.0;
  double chase_back_m = 6.0, chase_up_m = 1.8;  // camera behind / above the vehicle
  std::string title;                  // first HUD line (default: scenario name)
};

struct VideoResult {
  int frames = 0;                     // per file (both files have the same frames)
  double fps = 0.0;
  int width_px = 0, height_px = 0;    // onboard
  int chase_width_px = 0, chase_height_px = 0;

  // As a campaign's videos/index.json lists it.
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("fps", &fps);
    a->Visit("frames", &frames);
    a->Visit("width", &width_px);
    a->Visit("height", &height_px);
    a->Visit("chase_width", &chase_width_px);
    a->Visit("chase_height", &chase_height_px);
  }
};

// The run must have been flown with FlyScenario(s, seed, ...) recording all three.
VideoResult WriteRunVideos(const Scenario& s, std::uint64_t seed,
                           const std::vector<sim::TrajectorySample>& trajectory, const PolicyTrace& trace,
                           const std::vector<render::SensorOutput>& camera_track,
                           const std::string& onboard_mp4, const std::string& chase_mp4,
                           const VideoOptions& options = {});

// FILE.mp4 -> FILE_chase.mp4
std::string ChasePathFor(const std::string& onboard_mp4);

}  // namespace isim::flight
