#include "isim/render/onnx_detector.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>

#include <opencv2/imgproc.hpp>

#include "isim/base/errors.hpp"

namespace isim::render {

namespace {

// "[1 x 5 x 3]" for an N-d Mat.
std::string ShapeText(const cv::Mat& m) {
  std::string s = "[";
  for (int i = 0; i < m.dims; ++i) s += (i ? " x " : "") + std::to_string(m.size[i]);
  return s + "]";
}

[[noreturn]] void ShapeMismatch(const cv::Mat& m, const char* layout, const char* expected) {
  throw InputError("output tensor " + ShapeText(m) + " does not fit layout '" + layout +
                   "' (expected " + expected + ")");
}

void CheckFloat(const cv::Mat& m) {
  if (m.depth() != CV_32F || !m.isContinuous() || m.channels() != 1)
    throw InputError("output tensor is not a continuous single-channel float tensor");
}

ScoredBox FromCentre(float cx, float cy, float w, float h, double score) {
  ScoredBox b;
  b.box_in_px = {cx - 0.5 * w, cy - 0.5 * h, cx + 0.5 * w, cy + 0.5 * h};
  b.score = score;
  return b;
}

// The reason cv::dnn gave, without its file/line prefix.
std::string CvReason(const cv::Exception& e) {
  return e.err + (e.func.empty() ? "" : " in " + e.func);
}

// A zero 1 x 3 x H x W input.
cv::Mat ZeroBlob(int w, int h) {
  const int shape[] = {1, 3, h, w};
  return cv::Mat(4, shape, CV_32F, cv::Scalar(0.0));
}

cv::dnn::Net LoadNet(const std::string& path) {
  cv::dnn::Net net;
  try {
    net = cv::dnn::readNetFromONNX(path);
  } catch (const cv::Exception& e) {
    throw InputError(path + ": cv::dnn cannot read it as an ONNX model (" + CvReason(e) + ")");
  }
  if (net.empty()) throw InputError(path + ": cv::dnn read an empty network");
  net.setPreferableBackend(cv::dnn::DNN_BACKEND_OPENCV);
  net.setPreferableTarget(cv::dnn::DNN_TARGET_CPU);
  return net;
}

// One forward pass; the network's refusal of the input becomes InputError naming the file.
cv::Mat Forward(cv::dnn::Net* net, const cv::Mat& blob, const std::string& path) {
  const int w = blob.size[3], h = blob.size[2];
  try {
    net->setInput(blob);
    return net->forward();
  } catch (const cv::Exception& e) {
    throw InputError(path + ": the network rejects input size " + std::to_string(w) + "x" +
                     std::to_string(h) + " (cv::dnn: " + CvReason(e) + ")");
  }
}

// The decoded survivors of one output tensor, a layout mismatch named after the file.
std::vector<ScoredBox> DecodeOf(const cv::Mat& out, const DetectorConfig& c, const std::string& path) {
  try {
    return SuppressOverlaps(DecodeOutput(out, c.layout, c.conf), c.conf, c.nms_iou);
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  }
}

}  // namespace

LetterboxGeometry ComputeLetterbox(int w, int h, int W, int H) {
  if (w <= 0 || h <= 0 || W <= 0 || H <= 0)
    throw InvariantError("ComputeLetterbox: frame and input sizes must be positive");
  LetterboxGeometry g;
  g.r = std::min(static_cast<double>(W) / w, static_cast<double>(H) / h);
  g.resized_w_px = std::clamp(static_cast<int>(std::lround(w * g.r)), 1, W);
  g.resized_h_px = std::clamp(static_cast<int>(std::lround(h * g.r)), 1, H);
  g.pad_left_px = (W - g.resized_w_px) / 2;
  g.pad_top_px = (H - g.resized_h_px) / 2;
  g.sx = static_cast<double>(g.resized_w_px) / w;
  g.sy = static_cast<double>(g.resized_h_px) / h;
  g.frame_w_px = w;
  g.frame_h_px = h;
  return g;
}

cv::Mat LetterboxImage(const cv::Mat& image, int W, int H, LetterboxGeometry* geometry) {
  if (image.type() != CV_8UC3 && image.type() != CV_8UC4)
    throw InvariantError("LetterboxImage: expected an 8-bit BGR or BGRA image");
  const LetterboxGeometry g = ComputeLetterbox(image.cols, image.rows, W, H);
  // Resize first (fewer pixels to convert), then drop alpha, then pad with grey.
  cv::Mat resized, bgr, out;
  cv::resize(image, resized, cv::Size(g.resized_w_px, g.resized_h_px), 0, 0, cv::INTER_LINEAR);
  if (resized.channels() == 4)
    cv::cvtColor(resized, bgr, cv::COLOR_BGRA2BGR);
  else
    bgr = resized;
  cv::copyMakeBorder(bgr, out, g.pad_top_px, H - g.resized_h_px - g.pad_top_px, g.pad_left_px,
                     W - g.resized_w_px - g.pad_left_px, cv::BORDER_CONSTANT,
                     cv::Scalar(114, 114, 114));
  if (geometry != nullptr) *geometry = g;
  return out;
}

std::vector<ScoredBox> DecodeYolov5(const cv::Mat& out, double conf) {
  if (out.dims != 3 || out.size[0] != 1 || out.size[2] < 6)
    ShapeMismatch(out, "yolov5", "[1, N, 5 + C] with C >= 1");
  CheckFloat(out);
  const int n = out.size[1], stride = out.size[2];
  std::vector<ScoredBox> boxes;
  for (int i = 0; i < n; ++i) {
    const float* row = out.ptr<float>() + static_cast<std::size_t>(i) * stride;
    // Class 0 must be the best class; ties go to it.
    const float* best = std::max_element(row + 5, row + stride);
    if (*best > row[5]) continue;
    const double score = static_cast<double>(row[4]) * row[5];
    if (score > conf) boxes.push_back(FromCentre(row[0], row[1], row[2], row[3], score));
  }
  return boxes;
}

std::vector<ScoredBox> DecodeYolov8(const cv::Mat& out, double conf) {
  if (out.dims != 3 || out.size[0] != 1 || out.size[1] < 5)
    ShapeMismatch(out, "yolov8", "[1, 4 + C, N] with C >= 1");
  CheckFloat(out);
  const int n = out.size[2];
  const float* p = out.ptr<float>();
  // Channel c of candidate i is at p[c n + i].
  std::vector<ScoredBox> boxes;
  for (int i = 0; i < n; ++i) {
    const double score = p[4 * n + i];
    if (score > conf) boxes.push_back(FromCentre(p[i], p[n + i], p[2 * n + i], p[3 * n + i], score));
  }
  return boxes;
}

std::vector<ScoredBox> DecodeBoxes(const cv::Mat& out, double conf) {
  const bool flat = out.dims == 2 && out.size[1] == 6;
  const bool batched = out.dims == 3 && out.size[0] == 1 && out.size[2] == 6;
  if (!flat && !batched) ShapeMismatch(out, "boxes", "[1, N, 6] or [N, 6]");
  CheckFloat(out);
  const int n = flat ? out.size[0] : out.size[1];
  std::vector<ScoredBox> boxes;
  for (int i = 0; i < n; ++i) {
    const float* row = out.ptr<float>() + static_cast<std::size_t>(i) * 6;
    if (std::lround(row[5]) != 0 || !(row[4] > conf)) continue;
    ScoredBox b;
    b.box_in_px = {row[0], row[1], row[2], row[3]};
    b.score = row[4];
    boxes.push_back(b);
  }
  return boxes;
}

std::vector<ScoredBox> DecodeOutput(const cv::Mat& out, const std::string& layout, double conf) {
  if (layout == "yolov5") return DecodeYolov5(out, conf);
  if (layout == "yolov8") return DecodeYolov8(out, conf);
  if (layout == "boxes") return DecodeBoxes(out, conf);
  throw InputError("unknown detector layout '" + layout + "'");
}

std::vector<ScoredBox> SuppressOverlaps(const std::vector<ScoredBox>& boxes, double conf,
                                        double nms_iou) {
  std::vector<cv::Rect2d> rects;
  std::vector<float> scores;
  for (const ScoredBox& b : boxes) {
    rects.emplace_back(b.box_in_px(0), b.box_in_px(1), b.box_in_px(2) - b.box_in_px(0),
                       b.box_in_px(3) - b.box_in_px(1));
    scores.push_back(static_cast<float>(b.score));
  }
  std::vector<int> keep;
  cv::dnn::NMSBoxes(rects, scores, static_cast<float>(conf), static_cast<float>(nms_iou), keep);
  std::vector<ScoredBox> out;
  for (int i : keep) out.push_back(boxes[i]);
  // NMSBoxes returns best first already; a stable sort makes that a stated guarantee.
  std::stable_sort(out.begin(), out.end(),
                   [](const ScoredBox& a, const ScoredBox& b) { return a.score > b.score; });
  return out;
}

Eigen::Vector4d InputBoxToFrame(const Eigen::Vector4d& b, const LetterboxGeometry& g) {
  const double x_max = g.frame_w_px - 0.5, y_max = g.frame_h_px - 0.5;
  auto u = [&](double x) { return std::clamp((x - g.pad_left_px) / g.sx - 0.5, -0.5, x_max); };
  auto v = [&](double y) { return std::clamp((y - g.pad_top_px) / g.sy - 0.5, -0.5, y_max); };
  return {u(b(0)), v(b(1)), u(b(2)), v(b(3))};
}

std::vector<Detection> FrameDetections(const std::vector<ScoredBox>& survivors,
                                       const LetterboxGeometry& g, int max_count) {
  std::vector<Detection> out;
  for (const ScoredBox& b : survivors) {
    if (static_cast<int>(out.size()) >= max_count) break;
    // A box wholly in the padding has no area left in the frame: not a detection.
    const Eigen::Vector4d box = InputBoxToFrame(b.box_in_px, g);
    const double area = (box(2) - box(0)) * (box(3) - box(1));
    if (!(box(2) > box(0) && box(3) > box(1))) continue;
    Detection d;
    d.detected = true;
    d.bbox_px = box;
    d.centre_px = {0.5 * (box(0) + box(2)), 0.5 * (box(1) + box(3))};
    d.area_px2 = area;
    d.confidence = std::clamp(b.score, 0.0, 1.0);
    out.push_back(d);
  }
  return out;
}

Detection BestDetection(const std::vector<ScoredBox>& survivors, const LetterboxGeometry& g) {
  const std::vector<Detection> best = FrameDetections(survivors, g, 1);
  return best.empty() ? Detection{} : best.front();
}

void CheckOnnxModel(const std::string& path, int w, int h, const std::string& layout) {
  using Key = std::tuple<std::string, int, int, std::string>;
  static std::mutex mutex;
  static std::map<Key, std::string> verdicts;  // "" = fine, else the InputError message
  const Key key{path, w, h, layout};
  std::string verdict;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    const auto it = verdicts.find(key);
    if (it != verdicts.end()) {
      if (it->second.empty()) return;
      throw InputError(it->second);
    }
  }
  // Checked outside the lock (a forward pass of a real model takes a while).
  try {
    cv::dnn::Net net = LoadNet(path);
    DetectorConfig c;
    c.layout = layout;
    (void)DecodeOf(Forward(&net, ZeroBlob(w, h), path), c, path);
  } catch (const InputError& e) {
    verdict = e.what();
  }
  {
    const std::lock_guard<std::mutex> lock(mutex);
    verdicts.emplace(key, verdict);
  }
  if (!verdict.empty()) throw InputError(verdict);
}

OnnxDetector::OnnxDetector(const std::string& model_path, const DetectorConfig& config)
    : path_(model_path), config_(config) {
  ValidateDetectorConfig(config_);
  net_ = LoadNet(path_);
}

std::vector<ScoredBox> OnnxDetector::Survivors(const cv::Mat& image, LetterboxGeometry* g) {
  const cv::Mat input = LetterboxImage(image, config_.input_size[0], config_.input_size[1], g);
  cv::dnn::blobFromImage(input, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), /*swapRB=*/true,
                         /*crop=*/false, CV_32F);
  return DecodeOf(Forward(&net_, blob_, path_), config_, path_);
}

Detection OnnxDetector::Detect(const cv::Mat& image) {
  LetterboxGeometry g;
  const std::vector<ScoredBox> survivors = Survivors(image, &g);
  return BestDetection(survivors, g);
}

std::vector<Detection> OnnxDetector::DetectAll(const cv::Mat& image, int max_count) {
  LetterboxGeometry g;
  const std::vector<ScoredBox> survivors = Survivors(image, &g);
  return FrameDetections(survivors, g, max_count);
}

}  // namespace isim::render
