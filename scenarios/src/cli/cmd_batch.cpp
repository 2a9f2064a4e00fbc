// interceptsim batch SCENARIO.yaml [--runs N] [--jobs J] --out DIR [--resume]
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "isim/scenarios/campaign.hpp"

namespace {

isim::cli::Registrar reg{
    "batch",
    "Run a Monte-Carlo campaign; writes DIR/runs.csv, DIR/summary.json, DIR/scenario.resolved.yaml",
    [](CLI::App* app) {
      auto o = std::make_shared<isim::scenarios::BatchOptions>();
      app->add_option("scenario", o->scenario_path, "Scenario YAML file (its campaign: section)")->required();
      app->add_option("--out", o->out_dir, "Output directory")->required();
      app->add_option("--runs", o->runs_override, "Runs per grid cell (overrides campaign.runs)")
          ->check(CLI::Range(1, 10000000));
      app->add_option("--jobs", o->jobs, "Worker threads (default: all cores)")->check(CLI::Range(1, 1024));
      app->add_flag("--resume", o->resume, "Continue an interrupted campaign in DIR without redoing finished runs");
      app->add_flag("--no-progress", [o](std::int64_t) { o->progress = false; }, "No progress on stderr");
      return [o]() -> int {
        const auto s = isim::scenarios::RunBatch(*o);
        std::cout << "batch: " << s.runs << " runs, " << s.hits << " hits, success rate "
                  << s.success_rate << " (95 % CI " << s.ci95_lo << " - " << s.ci95_hi << ") -> "
                  << o->out_dir << "/summary.json\n";
        return 0;
      };
    }};

}  // namespace
