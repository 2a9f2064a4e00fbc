// interceptsim dataset SCENARIO.yaml --frames N --out DIR [--seed S] [--jobs J] [--backend B]
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "command_registry.hpp"
#include "isim/perception/dataset.hpp"

namespace {

isim::cli::Registrar reg{
    "dataset",
    "Render a labelled synthetic dataset of onboard frames (YOLO labels, COCO JSON, train/val split, "
    "contact sheet) around the scenario's approach, with its dataset: section's domain randomisation",
    [](CLI::App* app) {
      auto o = std::make_shared<isim::perception::DatasetOptions>();
      app->add_option("scenario", o->scenario_path, "Scenario YAML file (its dataset:, camera, scene and campaign sections)")
          ->required();
      app->add_option("--frames", o->frames, "Number of frames (the last val_fraction of them form the val split)")
          ->required()
          ->check(CLI::Range(1, 10000000));
      app->add_option("--out", o->out_dir, "Output directory; must not exist (written whole: DIR.partial-PID, then renamed)")
          ->required();
      app->add_option("--seed", o->seed, "Seed of the frames (frame k depends on the seed and k only)")->capture_default_str();
      app->add_option("--jobs", o->jobs, "Rendering threads")->capture_default_str()->check(CLI::Range(1, 256));
      app->add_option("--backend", o->backend, "Override sensor.render.backend")
          ->check(CLI::IsMember({"auto", "osmesa", "egl", "null"}));
      app->add_flag("--clean", o->clean,
                    "Clean frames: no sensor.effects and no dataset noise (the same poses and scenes otherwise)");
      app->add_flag("--no-progress", [o](std::int64_t) { o->progress = false; }, "No progress on stderr");
      return [o]() -> int {
        const isim::perception::DatasetSummary s = isim::perception::WriteDataset(*o);
        // The words and counts `interceptsim detection --split S` prints for the same frames.
        std::cout << o->out_dir << ": " << s.frames << " frames (" << s.train << " train, " << s.val << " val) in "
                  << s.seconds << " s\n"
                  << "  " << isim::perception::DescribeFrames("all", s.all) << "\n"
                  << "  " << isim::perception::DescribeFrames("train", s.train_frames) << "\n"
                  << "  " << isim::perception::DescribeFrames("val", s.val_frames) << "\n";
        return 0;
      };
    }};

}  // namespace
