// interceptsim batch SCENARIO.yaml [--runs N] [--jobs J] --out DIR [--resume]
// Under mpirun (a build with MPI) every rank runs this command; rank 0 alone prints.
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "isim/campaign/batch.hpp"
#include "isim/campaign/campaign_videos.hpp"
#include "isim/base/errors.hpp"

namespace {

isim::cli::Registrar reg{
    "batch",
    "Run a Monte-Carlo campaign; writes DIR/runs.csv, DIR/summary.json, DIR/scenario.resolved.yaml, "
    "DIR/traces/ (and DIR/videos/ with --videos)",
    [](CLI::App* app) {
      auto o = std::make_shared<isim::campaign::BatchOptions>();
      app->footer(
          "Exit status: 0 when the campaign finished (whatever its success rate); 1 on a runtime failure "
          "(e.g. a full disk) or when every run ended in a run error (run_error, integrator_failure, "
          "non_finite_state: runs the harness could not evaluate, not counted in the success rate); 2 on "
          "bad input, found before the first run.");
      app->add_option("scenario", o->scenario_path, "Scenario YAML file (its campaign: section)")->required();
      app->add_option("--out", o->out_dir, "Output directory")->required();
      app->add_option("--runs", o->runs_override, "Runs per grid cell (overrides campaign.runs)")
          ->check(CLI::Range(1, 10000000));
      app->add_option("--policy", o->policy_override,
                      "Fly this policy instead of the scenario's: a policy file (.json, e.g. an RL fine-tuning's "
                      "export; flown as paper_nn), a TorchScript module (.pt) or a plug-in (.so)");
      app->add_option("--jobs", o->jobs, "Worker threads, per MPI rank (default: the CPUs this process may use)")
          ->check(CLI::Range(1, 1024));
      app->add_flag("--resume", o->resume,
                    "Continue an interrupted (killed, crashed, out of disk space) campaign in DIR without redoing "
                    "finished runs. A policy plug-in that crashes (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) takes "
                    "the process down with it; the run it crashed in is named in DIR/crashes.log, and --resume "
                    "gives that run a run_error row instead of flying it again");
      app->add_flag("--no-progress", [o](std::int64_t) { o->progress = false; }, "No progress on stderr");
      app->add_flag("--no-traces", [o](std::int64_t) { o->traces = false; },
                    "Do not write DIR/traces/run_NNNNN.csv (the per-run policy traces the report draws)");
      auto v = std::make_shared<isim::campaign::CampaignVideoOptions>();
      app->add_option("--videos", v->count,
                      "After the campaign, render MP4s of K runs by miss distance: 1 median, 2 best and "
                      "worst, 3 best, median and worst (DIR/videos/, listed in DIR/videos/index.json)")
          ->check(CLI::Range(1, 3));
      app->add_option("--video-fps", v->video.playback_fps, "Playback frame rate of the videos (default: the camera rate)")
          ->check(CLI::PositiveNumber);
      v->count = 0;
      return [o, v]() -> int {
        // MPI, when started by an MPI launcher, lives as long as this object (finalised on every
        // way out of this function).
        isim::campaign::BatchProcesses procs;
        try {
          v->scenario_path = o->scenario_path;
          if (v->count > 0) isim::campaign::CheckCampaignVideos(*v);
          const auto s = isim::campaign::RunBatch(*o, procs);
          if (procs.root()) {
            std::cout << "batch: " << s.runs << " runs";
            if (s.run_errors > 0) std::cout << " (" << s.run_errors << " run errors, not counted)";
            if (s.valid_runs > 0)
              std::cout << ", " << s.hits << " hits, success rate " << s.success_rate << " (95 % CI " << s.ci95_lo
                        << " - " << s.ci95_hi << ")";
            std::cout << " -> " << o->out_dir << "/summary.json\n";
            if (s.runs > 0 && s.valid_runs == 0) {
              std::cerr << "error: every run ended in a run error, so there is no outcome to count; the first: "
                        << s.first_run_error << "\n";
              return 1;
            }
          }
          if (procs.root() && v->count > 0) {
            v->out_dir = o->out_dir;
            v->runs_override = o->runs_override;
            isim::campaign::WriteCampaignVideos(*v);
            std::cout << "batch: videos -> " << o->out_dir << "/videos/index.json\n";
          }
          return 0;
        } catch (const isim::InputError&) {
          if (procs.root()) throw;  // printed by main, exit 2
          return 2;                 // every rank has the same error; rank 0 prints it
        } catch (const std::exception&) {
          if (procs.root()) throw;
          return 1;
        }
      };
    }};

}  // namespace
