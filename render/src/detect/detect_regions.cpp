#include "isim/render/detect_regions.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

#include "isim/base/errors.hpp"

namespace isim::render {

namespace {

double Iou(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
  const double iw = std::min(a(2), b(2)) - std::max(a(0), b(0));
  const double ih = std::min(a(3), b(3)) - std::max(a(1), b(1));
  if (!(iw > 0.0 && ih > 0.0)) return 0.0;
  const double inter = iw * ih;
  const double area_a = (a(2) - a(0)) * (a(3) - a(1)), area_b = (b(2) - b(0)) * (b(3) - b(1));
  return inter / (area_a + area_b - inter);
}

// Window origins along one axis: tiles of n px over a side of `side` px, overlap >= `overlap`.
std::vector<int> Origins(int side, int n, double overlap) {
  if (n >= side) return {0};
  const int stride = std::max(1, static_cast<int>(std::floor(n * (1.0 - overlap))));
  std::vector<int> o;
  for (int x = 0; x + n < side; x += stride) o.push_back(x);
  o.push_back(side - n);  // flush with the far edge
  return o;
}

}  // namespace

cv::Rect WindowAround(const Eigen::Vector2d& c, int w, int h, int frame_w, int frame_h) {
  w = std::clamp(w, 1, frame_w);
  h = std::clamp(h, 1, frame_h);
  // Pixel i spans [i - 0.5, i + 0.5): a window from x0 has its centre at x0 + (w - 1) / 2.
  auto origin = [](double centre, int n, int side) {
    const double x0 = std::isfinite(centre) ? std::round(centre - 0.5 * (n - 1)) : 0.0;
    return static_cast<int>(std::clamp(x0, 0.0, static_cast<double>(side - n)));
  };
  return {origin(c.x(), w, frame_w), origin(c.y(), h, frame_h), w, h};
}

std::vector<cv::Rect> TileGrid(int frame_w, int frame_h, int w, int h, double overlap) {
  w = std::clamp(w, 1, frame_w);
  h = std::clamp(h, 1, frame_h);
  std::vector<cv::Rect> tiles;
  for (int y : Origins(frame_h, h, overlap))
    for (int x : Origins(frame_w, w, overlap)) tiles.emplace_back(x, y, w, h);
  return tiles;
}

namespace {

void CheckWindow(const cv::Mat& frame, const cv::Rect& window, const char* who) {
  if ((window & cv::Rect(0, 0, frame.cols, frame.rows)) != window || window.empty())
    throw InvariantError(std::string(who) + ": the window must lie inside the frame");
}

void ShiftToFrame(const cv::Rect& window, Detection* d) {
  const Eigen::Vector2d shift(window.x, window.y);
  d->centre_px += shift;
  d->bbox_px += Eigen::Vector4d(shift.x(), shift.y(), shift.x(), shift.y());
}

}  // namespace

Detection DetectInWindow(TargetDetector* detector, const cv::Mat& frame, const cv::Rect& window) {
  CheckWindow(frame, window, "DetectInWindow");
  // A copy: detectors may assume continuous images.
  Detection d = detector->Detect(frame(window).clone());
  if (d.detected) ShiftToFrame(window, &d);
  return d;
}

std::vector<Detection> DetectAllInWindow(TargetDetector* detector, const cv::Mat& frame,
                                         const cv::Rect& window, int max_count) {
  CheckWindow(frame, window, "DetectAllInWindow");
  std::vector<Detection> ds = detector->DetectAll(frame(window).clone(), max_count);
  for (Detection& d : ds) ShiftToFrame(window, &d);
  return ds;
}

bool CutByWindow(const Eigen::Vector4d& box, const cv::Rect& window, const cv::Size& frame) {
  // Pixel i spans [i - 0.5, i + 0.5): the window's edges, continuous. An edge on the frame's
  // edge cuts nothing the whole frame would not cut too.
  constexpr double kMarginPx = 1.0;
  const double left = window.x - 0.5, top = window.y - 0.5;
  const double right = window.x + window.width - 0.5, bottom = window.y + window.height - 0.5;
  return (window.x > 0 && box(0) < left + kMarginPx) || (window.y > 0 && box(1) < top + kMarginPx) ||
         (window.x + window.width < frame.width && box(2) > right - kMarginPx) ||
         (window.y + window.height < frame.height && box(3) > bottom - kMarginPx);
}

std::vector<Detection> MergeWindowDetections(std::vector<WindowDetection> found, const cv::Size& frame,
                                             double nms_iou) {
  found.erase(std::remove_if(found.begin(), found.end(), [](const WindowDetection& w) { return !w.d.detected; }),
              found.end());
  std::stable_sort(found.begin(), found.end(),
                   [](const WindowDetection& a, const WindowDetection& b) { return a.d.confidence > b.d.confidence; });
  // Greedy NMS groups the boxes: each is the group of the first kept box it overlaps, by IoU or,
  // of a size within 4x, by holding its centre (a few-pixel balloon's boxes from two scales can
  // be 2 px apart: IoU 0.3 and the same balloon; a balloon before a red roof is not the roof).
  auto area = [](const Eigen::Vector4d& b) { return std::max(0.0, b(2) - b(0)) * std::max(0.0, b(3) - b(1)); };
  auto holds = [&](const Eigen::Vector4d& box, const Eigen::Vector2d& c, const Eigen::Vector4d& other) {
    const double a = area(box), b = area(other);
    return c.x() >= box(0) && c.x() <= box(2) && c.y() >= box(1) && c.y() <= box(3) && 4.0 * std::min(a, b) >= std::max(a, b);
  };
  std::vector<std::vector<const WindowDetection*>> groups;
  for (const WindowDetection& w : found) {
    auto g = std::find_if(groups.begin(), groups.end(), [&](const auto& members) {
      const Detection& lead = members.front()->d;
      return Iou(lead.bbox_px, w.d.bbox_px) > nms_iou || holds(lead.bbox_px, w.d.centre_px, w.d.bbox_px) ||
             holds(w.d.bbox_px, lead.centre_px, lead.bbox_px);
    });
    if (g == groups.end()) groups.push_back({&w});
    else g->push_back(&w);
  }
  // Each group's detection: one its window does not cut, then the finest (smallest) window, then
  // the most confident.
  std::vector<Detection> merged;
  for (const auto& members : groups) {
    const WindowDetection* best = members.front();
    auto key = [&](const WindowDetection* w) {
      return std::make_tuple(CutByWindow(w->d.bbox_px, w->window, frame), w->window.area());
    };
    for (const WindowDetection* w : members)
      if (key(w) < key(best)) best = w;
    merged.push_back(best->d);
  }
  return merged;
}

Detection DetectTiled(TargetDetector* detector, const cv::Mat& frame,
                      const std::vector<cv::Rect>& tiles, double nms_iou) {
  std::vector<WindowDetection> found;
  for (const cv::Rect& t : tiles) found.push_back({DetectInWindow(detector, frame, t), t});
  const std::vector<Detection> kept = MergeWindowDetections(std::move(found), frame.size(), nms_iou);
  return kept.empty() ? Detection{} : kept.front();
}

std::vector<Detection> DetectAllTiled(TargetDetector* detector, const cv::Mat& frame,
                                      const std::vector<cv::Rect>& tiles, double nms_iou,
                                      int max_count) {
  std::vector<WindowDetection> found;
  for (const cv::Rect& t : tiles)
    for (const Detection& d : DetectAllInWindow(detector, frame, t, max_count)) found.push_back({d, t});
  std::vector<Detection> kept = MergeWindowDetections(std::move(found), frame.size(), nms_iou);
  if (static_cast<int>(kept.size()) > max_count) kept.resize(max_count);
  return kept;
}

}  // namespace isim::render
