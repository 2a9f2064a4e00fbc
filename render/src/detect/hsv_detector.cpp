#include "isim/render/hsv_detector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "isim/base/errors.hpp"

namespace isim::render {

namespace {

constexpr int kTile = 16;  // tile edge, pixels: the unit of the "where is red" map

// Thresholds of the HSV test in 8-bit units, precomputed from the config.
struct RedTest {
  int v_min = 0;         // V = max(R, G, B) >= v_min
  float s_min = 0.f;     // (max - min) >= s_min * max
  float h_pos = 0.f;     // G >= B: 60 (G - B) <= hue_max_deg (R - min)
  float h_neg = 0.f;     // G <  B: 60 (B - G) <= (360 - hue_min_deg) (R - min)
  int k = 0;             // prefilter: R - G >= k and R - B >= k for every red pixel

  explicit RedTest(const DetectorConfig& c) {
    v_min = static_cast<int>(std::ceil(c.val_min * 255.0 - 1e-9));
    s_min = static_cast<float>(c.sat_min);
    h_pos = static_cast<float>(c.hue_max_deg / 60.0);
    h_neg = static_cast<float>((360.0 - c.hue_min_deg) / 60.0);
    const double h = std::max(c.hue_max_deg, 360.0 - c.hue_min_deg) / 60.0;
    k = std::max(0, static_cast<int>(std::floor(c.sat_min * v_min * (1.0 - h))) - 1);
  }

  // Exact test (hue near red means max = R; OpenCV takes the R branch on ties too).
  bool operator()(int b, int g, int r) const {
    if (r < v_min || r < g || r < b) return false;
    const int mn = std::min(g, b);
    const float chroma = static_cast<float>(r - mn);
    if (!(chroma > 0.f) || chroma < s_min * static_cast<float>(r)) return false;
    if (g >= b) return static_cast<float>(g - b) <= h_pos * chroma;
    return static_cast<float>(b - g) <= h_neg * chroma;
  }
};

// Writes 255 into `mask` where `image` (N = 3: BGR, N = 4: BGRA, alpha ignored) is red, for
// tile rows [tr0, tr1); sets tiles[ty * tw + tx] for every tile holding a red pixel. Pixels
// already 0 stay untouched elsewhere (the caller keeps the mask zero outside flagged tiles).
template <int N>
void MaskRows(const cv::Mat& image, const RedTest& test, int tr0, int tr1, cv::Mat* mask,
              unsigned char* tiles, int tiles_w) {
  const int W = image.cols;
  for (int y = tr0 * kTile; y < std::min(image.rows, tr1 * kTile); ++y) {
    const uchar* src = image.ptr<uchar>(y);
    uchar* dst = mask->ptr<uchar>(y);
    unsigned char* tile_row = tiles + (y / kTile) * tiles_w;
    int x = 0;
#if CV_SIMD128
    const cv::v_uint8x16 vmin = cv::v_setall_u8(static_cast<uchar>(test.v_min));
    const cv::v_uint8x16 vk = cv::v_setall_u8(static_cast<uchar>(test.k));
    for (; x + 16 <= W; x += 16) {
      cv::v_uint8x16 b, g, r, a;
      if constexpr (N == 3)
        cv::v_load_deinterleave(src + 3 * x, b, g, r);
      else
        cv::v_load_deinterleave(src + 4 * x, b, g, r, a);
      // Saturating differences: R - G >= k and R - B >= k and R >= v_min (a superset).
      const cv::v_uint8x16 cand = (r >= vmin) & ((r - g) >= vk) & ((r - b) >= vk);
      if (!cv::v_check_any(cand)) continue;
      bool any = false;
      for (int i = x; i < x + 16; ++i) {
        if (test(src[N * i], src[N * i + 1], src[N * i + 2])) {
          dst[i] = 255;
          any = true;
        }
      }
      if (any) tile_row[x / kTile] = 1;
    }
#endif
    for (; x < W; ++x) {
      if (test(src[N * x], src[N * x + 1], src[N * x + 2])) {
        dst[x] = 255;
        tile_row[x / kTile] = 1;
      }
    }
  }
}

void MaskRowsOf(const cv::Mat& image, const RedTest& test, int tr0, int tr1, cv::Mat* mask,
                unsigned char* tiles, int tiles_w) {
  if (image.type() == CV_8UC4)
    MaskRows<4>(image, test, tr0, tr1, mask, tiles, tiles_w);
  else
    MaskRows<3>(image, test, tr0, tr1, mask, tiles, tiles_w);
}

void CheckImage(const cv::Mat& image, const char* who) {
  if (image.type() != CV_8UC3 && image.type() != CV_8UC4)
    throw InvariantError(std::string(who) + ": expected an 8-bit BGR or BGRA image");
}

struct Blob {
  double score = -1.0;
  Detection det;
};

// Measures the filled external contours of `roi_mask` (located at `offset` in the image).
void MeasureBlobs(const cv::Mat& roi_mask, const cv::Point& offset, const DetectorConfig& cfg,
                  Blob* best) {
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(roi_mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  for (std::size_t i = 0; i < contours.size(); ++i) {
    const cv::Rect box = cv::boundingRect(contours[i]);
    cv::Mat filled = cv::Mat::zeros(box.size(), CV_8U);
    cv::drawContours(filled, contours, static_cast<int>(i), cv::Scalar(255), cv::FILLED,
                     cv::LINE_8, cv::noArray(), 0, -box.tl());
    const cv::Moments m = cv::moments(filled, true);
    const double area = m.m00;
    if (area < std::max(1.0, cfg.min_area_px2)) continue;
    // Moment ellipse; + 1/12 is each pixel's own second moment (pixels are unit squares).
    const double a = m.mu20 / area + 1.0 / 12, c = m.mu02 / area + 1.0 / 12, b = m.mu11 / area;
    const double mean = 0.5 * (a + c), dev = std::sqrt(0.25 * (a - c) * (a - c) + b * b);
    const double l1 = mean + dev, l2 = std::max(mean - dev, 1e-12);
    const double axis_ratio = std::sqrt(l2 / l1);
    const double fill = area / (4.0 * M_PI * std::sqrt(l1 * l2));
    if (axis_ratio < cfg.min_axis_ratio || fill < cfg.min_fill) continue;
    const double roundness = axis_ratio * std::min(fill, 1.0 / fill);
    const double score = area * roundness * roundness;
    if (score <= best->score) continue;
    best->score = score;
    Detection& d = best->det;
    d.detected = true;
    d.centre_px = {m.m10 / area + box.x + offset.x, m.m01 / area + box.y + offset.y};
    d.bbox_px = {box.x + offset.x - 0.5, box.y + offset.y - 0.5,
                 box.x + offset.x + box.width - 0.5, box.y + offset.y + box.height - 0.5};
    d.area_px2 = area;
    d.confidence = std::clamp(roundness * (1.0 - std::exp(-area / 20.0)), 0.0, 1.0);
  }
}

}  // namespace

cv::Mat RedMask(const cv::Mat& bgr, const DetectorConfig& config) {
  CheckImage(bgr, "RedMask");
  const RedTest test(config);
  cv::Mat mask = cv::Mat::zeros(bgr.size(), CV_8U);
  const int tw = (bgr.cols + kTile - 1) / kTile, th = (bgr.rows + kTile - 1) / kTile;
  std::vector<unsigned char> tiles(static_cast<std::size_t>(tw) * th, 0);
  MaskRowsOf(bgr, test, 0, th, &mask, tiles.data(), tw);
  return mask;
}

cv::Mat ReferenceRedMask(const cv::Mat& bgr, const DetectorConfig& c) {
  // Float HSV (H in degrees, S and V in 0..1) so the thresholds apply without 8-bit rounding.
  cv::Mat f, hsv;
  bgr.convertTo(f, CV_32F, 1.0 / 255.0);
  cv::cvtColor(f, hsv, cv::COLOR_BGR2HSV);
  cv::Mat lo, hi;
  cv::inRange(hsv, cv::Scalar(0.0, c.sat_min, c.val_min - 1e-6), cv::Scalar(c.hue_max_deg, 1.0, 1.0),
              lo);
  cv::inRange(hsv, cv::Scalar(c.hue_min_deg, c.sat_min, c.val_min - 1e-6),
              cv::Scalar(360.0, 1.0, 1.0), hi);
  return lo | hi;
}

RedBalloonDetector::RedBalloonDetector(DetectorConfig config) : config_(config) {
  ValidateDetectorConfig(config_);
}

Detection RedBalloonDetector::Detect(const cv::Mat& bgr) {
  CheckImage(bgr, "RedBalloonDetector::Detect");
  const RedTest test(config_);
  const int W = bgr.cols, H = bgr.rows;
  const int tw = (W + kTile - 1) / kTile, th = (H + kTile - 1) / kTile;
  if (mask_.size() != bgr.size()) {
    mask_ = cv::Mat::zeros(bgr.size(), CV_8U);
  }
  tiles_.assign(static_cast<std::size_t>(tw) * th, 0);

  // 1. HSV test over the frame, in bands of tile rows on OpenCV's thread pool.
  cv::parallel_for_(
      cv::Range(0, th),
      [&](const cv::Range& r) { MaskRowsOf(bgr, test, r.start, r.end, &mask_, tiles_.data(), tw); },
      std::min(th, 8));

  // 2. Connected groups of red tiles (8-neighbourhood) → one region of interest each.
  std::vector<int> label(tiles_.size(), -1);
  std::vector<int> stack;
  Blob best;
  const int margin = std::max(config_.close_kernel_px, config_.open_kernel_px) + 1;
  int next_label = 0;
  for (int t0 = 0; t0 < tw * th; ++t0) {
    if (!tiles_[t0] || label[t0] >= 0) continue;
    const int id = next_label++;
    int tx0 = tw, ty0 = th, tx1 = -1, ty1 = -1;
    stack.assign(1, t0);
    label[t0] = id;
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      const int tx = t % tw, ty = t / tw;
      tx0 = std::min(tx0, tx), tx1 = std::max(tx1, tx);
      ty0 = std::min(ty0, ty), ty1 = std::max(ty1, ty);
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const int nx = tx + dx, ny = ty + dy;
          if (nx < 0 || ny < 0 || nx >= tw || ny >= th) continue;
          const int n = ny * tw + nx;
          if (tiles_[n] && label[n] < 0) {
            label[n] = id;
            stack.push_back(n);
          }
        }
    }
    // 3. Region: this group's tiles only, padded with zeros for the morphology.
    const cv::Rect tiles_px(tx0 * kTile, ty0 * kTile, (tx1 - tx0 + 1) * kTile,
                            (ty1 - ty0 + 1) * kTile);
    const cv::Rect clip = tiles_px & cv::Rect(0, 0, W, H);
    cv::Mat roi = cv::Mat::zeros(clip.height + 2 * margin, clip.width + 2 * margin, CV_8U);
    mask_(clip).copyTo(roi(cv::Rect(margin, margin, clip.width, clip.height)));
    for (int ty = ty0; ty <= ty1; ++ty)
      for (int tx = tx0; tx <= tx1; ++tx)
        if (label[ty * tw + tx] != id) {
          const cv::Rect t = cv::Rect(tx * kTile, ty * kTile, kTile, kTile) & clip;
          if (t.area() > 0) roi(t - clip.tl() + cv::Point(margin, margin)).setTo(0);
        }
    if (config_.close_kernel_px > 1)
      cv::morphologyEx(roi, roi, cv::MORPH_CLOSE,
                       cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                                 {config_.close_kernel_px, config_.close_kernel_px}));
    if (config_.open_kernel_px > 1)
      cv::morphologyEx(roi, roi, cv::MORPH_OPEN,
                       cv::getStructuringElement(cv::MORPH_ELLIPSE,
                                                 {config_.open_kernel_px, config_.open_kernel_px}));
    MeasureBlobs(roi, clip.tl() - cv::Point(margin, margin), config_, &best);
  }

  // 4. Leave the mask all zero for the next frame (only flagged tiles were written).
  for (int t = 0; t < tw * th; ++t)
    if (tiles_[t])
      mask_(cv::Rect((t % tw) * kTile, (t / tw) * kTile, kTile, kTile) & cv::Rect(0, 0, W, H))
          .setTo(0);
  return best.det;
}

}  // namespace isim::render
