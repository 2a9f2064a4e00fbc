// interceptsim snapshot SCENARIO.yaml --t SECONDS --out FILE.png
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include "isim/render/image_files.hpp"

#include "command_registry.hpp"
#include "isim/render/sensor.hpp"
#include "isim/flight/camera_loop.hpp"
#include "isim/flight/fly.hpp"
#include "isim/base/errors.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace {

struct SnapshotOptions {
  std::string scenario;
  double t_s = 0.0;
  std::string out;
  std::string backend;
};

isim::cli::Registrar reg{
    "snapshot",
    "Render the onboard strapdown view at time --t of a scenario, with the detection drawn",
    [](CLI::App* app) {
      auto o = std::make_shared<SnapshotOptions>();
      app->add_option("scenario", o->scenario, "Scenario YAML file")->required();
      app->add_option("--t", o->t_s, "Scenario time in seconds")->required()->check(CLI::NonNegativeNumber);
      app->add_option("--out", o->out, "Output PNG file")->required();
      app->add_option("--backend", o->backend, "Override sensor.render.backend")
          ->check(CLI::IsMember({"auto", "osmesa", "egl"}));
      return [o]() -> int {
        isim::scenarios::Scenario s = isim::scenarios::LoadScenario(o->scenario);
        if (!o->backend.empty()) s.sensor.render.backend = o->backend;
        if (s.sensor.render.backend == "null")
          throw isim::InputError(o->scenario + ": key 'sensor.render.backend': snapshot needs a GL back-end");
        if (o->t_s > s.duration_s)
          throw isim::InputError("--t " + std::to_string(o->t_s) + " is beyond the scenario's duration_s " +
                                 std::to_string(s.duration_s));
        const std::filesystem::path out(o->out);
        if (out.extension() != ".png") throw isim::InputError(o->out + ": --out must name a .png file");
        // Fly to t, then look through the strapdown camera at the state there.
        s.duration_s = o->t_s;
        const isim::sim::RunResult r = isim::flight::FlyScenario(s, nullptr);
        const isim::render::WorldSample w = isim::flight::MakeWorldSample(
            s, isim::flight::MakeRunWorld(s, 1), r.t_end_s, r.final_state);
        isim::render::Detection d;
        // A relative detector model is found beside the scenario, as in fly.
        s.sensor.base_dir = std::filesystem::path(s.source_path).parent_path().string();
        cv::Mat frame = isim::render::RenderSnapshot(s.camera, s.sensor, s.scene, w, &d);
        if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
        const std::string tmp = o->out + ".tmp.png";
        if (!isim::render::WriteImageFile(tmp, frame)) throw std::runtime_error(o->out + ": cannot write PNG");
        std::filesystem::rename(tmp, o->out);
        std::cout << s.name << " at t=" << r.t_end_s << " s: "
                  << (d.detected ? "balloon detected at (" + std::to_string(d.centre_px.x()) + ", " +
                                       std::to_string(d.centre_px.y()) + ") px"
                                 : std::string("no detection"))
                  << " -> " << o->out << "\n";
        return 0;
      };
    }};

}  // namespace
