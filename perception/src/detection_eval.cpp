#include "isim/perception/detection_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>
#include "isim/render/image_files.hpp"

#include "isim/base/errors.hpp"
#include "isim/perception/frame_counts.hpp"
#include "isim/render/detect_regions.hpp"
#include "isim/render/sensor.hpp"
#include "isim/render/target_detector.hpp"
#include "isim/scenarios/scenario_file.hpp"

namespace isim::perception {

namespace fs = std::filesystem;

namespace {

struct LabelledFrame {
  std::string split, file;
  bool labelled = false;
  double visible_fraction = 0.0, in_image_fraction = 0.0, unoccluded_fraction = 0.0;
  double distance_m = 0.0;
  Eigen::Vector4d box = Eigen::Vector4d::Zero();
};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

std::vector<LabelledFrame> ReadFramesCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read (is this a folder written by `interceptsim dataset`?)");
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty");
  const std::vector<std::string> header = SplitCsv(line);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* need : {"split", "file", "labelled", "visible_fraction", "in_image_fraction", "unoccluded_fraction",
                           "distance_m", "u_min_px", "v_min_px", "u_max_px", "v_max_px"})
    if (!col.count(need)) throw InputError(path + ": no column '" + need + "'");
  std::vector<LabelledFrame> frames;
  for (int row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> c = SplitCsv(line);
    if (c.size() != header.size())
      throw InputError(path + ":" + std::to_string(row) + ": " + std::to_string(c.size()) + " cells, the header has " +
                       std::to_string(header.size()));
    LabelledFrame f;
    try {
      f.split = c[col["split"]];
      f.file = c[col["file"]];
      f.labelled = std::stoi(c[col["labelled"]]) != 0;
      f.visible_fraction = std::stod(c[col["visible_fraction"]]);
      f.in_image_fraction = std::stod(c[col["in_image_fraction"]]);
      f.unoccluded_fraction = std::stod(c[col["unoccluded_fraction"]]);
      f.distance_m = std::stod(c[col["distance_m"]]);
      f.box << std::stod(c[col["u_min_px"]]), std::stod(c[col["v_min_px"]]), std::stod(c[col["u_max_px"]]),
          std::stod(c[col["v_max_px"]]);
    } catch (const std::exception&) {
      throw InputError(path + ":" + std::to_string(row) + ": not a number where one is expected");
    }
    frames.push_back(f);
  }
  return frames;
}

double Iou(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const double w = std::min(a(2), b(2)) - std::max(a(0), b(0));
  const double h = std::min(a(3), b(3)) - std::max(a(1), b(1));
  if (w <= 0.0 || h <= 0.0) return 0.0;
  const double inter = w * h;
  const double uni = (a(2) - a(0)) * (a(3) - a(1)) + (b(2) - b(0)) * (b(3) - b(1)) - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

struct Scored {
  double distance_m;
  bool labelled, detected, tp;
  double confidence, centre_error_px;
};

BandQuality Summarise(const std::vector<Scored>& frames, double lo, double hi) {
  BandQuality b;
  b.lo_m = lo;
  b.hi_m = hi;
  std::vector<std::pair<double, bool>> ranked;
  double err = 0.0;
  for (const Scored& s : frames) {
    if (!s.labelled || s.distance_m < lo || s.distance_m >= hi) continue;
    ++b.frames;
    ++b.labelled;
    if (s.detected) {
      ++b.detections;
      ranked.emplace_back(s.confidence, s.tp);
    }
    if (s.tp) {
      ++b.true_positives;
      err += s.centre_error_px;
    }
  }
  b.precision = b.detections > 0 ? double(b.true_positives) / b.detections : 0.0;
  b.recall = b.labelled > 0 ? double(b.true_positives) / b.labelled : 0.0;
  b.centre_error_px = b.true_positives > 0 ? err / b.true_positives : std::numeric_limits<double>::quiet_NaN();
  b.ap50 = AveragePrecision(ranked, b.labelled);
  return b;
}

}  // namespace

double AveragePrecision(std::vector<std::pair<double, bool>> d, int positives) {
  if (positives <= 0) return 0.0;
  std::stable_sort(d.begin(), d.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> precision, recall;
  int tp = 0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    tp += d[i].second;
    precision.push_back(double(tp) / double(i + 1));
    recall.push_back(double(tp) / positives);
  }
  // Precision envelope from the right, then the area under the step curve.
  for (int i = static_cast<int>(precision.size()) - 2; i >= 0; --i) precision[i] = std::max(precision[i], precision[i + 1]);
  double ap = 0.0, r_prev = 0.0;
  for (std::size_t i = 0; i < d.size(); ++i) {
    ap += (recall[i] - r_prev) * precision[i];
    r_prev = recall[i];
  }
  return ap;
}

DetectionQuality EvaluateDetector(const DetectionEvalOptions& o) {
  if (o.split != "val" && o.split != "train" && o.split != "all")
    throw InputError("--split: expected val, train or all, got '" + o.split + "'");
  if (o.bands_m.size() < 2) throw InputError("--bands: need at least two edges");
  for (std::size_t i = 1; i < o.bands_m.size(); ++i)
    if (!(o.bands_m[i] > o.bands_m[i - 1])) throw InputError("--bands: edges must increase");
  const scenarios::Scenario s = scenarios::LoadScenario(o.scenario_path);
  if (s.sensor.source != "render")
    throw InputError(o.scenario_path + ": key 'sensor.source': is '" + s.sensor.source +
                     "' (the default), which runs no detector; give a scenario with sensor.source: render and its "
                     "sensor.detector (type hsv or onnx), e.g. scenarios/paper_balloon_15ms_hsv.yaml");
  const std::string dir = fs::path(o.scenario_path).parent_path().string();
  std::unique_ptr<render::TargetDetector> detector = render::CreateDetector(s.sensor.detector, dir);
  const std::vector<LabelledFrame> frames = ReadFramesCsv((fs::path(o.dataset_dir) / "frames.csv").string());

  DetectionQuality q;
  q.detector = s.sensor.detector.type == "onnx" ? "onnx:" + s.sensor.detector.model : s.sensor.detector.type;
  // As the sensor searches a frame without a track (sensor.tracker.search.acquire).
  const std::string& acquire = s.sensor.tracker.search.acquire;
  const bool tiled = s.sensor.tracker.enabled && acquire != "full";
  if (tiled) q.detector += acquire == "tiles" ? " on tiles" : " on tiles and the whole frame";
  if (s.sensor.detector.colour_check.enabled) q.detector += ", colour check";
  std::vector<Scored> scored;
  double seconds = 0.0;
  for (const LabelledFrame& f : frames) {
    if (o.split != "all" && f.split != o.split) continue;
    const std::string path = (fs::path(o.dataset_dir) / f.file).string();
    const cv::Mat image = isim::render::ReadColourImageFile(path);
    if (image.empty()) throw InputError(path + ": cannot read the image");
    const auto t0 = std::chrono::steady_clock::now();
    const render::Detection d =
        tiled ? render::DetectTiled(detector.get(), image,
                                    render::AcquisitionWindows(s.sensor.tracker, s.sensor.detector,
                                                               image.cols, image.rows),
                                    s.sensor.detector.nms_iou)
              : detector->Detect(image);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    Scored sc{f.distance_m, f.labelled, d.detected, false, d.confidence, 0.0};
    FrameResult fr;
    fr.file = f.file;
    fr.distance_m = f.distance_m;
    fr.detected = d.detected;
    fr.confidence = d.detected ? d.confidence : 0.0;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    fr.centre_error_px = nan;
    for (int i = 0; i < 4; ++i) {
      fr.box_px[i] = d.detected ? d.bbox_px(i) : nan;
      fr.label_px[i] = f.labelled ? f.box(i) : nan;
    }
    if (d.detected && f.labelled) {
      fr.iou = Iou(d.bbox_px, f.box);
      sc.tp = fr.iou >= 0.5;
      sc.centre_error_px = (d.centre_px - 0.5 * (f.box.head<2>() + f.box.tail<2>())).norm();
      fr.centre_error_px = sc.centre_error_px;
    }
    const BalloonView view =
        ClassifyBalloonView(f.labelled, f.visible_fraction, f.in_image_fraction, f.unoccluded_fraction);
    fr.view = view == BalloonView::kNone           ? "empty"
              : view == BalloonView::kCutByBorder ? "cut_by_border"
              : view == BalloonView::kHidden      ? "hidden"
                                                  : "scored";
    fr.true_positive = sc.tp && fr.view == "scored";
    q.per_frame.push_back(fr);
    q.counts.Add(view);
    // Left out: a detection there is neither a miss nor a false one.
    if (view == BalloonView::kCutByBorder || view == BalloonView::kHidden) continue;
    if (view == BalloonView::kNone) q.empty_false_positives += d.detected;
    scored.push_back(sc);
  }
  q.frames = q.counts.frames;
  if (scored.empty()) throw InputError(o.dataset_dir + ": no frames in split '" + o.split + "'");
  q.ms_per_frame = 1e3 * seconds / q.frames;
  for (std::size_t i = 1; i < o.bands_m.size(); ++i) q.bands.push_back(Summarise(scored, o.bands_m[i - 1], o.bands_m[i]));
  q.bands.push_back(Summarise(scored, 0.0, std::numeric_limits<double>::infinity()));
  return q;
}

std::string PerFrameCsv(const DetectionQuality& q) {
  std::ostringstream out;
  out << "file,distance_m,view,detected,true_positive,confidence,iou,centre_error_px,box_u_min,box_v_min,box_u_max,"
         "box_v_max,label_u_min,label_v_min,label_u_max,label_v_max\n";
  out.precision(9);
  for (const FrameResult& f : q.per_frame) {
    out << f.file << ',' << f.distance_m << ',' << f.view << ',' << int(f.detected) << ',' << int(f.true_positive)
        << ',' << f.confidence << ',' << f.iou << ',';
    const auto cell = [&out](double v) {
      if (std::isfinite(v)) out << v;
    };
    cell(f.centre_error_px);
    for (const auto* box : {&f.box_px, &f.label_px})
      for (double v : *box) {
        out << ',';
        cell(v);
      }
    out << '\n';
  }
  return out.str();
}

nlohmann::json ToJson(const DetectionQuality& q) {
  nlohmann::json bands = nlohmann::json::array();
  for (const BandQuality& b : q.bands) {
    nlohmann::json j = {{"lo_m", b.lo_m},
                        {"hi_m", std::isfinite(b.hi_m) ? nlohmann::json(b.hi_m) : nlohmann::json(nullptr)},
                        {"labelled", b.labelled},
                        {"detections", b.detections},
                        {"true_positives", b.true_positives},
                        {"precision", b.precision},
                        {"recall", b.recall},
                        {"ap50", b.ap50}};
    j["centre_error_px"] = std::isfinite(b.centre_error_px) ? nlohmann::json(b.centre_error_px) : nlohmann::json(nullptr);
    bands.push_back(j);
  }
  return {{"detector", q.detector},
          {"frames", q.frames},
          {"bands", bands},
          {"empty_frames", q.counts.none},
          {"empty_false_positives", q.empty_false_positives},
          {"ignored_frames", q.counts.left_out()},
          {"ignored_cut_by_border", q.counts.cut_by_border},
          {"ignored_hidden", q.counts.hidden},
          {"ms_per_frame", q.ms_per_frame}};
}

}  // namespace isim::perception
