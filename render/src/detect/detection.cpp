#include "isim/render/detection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/imgproc.hpp>

#include "isim/base/errors.hpp"

namespace isim::render {

void ValidateDetectorConfig(const DetectorConfig& c) {
  if (c.close_kernel_px < 1 || c.close_kernel_px % 2 == 0)
    throw FieldError("detector.close_kernel_px", "must be an odd number >= 1");
  if (c.open_kernel_px < 1 || c.open_kernel_px % 2 == 0)
    throw FieldError("detector.open_kernel_px", "must be an odd number >= 1");
  if (!(c.hue_max_deg >= 0.0 && c.hue_max_deg < 60.0))
    throw FieldError("detector.hue_max_deg", "must be in [0, 60)");
  if (!(c.hue_min_deg > 300.0 && c.hue_min_deg <= 360.0))
    throw FieldError("detector.hue_min_deg", "must be in (300, 360]");
  if (c.type != "hsv" && c.type != "onnx")
    throw FieldError("detector.type", "expected 'hsv' or 'onnx', got '" + c.type + "'");
  if (c.type != "onnx") return;
  if (c.model.empty()) throw FieldError("detector.model", "missing: the detector network file (ONNX)");
  if (c.input_size.size() != 2 || c.input_size[0] < 1 || c.input_size[1] < 1)
    throw FieldError("detector.input_size", "expected [W, H], two positive whole numbers of pixels");
  if (c.layout != "yolov5" && c.layout != "yolov8" && c.layout != "boxes")
    throw FieldError("detector.layout", "expected 'yolov5', 'yolov8' or 'boxes', got '" + c.layout + "'");
}

void DrawDetectionOverlay(cv::Mat* bgr, const Detection& d, const Intrinsics& K) {
  const cv::Scalar white(255, 255, 255), green(40, 230, 40), yellow(0, 230, 255);
  constexpr int kShift = 4;
  auto P = [](double u, double v) {
    return cv::Point(static_cast<int>(std::lround(u * (1 << kShift))),
                     static_cast<int>(std::lround(v * (1 << kShift))));
  };
  // Crosshair at the principal point.
  const double cx = K.cx_px, cy = K.cy_px, arm = 0.04 * K.width_px, gap = 0.01 * K.width_px;
  cv::line(*bgr, P(cx - arm, cy), P(cx - gap, cy), white, 1, cv::LINE_AA, kShift);
  cv::line(*bgr, P(cx + gap, cy), P(cx + arm, cy), white, 1, cv::LINE_AA, kShift);
  cv::line(*bgr, P(cx, cy - arm), P(cx, cy - gap), white, 1, cv::LINE_AA, kShift);
  cv::line(*bgr, P(cx, cy + gap), P(cx, cy + arm), white, 1, cv::LINE_AA, kShift);
  char text[128];
  if (d.detected) {
    // Box (at least 20 px so a far balloon stays visible); the centre is marked by four ticks
    // pointing at it from outside the blob, plus a dot on big blobs, so the blob stays visible.
    const double blob_w = 0.5 * (d.bbox_px(2) - d.bbox_px(0));
    const double blob_h = 0.5 * (d.bbox_px(3) - d.bbox_px(1));
    const double half_w = std::max(10.0, blob_w + 8.0), half_h = std::max(10.0, blob_h + 8.0);
    const double mu = 0.5 * (d.bbox_px(0) + d.bbox_px(2)), mv = 0.5 * (d.bbox_px(1) + d.bbox_px(3));
    cv::rectangle(*bgr, P(mu - half_w, mv - half_h), P(mu + half_w, mv + half_h), green, 1,
                  cv::LINE_AA, kShift);
    const double u = d.centre_px.x(), v = d.centre_px.y();
    const double gu = blob_w + 1.0, gv = blob_h + 1.0;
    cv::line(*bgr, P(u - gu - 5, v), P(u - gu, v), yellow, 1, cv::LINE_AA, kShift);
    cv::line(*bgr, P(u + gu, v), P(u + gu + 5, v), yellow, 1, cv::LINE_AA, kShift);
    cv::line(*bgr, P(u, v - gv - 5), P(u, v - gv), yellow, 1, cv::LINE_AA, kShift);
    cv::line(*bgr, P(u, v + gv), P(u, v + gv + 5), yellow, 1, cv::LINE_AA, kShift);
    if (blob_w > 6.0) cv::circle(*bgr, P(u, v), 2 << kShift, yellow, cv::FILLED, cv::LINE_AA, kShift);
    std::snprintf(text, sizeof(text), "target (%.1f, %.1f) px  area %.0f px2  conf %.2f", u, v,
                  d.area_px2, d.confidence);
    cv::putText(*bgr, text, cv::Point(static_cast<int>(mu + half_w + 6), static_cast<int>(mv)),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, green, 1, cv::LINE_AA);
  } else {
    std::snprintf(text, sizeof(text), "no detection");
    cv::putText(*bgr, text, cv::Point(12, 24), cv::FONT_HERSHEY_SIMPLEX, 0.6, yellow, 1,
                cv::LINE_AA);
  }
}

}  // namespace isim::render
