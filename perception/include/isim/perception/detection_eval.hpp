// Detection quality of a scenario's detector (sensor.detector: hsv or onnx) on a dataset written
// by `interceptsim dataset` (dataset.hpp): `interceptsim detection DATASET SCENARIO.yaml`.
//
// Each frame gives the detector's best detection (what the loop's policy would see), searched for
// as the scenario's sensor searches a frame without a track: the whole frame, or with
// sensor.tracker on the windows of its search.acquire ("tiles": native-resolution tiles,
// "tiles_and_full": those and the whole frame) merged by NMS (AcquisitionWindows, sensor.hpp);
// with sensor.detector.colour_check on, its boxes checked. It is a true
// positive when its box overlaps the labelled box with IoU >= 0.5; any other detection is a
// false positive (on a frame with a labelled balloon it is also a miss). A frame belongs to the
// distance band of its balloon (camera to balloon centre, frames.csv's distance_m); frames with
// no balloon visible are counted apart (false positives on them), and frames whose balloon shows
// too little to be labelled (cut by the border or hidden below the label threshold) are left
// out: a detection there is neither right nor wrong. The three kinds are frame_counts.hpp's, the
// same `interceptsim dataset` reports. The scenario must render its frames (sensor.source:
// render): an oracle sensor runs no detector. Per band:
//   precision = TP / detections, recall = TP / labelled balloons,
//   centre error = mean |detection centre - label centre| over the TPs, pixels,
//   AP@0.5 = the area under the precision-recall curve of the band's detections ranked by
//            confidence (all-point interpolation, as PASCAL VOC 2010+ and COCO),
//   and the detector's cost per frame (ms, the mean wall time of Detect on one thread).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "isim/perception/frame_counts.hpp"

namespace isim::perception {

struct DetectionEvalOptions {
  std::string dataset_dir;
  std::string scenario_path;                 // its sensor.detector is evaluated
  std::string split = "val";                 // val | train | all
  std::vector<double> bands_m = {2, 10, 30, 60};  // band edges, m, increasing
};

struct BandQuality {
  double lo_m = 0.0, hi_m = 0.0;
  int frames = 0, labelled = 0, detections = 0, true_positives = 0;
  double precision = 0.0, recall = 0.0, ap50 = 0.0;
  double centre_error_px = 0.0;              // mean over the TPs (NaN when none)
};

// One frame's outcome, in frames.csv's order (DetectionQuality::per_frame).
struct FrameResult {
  std::string file;                          // the image, relative to the dataset folder
  double distance_m = 0.0;                   // frames.csv's distance_m
  std::string view;                          // scored | empty (no balloon visible) | cut_by_border | hidden
  bool detected = false, true_positive = false;
  double confidence = 0.0;                   // the best detection's (0 when none)
  double iou = 0.0;                          // of the best detection's box with the label (0 when either is missing)
  double centre_error_px = 0.0;              // |detection centre - label centre| (NaN when either is missing)
  // The best detection's box and the label's, [u_min, v_min, u_max, v_max] px (NaN when missing).
  std::array<double, 4> box_px{}, label_px{};
};

struct DetectionQuality {
  std::string detector;                      // "hsv" or "onnx:<model>"
  int frames = 0;
  std::vector<FrameResult> per_frame;        // every frame of the split
  std::vector<BandQuality> bands;            // the bands, then one over all labelled frames
  FrameCounts counts;                        // the split's frames by what they show of the balloon
  int empty_false_positives = 0;             // detections on the frames with no balloon visible
  double ms_per_frame = 0.0;
};

// Throws InputError for a missing or malformed dataset (naming the file) or scenario, a scenario
// whose sensor.source is not render, bands not increasing, an unknown split.
DetectionQuality EvaluateDetector(const DetectionEvalOptions& options);

// The figures as JSON; the frame counts as empty_frames (no balloon visible), ignored_frames
// (left out) and its parts ignored_cut_by_border and ignored_hidden.
nlohmann::json ToJson(const DetectionQuality& q);

// per_frame as CSV: file,distance_m,view,detected,true_positive,confidence,iou,centre_error_px,
// then box_u_min..box_v_max and label_u_min..label_v_max (empty when missing).
std::string PerFrameCsv(const DetectionQuality& q);

// Area under the precision-recall curve of detections (confidence, is_true_positive) against
// `positives` labelled objects, all-point interpolation; 0 when positives == 0.
double AveragePrecision(std::vector<std::pair<double, bool>> detections, int positives);

}  // namespace isim::perception
