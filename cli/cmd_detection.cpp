// interceptsim detection DATASET SCENARIO.yaml [--split val] [--bands 2,10,30,60] [--out FILE.json]
//   [--frames-csv FILE.csv]
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "command_registry.hpp"
#include "isim/base/atomic_file.hpp"
#include "isim/perception/detection_eval.hpp"

namespace {

struct DetectionOptions {
  isim::perception::DetectionEvalOptions eval;
  std::string out, frames_csv;
};

isim::cli::Registrar reg{
    "detection",
    "Detection quality of a scenario's sensor.detector (hsv or onnx) on a dataset folder: precision, recall, "
    "AP@0.5 and centre error by distance band, cost per frame. Each frame is searched as the scenario's sensor "
    "searches one without a track (the whole frame, or with sensor.tracker on the windows of its search.acquire: "
    "native-resolution tiles, and the whole frame too for tiles_and_full), its colour check applied",
    [](CLI::App* app) {
      auto o = std::make_shared<DetectionOptions>();
      app->add_option("dataset", o->eval.dataset_dir, "Folder written by `interceptsim dataset`")->required();
      app->add_option("scenario", o->eval.scenario_path,
                      "Scenario YAML whose sensor.detector is evaluated (its sensor.source must be render)")
          ->required();
      app->add_option("--split", o->eval.split, "Frames to evaluate")
          ->capture_default_str()
          ->check(CLI::IsMember({"val", "train", "all"}));
      app->add_option("--bands", o->eval.bands_m, "Distance band edges, m, increasing")->delimiter(',')->capture_default_str();
      app->add_option("--out", o->out, "Also write the figures to this JSON file");
      app->add_option("--frames-csv", o->frames_csv,
                      "Also write each frame's outcome to this CSV file (file, distance_m, view: scored, empty, "
                      "cut_by_border or hidden, detected, true_positive, confidence, iou, centre_error_px, then "
                      "the best detection's box box_u_min..box_v_max and the label's label_u_min..label_v_max, "
                      "px; a cell is empty where there is no detection or label)");
      return [o]() -> int {
        const isim::perception::DetectionQuality q = isim::perception::EvaluateDetector(o->eval);
        std::printf("%s on %d frames of %s (%s), %.2f ms per frame\n", q.detector.c_str(), q.frames,
                    o->eval.dataset_dir.c_str(), o->eval.split.c_str(), q.ms_per_frame);
        std::printf("%-12s %8s %8s %9s %7s %7s %10s\n", "band (m)", "balloons", "detects", "precision", "recall",
                    "AP@0.5", "centre px");
        for (const auto& b : q.bands) {
          char band[32];
          if (std::isfinite(b.hi_m)) std::snprintf(band, sizeof band, "%g-%g", b.lo_m, b.hi_m);
          else std::snprintf(band, sizeof band, "all");
          std::printf("%-12s %8d %8d %9.3f %7.3f %7.3f %10.2f\n", band, b.labelled, b.detections, b.precision,
                      b.recall, b.ap50, b.centre_error_px);
        }
        std::printf("%s; false detections on the frames with no balloon visible: %d\n",
                    isim::perception::DescribeFrames(o->eval.split, q.counts).c_str(), q.empty_false_positives);
        if (!o->out.empty()) isim::WriteFileAtomic(o->out, isim::perception::ToJson(q).dump(2) + "\n");
        if (!o->frames_csv.empty()) isim::WriteFileAtomic(o->frames_csv, isim::perception::PerFrameCsv(q));
        return 0;
      };
    }};

}  // namespace
