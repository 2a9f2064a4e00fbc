// interceptsim bench [--json]: closed-loop throughput of the simulator (one thread, no camera),
// the cost of one right-hand side and of one rate tick of the paper flight, campaign
// throughput, policy inference, rendering and detection.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "isim/policy/builtin.hpp"
#include "isim/render/bench.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/base/data_dir.hpp"
#include "isim/base/stopwatch.hpp"
#include "isim/base/yaml_archive.hpp"
#include "isim/campaign/batch.hpp"
#include "isim/flight/fly.hpp"
#include "isim/flight/intercept_observer.hpp"
#include "isim/flight/make_policy.hpp"
#include "isim/flight/policy_command_source.hpp"
#include "isim/scenarios/campaign_spec.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace {

struct BenchOptions {
  bool json = false;
  std::string scenario = isim::DataDir() + "/scenarios/velocity_step.yaml";
  std::string campaign = isim::DataDir() + "/scenarios/paper_balloon_15ms.yaml";
  bool no_campaign = false;
  int repeats = 3;
  bool no_render = false;
  int frames = 300;
  std::string ground_pattern = "field";
  std::string render_scene;  // scenario file whose scene the rendering figures draw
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
    const double wall = isim::SecondsSince(t0);
    if (i == 0 || wall < best.wall_s) best = {r.t_end_s, wall, r.rate_ticks, r.rhs_evaluations, r.integrator_steps};
  }
  return best;
}

// One plant right-hand side alone (the rigid body, rotor states given), ns per call.
double RhsNanoseconds(const isim::scenarios::Scenario& s) {
  const isim::sim::PlantModel model(s.vehicle.params);
  isim::sim::PlantState x = s.MakeInitialState();
  x.v_W_mps = {12.0, 1.0, -0.5};
  x.w_B_radps = {0.3, -0.2, 0.1};
  x.q_WB = isim::sim::QuatFromRPY(0.1, -0.3, 0.7);
  double xs[isim::sim::kStateSize], xd[isim::sim::kStateSize];
  x.Pack(xs);
  isim::sim::PlantInput in;
  const int n = 2000000;
  double sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) {
    xs[isim::sim::kVel] = 12.0 + 1e-7 * (i & 1023);  // a different state each call
    isim::sim::RigidBodyDynamics(model, xs, xs + isim::sim::kRotor, in, xd);
    sink += xd[isim::sim::kVel];
  }
  const double ns = isim::SecondsSince(t0) / n * 1e9;
  return std::isfinite(sink) ? ns : std::nan("");
}

// One rate tick of the paper flight with everything a campaign run has: oracle sensor,
// paper_nn at 30 Hz, collision and metrics observers, 100 Hz logging, the policy trace.
double TickNanoseconds(const isim::scenarios::Scenario& s, int repeats) {
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    isim::flight::TrajectoryRecorder traj;
    isim::flight::InterceptSummary icpt;
    isim::flight::PolicyTrace trace;
    isim::flight::FlyRecord rec{&traj, &icpt, &trace, nullptr};
    const auto t0 = std::chrono::steady_clock::now();
    const isim::sim::RunResult r = isim::flight::FlyScenario(s, 1, rec);
    best = std::min(best, isim::SecondsSince(t0) / static_cast<double>(r.rate_ticks) * 1e9);
  }
  return best;
}

// What a campaign run costs besides its closed loop, ms: the run's scenario, its world, policy
// and observers (collision world included), and its trace written to a file; and the parts.
struct RunSetup {
  double total_ms = 0, scenario_ms = 0, world_observers_ms = 0, policy_ms = 0, trace_ms = 0;
};
RunSetup RunSetupMilliseconds(const std::string& campaign_path, const std::string& dir) {
  namespace sc = isim::scenarios;
  const sc::ScenarioFile file = sc::LoadScenarioFile(campaign_path);
  const sc::Scenario& base = file.scenario;
  const sc::CampaignSpec& c = file.campaign;
  isim::flight::PolicyTrace trace;
  isim::flight::FlyRecord rec{nullptr, nullptr, &trace, nullptr};
  isim::flight::FlyScenario(base, 1, rec);  // a real trace to write
  const int n = 50;
  RunSetup r;
  for (int i = 0; i < n; ++i) {
    auto t = std::chrono::steady_clock::now();
    const sc::Scenario s = sc::ScenarioForRun(base, c, sc::PlanRun(c, i));
    r.scenario_ms += isim::SecondsSince(t);
    t = std::chrono::steady_clock::now();
    const isim::flight::RunWorld world = isim::flight::MakeRunWorld(s, i);
    isim::flight::InterceptObserver icpt(s, world);
    isim::flight::CameraObserver camera(s, world, i);
    r.world_observers_ms += isim::SecondsSince(t);
    t = std::chrono::steady_clock::now();
    isim::flight::PolicyCommandSource cmd(s, world, isim::flight::MakePolicy(s), &camera, i);
    r.policy_ms += isim::SecondsSince(t);
    t = std::chrono::steady_clock::now();
    isim::WriteFileAtomic(dir + "/trace.csv", isim::flight::PolicyTraceCsv(trace));
    r.trace_ms += isim::SecondsSince(t);
  }
  for (double* v : {&r.scenario_ms, &r.world_observers_ms, &r.policy_ms, &r.trace_ms}) *v *= 1e3 / n;
  r.total_ms = r.scenario_ms + r.world_observers_ms + r.policy_ms + r.trace_ms;
  return r;
}

// The default campaign on `jobs` threads, runs per second (the runs alone, as the batch reports).
double CampaignRunsPerSecond(const std::string& campaign_path, const std::string& dir, int jobs) {
  std::filesystem::remove_all(dir);
  isim::campaign::BatchOptions o;
  o.scenario_path = campaign_path;
  o.out_dir = dir;
  o.jobs = jobs;
  o.progress = false;
  const auto t0 = std::chrono::steady_clock::now();
  const isim::campaign::CampaignSummary sum = isim::campaign::RunBatch(o);
  return sum.runs / isim::SecondsSince(t0);
}

isim::cli::Registrar reg{
    "bench", "Benchmark the closed loop (simulated seconds per wall second, one thread)",
    [](CLI::App* app) {
      auto o = std::make_shared<BenchOptions>();
      app->add_flag("--json", o->json, "Print one JSON object");
      app->add_option("--scenario", o->scenario, "Scenario to fly")->capture_default_str();
      app->add_option("--campaign", o->campaign, "Campaign for the tick, setup and campaign figures")
          ->capture_default_str();
      app->add_flag("--no-campaign", o->no_campaign, "Skip the campaign figures");
      app->add_option("--repeats", o->repeats,
                      "Repetitions of the flight and of each rendering loop; the fastest counts")
          ->capture_default_str()
          ->check(CLI::Range(1, 100));
      app->add_flag("--no-render", o->no_render, "Skip the rendering and detection figures");
      app->add_option("--ground-pattern", o->ground_pattern, "scene.ground.pattern of the rendering figures")
          ->check(CLI::IsMember({"field", "plain"}))
          ->capture_default_str();
      app->add_option("--render-scene", o->render_scene,
                      "Scenario file whose scene: the rendering figures draw (instead of the default "
                      "scene with --ground-pattern)");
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
        j["rhs_ns"] = RhsNanoseconds(s);
        // The paper flight and the default campaign (one thread, then two).
        {
          const isim::scenarios::Scenario paper = isim::scenarios::LoadScenario(o->campaign);
          const double tick = TickNanoseconds(paper, o->repeats);
          j["tick_ns"] = tick;
          j["tick_in_rhs"] = tick / j["rhs_ns"].get<double>();
        }
        if (!o->no_campaign) {
          const std::string dir = (std::filesystem::temp_directory_path() /
                                   ("isim_bench_" + std::to_string(::getpid()))).string();
          isim::EnsureDirectory(dir);
          const RunSetup setup = RunSetupMilliseconds(o->campaign, dir);
          j["run_setup_ms"] = setup.total_ms;
          j["run_setup_ms_parts"] = {{"scenario", setup.scenario_ms}, {"world_and_observers", setup.world_observers_ms},
                                     {"policy", setup.policy_ms}, {"trace_csv", setup.trace_ms}};
          double r1 = 0, r2 = 0;
          for (int i = 0; i < o->repeats; ++i) {
            r1 = std::max(r1, CampaignRunsPerSecond(o->campaign, dir + "/jobs1", 1));
            r2 = std::max(r2, CampaignRunsPerSecond(o->campaign, dir + "/jobs2", 2));
          }
          std::filesystem::remove_all(dir);
          j["campaign_runs_per_second_jobs1"] = r1;
          j["campaign_runs_per_second_jobs2"] = r2;
          j["campaign_scaling_jobs2"] = r2 / r1;
        }
        // Policy inference cost per call (the shipped paper network through the Eigen evaluator).
        {
          auto nn = isim::policy::MakePaperNnPolicy(isim::policy::PaperNnParams{}, isim::DataDir());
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
          const double wall = isim::SecondsSince(t0);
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
          if (!o->render_scene.empty())
            ro.scene = isim::scenarios::LoadScenario(o->render_scene).scene;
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
