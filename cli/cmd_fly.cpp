// interceptsim fly SCENARIO.yaml --out DIR [--video FILE.mp4]
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "isim/flight/fly.hpp"
#include "isim/flight/run_video.hpp"
#include "isim/base/errors.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace {

struct FlyOptions {
  std::string scenario;
  std::string out;
  std::string integrator;
  std::uint64_t seed = 1;
  std::string video;
  double video_fps = 0.0;
  std::string policy;
  double duration_s = 0.0;
};

isim::cli::Registrar reg{
    "fly",
    "Fly one scenario; writes DIR/trajectory.csv, DIR/scenario.resolved.yaml, DIR/result.json "
    "(and DIR/trace.csv, the policy ticks, when the scenario has a policy)",
    [](CLI::App* app) {
      auto o = std::make_shared<FlyOptions>();
      app->footer(
          "Exit status: 0 when the run was flown (whatever its outcome: hit, miss, crash, policy error); 1 on "
          "a runtime failure, or when the run ended in a run error (integrator_failure, non_finite_state: "
          "the harness could not evaluate it; its files are still written); 2 on bad input, found before "
          "anything is written.");
      app->add_option("scenario", o->scenario, "Scenario YAML file")->required();
      app->add_option("--out", o->out, "Output directory (created if missing)")->required();
      app->add_option("--integrator", o->integrator, "Override integrator.type")
          ->check(CLI::IsMember({"cvode", "rk4"}));
      app->add_option("--seed", o->seed, "Seed of the sensor noise and the policy")->capture_default_str();
      app->add_option("--policy", o->policy,
                      "Fly this policy instead of the scenario's: a policy file (.json, e.g. an RL fine-tuning's "
                      "export; flown as paper_nn), a TorchScript module (.pt) or a plug-in (.so)");
      app->add_option("--duration", o->duration_s, "Override duration_s (seconds)")->check(CLI::Range(1e-3, 1e6));
      app->add_option("--video", o->video,
                      "Also render FILE.mp4 (onboard view with HUD) and FILE_chase.mp4 (chase view), H.264");
      app->add_option("--video-fps", o->video_fps, "Playback frame rate of the videos (default: the camera rate)")
          ->check(CLI::PositiveNumber);
      return [o]() -> int {
        // Load and validate everything before anything is written.
        isim::scenarios::Scenario s = isim::scenarios::LoadScenario(o->scenario);
        if (!o->integrator.empty()) s.integrator.type = o->integrator;
        if (o->duration_s > 0) s.duration_s = o->duration_s;
        if (!o->policy.empty()) isim::scenarios::OverridePolicy(&s, o->policy);
        if (!o->video.empty()) {
          if (std::filesystem::path(o->video).extension() != ".mp4")
            throw isim::InputError("--video " + o->video + ": must name a .mp4 file");
          if (!s.policy.present())
            throw isim::InputError(o->scenario + ": --video needs a scenario with a policy (the camera runs only then)");
          if (s.sensor.render.backend == "null")
            throw isim::InputError(o->scenario + ": key 'sensor.render.backend': --video needs a GL back-end");
        }
        std::vector<isim::render::SensorOutput> track;
        isim::flight::TrajectoryRecorder rec;
        isim::flight::InterceptSummary icpt;
        isim::flight::PolicyTrace trace;
        isim::flight::FlyRecord record;
        record.trajectory = &rec;
        record.intercept = &icpt;
        record.policy_trace = &trace;
        record.camera_track = &track;
        const isim::sim::RunResult r = isim::flight::FlyScenario(s, o->seed, record);
        isim::flight::WriteFlyOutputs(o->out, s, r, rec.samples, icpt,
                                         !s.policy.present() ? nullptr : &trace);
        if (!o->video.empty()) {
          isim::flight::VideoOptions vo;
          vo.playback_fps = o->video_fps;
          const std::string chase = isim::flight::ChasePathFor(o->video);
          const auto v = isim::flight::WriteRunVideos(s, o->seed, rec.samples, trace, track, o->video, chase, vo);
          std::cout << s.name << ": " << v.frames << " frames at " << v.fps << " fps -> " << o->video << ", "
                    << chase << "\n";
        }
        if (icpt.measured)
          std::cout << s.name << ": miss distance " << icpt.miss_distance_m << " m at t="
                    << icpt.time_to_closest_s << " s, " << icpt.speed_at_closest_mps << " m/s"
                    << (icpt.hit ? " (hit)" : " (miss)") << "\n";
        std::cout << s.name << ": " << isim::sim::TerminationName(r.termination) << (r.message.empty() ? "" : " (" + r.message + ")")
                  << " at t=" << r.t_end_s << " s; " << rec.samples.size() << " samples -> "
                  << o->out << "/trajectory.csv\n";
        // A run error is the harness failing, not the flight's outcome: a runtime failure.
        if (isim::sim::IsRunError(r.termination)) {
          std::cerr << "interceptsim: failure: the run ended in a run error (" << isim::sim::TerminationName(r.termination)
                    << "): " << r.message << "; its files are in " << o->out << "\n";
          return 1;
        }
        return 0;
      };
    }};

}  // namespace
