// interceptsim bench [--json]: closed-loop throughput of the simulator (one thread, no camera).
#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "isim/policy/builtin.hpp"
#include "isim/render/bench.hpp"
#include "isim/flight/fly.hpp"

namespace {

struct BenchOptions {
  bool json = false;
  std::string scenario = std::string(ISIM_SOURCE_DIR) + "/scenarios/velocity_step.yaml";
  int repeats = 3;
  bool no_render = false;
  int frames = 300;
  std::string ground_pattern = "field";
};

struct Measure {
  double sim_s = 0, wall_s = 0;
  long long rate_ticks = 0, rhs = 0, steps = 0;
};

// Flies the scenario `repeats` times with one integrator; keeps the fastest wall time.
Measure Run(isim::scenarios::Scenario s, const std::string& integrator, int repeats) {
  s.integrator.type = integrator;
  Measure best;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const isim::sim::RunResult r = isim::flight::FlyScenario(s, nullptr);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (i == 0 || wall < best.wall_s) best = {r.t_end_s, wall, r.rate_ticks, r.rhs_evaluations, r.integrator_steps};
  }
  return best;
}

isim::cli::Registrar reg{
    "bench", "Benchmark the closed loop (simulated seconds per wall second, one thread)",
    [](CLI::App* app) {
      auto o = std::make_shared<BenchOptions>();
      app->add_flag("--json", o->json, "Print one JSON object");
      app->add_option("--scenario", o->scenario, "Scenario to fly")->capture_default_str();
      app->add_option("--repeats", o->repeats,
                      "Repetitions of the flight and of each rendering loop; the fastest counts")
          ->capture_default_str()
          ->check(CLI::Range(1, 100));
      app->add_flag("--no-render", o->no_render, "Skip the rendering and detection figures");
      app->add_option("--ground-pattern", o->ground_pattern, "scene.ground.pattern of the rendering figures")
          ->check(CLI::IsMember({"field", "plain"}))
          ->capture_default_str();
      app->add_option("--frames", o->frames, "Timed frames per rendering figure")
          ->capture_default_str()
          ->check(CLI::Range(10, 100000));
      return [o]() -> int {
        const isim::scenarios::Scenario s = isim::scenarios::LoadScenario(o->scenario);
        nlohmann::json j;
        j["scenario"] = s.name;
        for (const std::string integ : {"cvode", "rk4"}) {
          const Measure m = Run(s, integ, o->repeats);
          const double rtf = m.sim_s / m.wall_s;
          j["realtime_factor_" + integ] = rtf;
          j["steps_per_second_" + integ] = m.rate_ticks / m.wall_s;
          j["rhs_per_second_" + integ] = m.rhs / m.wall_s;
          j["integrator_steps_" + integ] = m.steps;
          if (integ == s.integrator.type) {
            j["realtime_factor"] = rtf;
            j["steps_per_second"] = m.rate_ticks / m.wall_s;
            j["integrator"] = integ;
          }
        }
        j["simulated_s"] = s.duration_s;
        // Policy inference cost per call (the shipped paper network through the Eigen evaluator).
        {
          auto nn = isim::policy::MakePaperNnPolicy(isim::policy::PaperNnParams{}, ISIM_SOURCE_DIR);
          isim::policy::Observation ob;
          ob.target_valid = true;
          ob.forward_speed_cmd_mps = 15;
          ob.c_z_m = 10;
          const int n = 200000;
          double sink = 0;
          const auto t0 = std::chrono::steady_clock::now();
          for (int i = 0; i < n; ++i) {
            ob.p_bar = Eigen::Vector2d(-0.9 + 1.8 * (i % 997) / 997.0, 0.5 - (i % 613) / 613.0);
            sink += nn->Act(ob).v_G_mps.x();
          }
          const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          j["policy_ns_per_call_paper_nn"] = wall / n * 1e9;
          if (!std::isfinite(sink)) j["policy_ns_per_call_paper_nn"] = nullptr;
        }
        // Rendering + detection per GL back-end (keys suffixed _osmesa / _egl; unsuffixed =
        // the back-end "auto" picks).
        if (!o->no_render) {
          isim::render::RenderBenchmarkOptions ro;
          ro.frames = o->frames;
          ro.repeats = o->repeats;
          ro.ground_pattern = o->ground_pattern;
          const auto rb = isim::render::RunRenderBenchmark(ro);
          for (const auto& [key, value] : isim::render::BenchmarkFigures(rb)) j[key] = value;
          for (const auto& b : rb.backends) j["gl_renderer_" + b.backend] = b.description;
          j["lp_num_threads"] = rb.lp_num_threads;
        }
        if (o->json) {
          std::cout << j.dump(2) << "\n";
        } else {
          std::cout << "closed loop, " << s.name << ", " << j["simulated_s"] << " s simulated:\n";
          for (const char* integ : {"cvode", "rk4"})
            std::cout << "  " << integ << ": realtime factor "
                      << j[std::string("realtime_factor_") + integ].get<double>() << ", "
                      << j[std::string("steps_per_second_") + integ].get<double>()
                      << " control steps/s\n";
          for (const char* key : {"render_fps_640x480", "render_fps_1280x720", "detect_fps_1280x720",
                                  "render_detect_fps_1280x720"})
            if (j.contains(key)) std::cout << "  " << key << ": " << j[key].get<double>() << "\n";
        }
        return 0;
      };
    }};

}  // namespace
