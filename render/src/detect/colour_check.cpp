#include "isim/render/colour_check.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "isim/base/errors.hpp"
#include "isim/render/target_detector.hpp"

namespace isim::render {

namespace {

// Pixel index range [lo, hi] along one axis whose centres the box edge pair covers, at least
// the 3 around its centre (edges far outside any image are held at +-1e6 px before the cast).
std::array<int, 2> Covered(double lo_px, double hi_px) {
  const double c = 0.5 * (lo_px + hi_px), half = std::max(1.5, 0.5 * (hi_px - lo_px));
  auto index = [](double x) { return static_cast<int>(std::clamp(x, -1e6, 1e6)); };
  return {index(std::ceil(c - half)), index(std::floor(c + half))};
}

}  // namespace

std::optional<double> ContrastHueDeg(const cv::Mat& image, const Eigen::Vector4d& box, int ring_px) {
  if (image.type() != CV_8UC3 && image.type() != CV_8UC4)
    throw InvariantError("ContrastHueDeg: expected a CV_8UC3 or CV_8UC4 image");
  if (!box.allFinite()) return std::nullopt;
  const int nc = image.channels();
  const auto [u0, u1] = Covered(box(0), box(2));
  const auto [v0, v1] = Covered(box(1), box(3));
  std::array<double, 3> mean{0.0, 0.0, 0.0};
  std::array<std::vector<int>, 3> ring;
  int inside = 0;
  for (int v = std::max(0, v0 - 1 - ring_px); v <= std::min(image.rows - 1, v1 + 1 + ring_px); ++v) {
    const unsigned char* row = image.ptr<unsigned char>(v);
    for (int u = std::max(0, u0 - 1 - ring_px); u <= std::min(image.cols - 1, u1 + 1 + ring_px); ++u) {
      const unsigned char* px = row + nc * u;
      if (u >= u0 && u <= u1 && v >= v0 && v <= v1) {
        for (int c = 0; c < 3; ++c) mean[c] += px[c];
        ++inside;
      } else if (u < u0 - 1 || u > u1 + 1 || v < v0 - 1 || v > v1 + 1) {
        for (int c = 0; c < 3; ++c) ring[c].push_back(px[c]);
      }
    }
  }
  if (inside == 0 || ring[0].empty()) return std::nullopt;
  std::array<double, 3> d{};  // B, G, R
  for (int c = 0; c < 3; ++c) {
    std::vector<int>& r = ring[c];
    const auto mid = r.begin() + static_cast<std::ptrdiff_t>(r.size() / 2);
    std::nth_element(r.begin(), mid, r.end());
    d[c] = mean[c] / inside - *mid;
  }
  const double b = d[0], g = d[1], r = d[2];
  const double hi = std::max({r, g, b}), lo = std::min({r, g, b}), chroma = hi - lo;
  if (!(chroma >= 1.0)) return std::nullopt;  // under one grey level: no colour to judge
  double hue;
  if (hi == r) {
    hue = 60.0 * (g - b) / chroma;
  } else if (hi == g) {
    hue = 60.0 * (2.0 + (b - r) / chroma);
  } else {
    hue = 60.0 * (4.0 + (r - g) / chroma);
  }
  return hue > 180.0 ? hue - 360.0 : hue;
}

namespace {

constexpr int kEveryBox = 1000;

class ColourCheckedDetector : public TargetDetector {
 public:
  ColourCheckedDetector(std::unique_ptr<TargetDetector> inner, const ColourCheckConfig& config)
      : inner_(std::move(inner)), config_(config) {}

  Detection Detect(const cv::Mat& image) override {
    const std::vector<Detection> kept = DetectAll(image, 1);
    return kept.empty() ? Detection{} : kept.front();
  }

  std::vector<Detection> DetectAll(const cv::Mat& image, int max_count) override {
    std::vector<Detection> kept;
    for (const Detection& d : inner_->DetectAll(image, kEveryBox)) {
      if (static_cast<int>(kept.size()) >= max_count) break;
      const std::optional<double> hue = ContrastHueDeg(image, d.bbox_px, config_.ring_px);
      if (hue && *hue >= config_.min_hue_deg && *hue <= config_.max_hue_deg) kept.push_back(d);
    }
    return kept;
  }

 private:
  std::unique_ptr<TargetDetector> inner_;
  ColourCheckConfig config_;
};

}  // namespace

std::unique_ptr<TargetDetector> WithColourCheck(std::unique_ptr<TargetDetector> detector,
                                                const ColourCheckConfig& config) {
  return std::make_unique<ColourCheckedDetector>(std::move(detector), config);
}

}  // namespace isim::render
