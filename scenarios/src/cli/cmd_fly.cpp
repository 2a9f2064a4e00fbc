// interceptsim fly SCENARIO.yaml --out DIR
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "isim/scenarios/fly.hpp"

namespace {

struct FlyOptions {
  std::string scenario;
  std::string out;
  std::string integrator;
  std::uint64_t seed = 1;
};

isim::cli::Registrar reg{
    "fly", "Fly one scenario; writes DIR/trajectory.csv, DIR/scenario.resolved.yaml, DIR/result.json",
    [](CLI::App* app) {
      auto o = std::make_shared<FlyOptions>();
      app->add_option("scenario", o->scenario, "Scenario YAML file")->required();
      app->add_option("--out", o->out, "Output directory (created if missing)")->required();
      app->add_option("--integrator", o->integrator, "Override integrator.type")
          ->check(CLI::IsMember({"cvode", "rk4"}));
      app->add_option("--seed", o->seed, "Seed of the sensor noise and the policy")->capture_default_str();
      return [o]() -> int {
        // Load and validate everything before anything is written.
        isim::scenarios::Scenario s = isim::scenarios::LoadScenario(o->scenario);
        if (!o->integrator.empty()) s.integrator.type = o->integrator;
        isim::scenarios::TrajectoryRecorder rec;
        isim::scenarios::InterceptSummary icpt;
        const isim::sim::RunResult r = isim::scenarios::FlyScenario(s, &rec, &icpt, o->seed);
        isim::scenarios::WriteFlyOutputs(o->out, s, r, rec.samples, icpt);
        if (icpt.measured)
          std::cout << s.name << ": miss distance " << icpt.miss_distance_m << " m at t="
                    << icpt.time_to_closest_s << " s, " << icpt.speed_at_closest_mps << " m/s"
                    << (icpt.hit ? " (hit)" : " (miss)") << "\n";
        std::cout << s.name << ": " << r.termination << (r.message.empty() ? "" : " (" + r.message + ")")
                  << " at t=" << r.t_end_s << " s; " << rec.samples.size() << " samples -> "
                  << o->out << "/trajectory.csv\n";
        return 0;
      };
    }};

}  // namespace
