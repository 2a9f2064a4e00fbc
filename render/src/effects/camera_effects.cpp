#include "isim/render/camera_effects.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "isim/base/errors.hpp"
#include "isim/base/random.hpp"

namespace isim::render {
namespace {

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void CheckRange(const std::string& key, double v, double lo, double hi) {
  if (!(v >= lo && v <= hi))
    throw FieldError("effects." + key, "must be in [" + Num(lo) + ", " + Num(hi) + "], got " + Num(v));
}

// Undistorts pixels (CV_64FC2, one row) to ideal pixels with OpenCV's iteration run until the
// ideal point distorts back to within tolerance_px (at most 100 iterations).
cv::Mat UndistortPixels(const Intrinsics& K, const DistortionConfig& config, const cv::Mat& px,
                        double tolerance_px = 1e-10) {
  cv::Mat out;
  cv::undistortPoints(px, out, CameraMatrix(K), DistortionCoefficients(config), cv::noArray(),
                      CameraMatrix(K),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, tolerance_px));
  return out;
}

// The distortion must be one-to-one over the image: every border pixel round-trips, and the
// radial mapping r -> r (1 + k1 r^2 + k2 r^4 + k3 r^6) increases up to the largest radius used.
void CheckDistortionInvertible(const DistortionConfig& d, const Intrinsics& K) {
  if (!d.enabled()) return;
  std::vector<cv::Point2d> border;
  for (int u = 0; u < K.width_px; ++u) {
    border.emplace_back(u, 0.0);
    border.emplace_back(u, K.height_px - 1.0);
  }
  for (int v = 1; v + 1 < K.height_px; ++v) {
    border.emplace_back(0.0, v);
    border.emplace_back(K.width_px - 1.0, v);
  }
  const cv::Mat ideal = UndistortPixels(K, d, cv::Mat(border).reshape(2, 1));
  double r_max = 0.0;
  for (std::size_t i = 0; i < border.size(); ++i) {
    const cv::Point2d p = ideal.at<cv::Point2d>(0, static_cast<int>(i));
    const Eigen::Vector2d back = DistortPixel(K, d, Eigen::Vector2d(p.x, p.y));
    const double err = std::hypot(back.x() - border[i].x, back.y() - border[i].y);
    if (!(err < 1e-3))
      throw FieldError("effects.distortion",
                       "not invertible over the image: pixel (" + Num(border[i].x) + ", " +
                           Num(border[i].y) + ") does not undistort (round trip " + Num(err) +
                           " px); reduce the coefficients");
    r_max = std::max(r_max, std::hypot((p.x - K.cx_px) / K.focal_px, (p.y - K.cy_px) / K.focal_px));
  }
  constexpr int kSteps = 512;
  for (int i = 0; i <= kSteps; ++i) {
    const double r2 = std::pow(r_max * i / kSteps, 2);
    const double slope = 1.0 + 3.0 * d.k1 * r2 + 5.0 * d.k2 * r2 * r2 + 7.0 * d.k3 * r2 * r2 * r2;
    if (!(slope > 0.0))
      throw FieldError("effects.distortion",
                       "the radial distortion folds over inside the image (radius " +
                           Num(std::sqrt(r2)) + " in normalised units); reduce the coefficients");
  }
}

}  // namespace

void ValidateCameraEffectsConfig(const CameraEffectsConfig& c, const CameraConfig& camera) {
  const Intrinsics K = IntrinsicsOf(camera);
  const double period_s = 1.0 / camera.rate_hz;
  CheckRange("motion_blur.exposure_s", c.motion_blur.exposure_s, 0.0, std::min(1.0, period_s));
  CheckRange("motion_blur.subframes", c.motion_blur.subframes, 2, 64);
  CheckRange("rolling_shutter.readout_s", c.rolling_shutter.readout_s, 0.0, std::min(1.0, period_s));
  CheckRange("rolling_shutter.bands", c.rolling_shutter.bands, 2, 720);
  const DistortionConfig& d = c.distortion;
  CheckRange("distortion.k1", d.k1, -10.0, 10.0);
  CheckRange("distortion.k2", d.k2, -10.0, 10.0);
  CheckRange("distortion.p1", d.p1, -1.0, 1.0);
  CheckRange("distortion.p2", d.p2, -1.0, 1.0);
  CheckRange("distortion.k3", d.k3, -10.0, 10.0);
  CheckRange("noise.full_well_e", c.noise.full_well_e, 1.0, 1e7);
  CheckRange("noise.read_noise_e", c.noise.read_noise_e, 0.0, 1e5);
  CheckRange("noise.gain", c.noise.gain, 1e-3, 1e3);
  CheckDistortionInvertible(d, K);
}

cv::Matx33d CameraMatrix(const Intrinsics& K) {
  return cv::Matx33d(K.focal_px, 0.0, K.cx_px, 0.0, K.focal_px, K.cy_px, 0.0, 0.0, 1.0);
}

cv::Matx<double, 1, 5> DistortionCoefficients(const DistortionConfig& c) {
  return cv::Matx<double, 1, 5>(c.k1, c.k2, c.p1, c.p2, c.k3);
}

Eigen::Vector2d DistortPixel(const Intrinsics& K, const DistortionConfig& c,
                             const Eigen::Vector2d& ideal_px) {
  const double x = (ideal_px.x() - K.cx_px) / K.focal_px;
  const double y = (ideal_px.y() - K.cy_px) / K.focal_px;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (c.k1 + r2 * (c.k2 + r2 * c.k3));
  const double xd = x * radial + 2.0 * c.p1 * x * y + c.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + c.p1 * (r2 + 2.0 * y * y) + 2.0 * c.p2 * x * y;
  return {K.focal_px * xd + K.cx_px, K.focal_px * yd + K.cy_px};
}

Eigen::Vector2d UndistortPixel(const Intrinsics& K, const DistortionConfig& c,
                               const Eigen::Vector2d& distorted_px) {
  const cv::Mat one(1, 1, CV_64FC2, cv::Scalar(distorted_px.x(), distorted_px.y()));
  const cv::Point2d p = UndistortPixels(K, c, one).at<cv::Point2d>(0, 0);
  return {p.x, p.y};
}

DistortionMap BuildDistortionMap(const Intrinsics& K, const DistortionConfig& c) {
  const int w = K.width_px, h = K.height_px;
  cv::Mat grid(1, w * h, CV_64FC2);
  auto* g = grid.ptr<cv::Point2d>(0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) g[v * w + u] = cv::Point2d(u, v);
  // The remap tables resolve 1/32 px, so 1e-4 px is exact enough (and about halves the time).
  const cv::Mat ideal = UndistortPixels(K, c, grid, 1e-4);
  cv::Mat map_x(h, w, CV_32FC1), map_y(h, w, CV_32FC1);
  const auto* p = ideal.ptr<cv::Point2d>(0);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      map_x.at<float>(v, u) = static_cast<float>(p[v * w + u].x);
      map_y.at<float>(v, u) = static_cast<float>(p[v * w + u].y);
    }
  }
  DistortionMap map;
  cv::convertMaps(map_x, map_y, map.map1, map.map2, CV_16SC2);
  return map;
}

void ApplyDistortion(const cv::Mat& ideal, const DistortionMap& map, int row0, int row1,
                     cv::Mat* out) {
  ISIM_CHECK(ideal.size() == map.map1.size() && out->size() == ideal.size() &&
                 out->type() == ideal.type() && ideal.depth() == CV_8U,
             "ApplyDistortion: image, map and output must match");
  ISIM_CHECK(0 <= row0 && row0 <= row1 && row1 <= ideal.rows, "ApplyDistortion: bad row range");
  if (row0 == row1) return;
  cv::Mat dst = out->rowRange(row0, row1);
  cv::remap(ideal, dst, map.map1.rowRange(row0, row1), map.map2.rowRange(row0, row1),
            cv::INTER_LINEAR, cv::BORDER_REPLICATE);
}

cv::Mat ApplyDistortion(const cv::Mat& ideal, const DistortionMap& map) {
  cv::Mat out(ideal.size(), ideal.type());
  ApplyDistortion(ideal, map, 0, ideal.rows, &out);
  return out;
}

Detection UndistortDetection(const Intrinsics& K, const DistortionConfig& c, const Detection& d) {
  if (!d.detected) return d;
  Detection out = d;
  std::vector<cv::Point2d> pts = {{d.centre_px.x(), d.centre_px.y()},
                                  {d.bbox_px(0), d.bbox_px(1)},
                                  {d.bbox_px(2), d.bbox_px(1)},
                                  {d.bbox_px(2), d.bbox_px(3)},
                                  {d.bbox_px(0), d.bbox_px(3)}};
  const cv::Mat ideal = UndistortPixels(K, c, cv::Mat(pts).reshape(2, 1));
  const auto* p = ideal.ptr<cv::Point2d>(0);
  out.centre_px = {p[0].x, p[0].y};
  out.bbox_px = {p[1].x, p[1].y, p[1].x, p[1].y};
  for (int i = 2; i < 5; ++i) {
    out.bbox_px(0) = std::min(out.bbox_px(0), p[i].x);
    out.bbox_px(1) = std::min(out.bbox_px(1), p[i].y);
    out.bbox_px(2) = std::max(out.bbox_px(2), p[i].x);
    out.bbox_px(3) = std::max(out.bbox_px(3), p[i].y);
  }
  return out;
}

void AddSensorNoise(cv::Mat* image, const NoiseConfig& c, std::mt19937_64* rng) {
  if (!c.enabled) return;
  const int channels = image->channels();
  ISIM_CHECK(image->depth() == CV_8U && (channels == 1 || channels == 3 || channels == 4),
             "AddSensorNoise: expected CV_8UC1, CV_8UC3 or CV_8UC4");
  ISIM_CHECK(rng != nullptr, "AddSensorNoise: needs a generator");
  // The output DN of a clean DN takes the value k with the probability that the normal noisy
  // value rounds to k (clamped to 0..255): its cumulative distribution, as 32-bit thresholds.
  // One 32-bit uniform per value then draws DN' exactly from that distribution, by a search in
  // its row started from a guide table (a normal deviate per value, log and sqrt, costs far more).
  std::vector<std::uint32_t> cdf(256 * 256);
  const double dn_per_e = 255.0 / c.full_well_e;
  for (int dn = 0; dn < 256; ++dn) {
    const double e = c.gain * dn / 255.0 * c.full_well_e;
    const double mean = c.gain * dn, sd = dn_per_e * std::sqrt(e + c.read_noise_e * c.read_noise_e);
    std::uint32_t* row = &cdf[256 * dn];
    for (int k = 0; k < 255; ++k) {
      // P(DN' <= k) = P(noisy < k + 0.5).
      const double edge = k + 0.5;
      const double p = sd > 0.0 ? 0.5 * std::erfc(-(edge - mean) / (sd * std::sqrt(2.0))) : (mean < edge ? 1.0 : 0.0);
      row[k] = static_cast<std::uint32_t>(std::min(4294967295.0, std::floor(p * 4294967296.0)));
    }
    row[255] = 0xffffffffu;
  }
  // guide[256 dn + b]: the first k whose threshold exceeds b * 2^24, where the search for a
  // uniform in [b * 2^24, (b + 1) * 2^24) starts (about one step on from there).
  std::vector<std::uint8_t> guide(256 * 256);
  for (int dn = 0; dn < 256; ++dn) {
    const std::uint32_t* row = &cdf[256 * dn];
    int k = 0;
    for (int b = 0; b < 256; ++b) {
      while (k < 255 && row[k] <= (static_cast<std::uint32_t>(b) << 24)) ++k;
      guide[256 * dn + b] = static_cast<std::uint8_t>(k);
    }
  }
  const int noisy = std::min(channels, 3);
  std::uint64_t bits = 0;
  bool have_half = false;
  for (int v = 0; v < image->rows; ++v) {
    uchar* px = image->ptr<uchar>(v);
    for (int u = 0; u < image->cols; ++u, px += channels) {
      for (int k = 0; k < noisy; ++k) {
        // Two 32-bit uniforms per 64-bit draw: the high half first.
        std::uint32_t r;
        if (have_half) {
          r = static_cast<std::uint32_t>(bits);
        } else {
          bits = (*rng)();
          r = static_cast<std::uint32_t>(bits >> 32);
        }
        have_half = !have_half;
        const std::uint32_t* row = &cdf[256 * px[k]];
        int out = guide[256 * px[k] + (r >> 24)];
        while (out < 255 && row[out] <= r) ++out;
        px[k] = static_cast<uchar>(out);
      }
    }
  }
}

EffectsCamera::EffectsCamera(const CameraConfig& camera, const CameraEffectsConfig& config)
    : camera_(camera), config_(config), K_(IntrinsicsOf(camera)) {
  ValidateCameraEffectsConfig(config_, camera_);
  if (config_.distortion.enabled()) map_ = BuildDistortionMap(K_, config_.distortion);
}

void EffectsCamera::RenderExposure(Renderer* renderer, const WorldSample& sample, double tau_s,
                                   cv::Mat* bgra) {
  auto render_at = [&](double tau, cv::Mat* out) {
    const WorldSample w = ExtrapolateWorldSample(sample, tau);
    renderer->RenderBgra(SceneStateOf(w), StrapdownPose(camera_, w.q_WB, w.p_WB_W), out);
  };
  if (!config_.motion_blur.enabled()) {
    render_at(tau_s, bgra);
    return;
  }
  // Subframes at the midpoints of n equal slices of the exposure, averaged in float.
  const int n = config_.motion_blur.subframes;
  const double e = config_.motion_blur.exposure_s;
  acc_.create(K_.height_px, K_.width_px, CV_32FC4);
  acc_.setTo(cv::Scalar::all(0.0));
  for (int k = 0; k < n; ++k) {
    render_at(tau_s - 0.5 * e + (k + 0.5) * e / n, &sub_);
    cv::accumulate(sub_, acc_);
  }
  acc_.convertTo(*bgra, CV_8U, 1.0 / n);
}

void EffectsCamera::Render(Renderer* renderer, const WorldSample& sample, std::mt19937_64* rng,
                           cv::Mat* bgra) {
  ISIM_CHECK(renderer != nullptr, "EffectsCamera::Render: needs a renderer");
  const int h = K_.height_px, w = K_.width_px;
  const bool rolling = config_.rolling_shutter.enabled();
  const bool distort = config_.distortion.enabled();
  if (!rolling && !distort) {
    RenderExposure(renderer, sample, 0.0, bgra);
  } else {
    // Each band of sensor rows from its own exposure (one band without a rolling shutter).
    const int bands = rolling ? config_.rolling_shutter.bands : 1;
    bgra->create(h, w, CV_8UC4);
    for (int b = 0; b < bands; ++b) {
      const int r0 = b * h / bands, r1 = (b + 1) * h / bands;
      if (r0 == r1) continue;
      const double tau_s =
          rolling ? (0.5 * (r0 + r1) - 0.5 * h) / h * config_.rolling_shutter.readout_s : 0.0;
      RenderExposure(renderer, sample, tau_s, &ideal_);
      ISIM_CHECK(ideal_.rows == h && ideal_.cols == w && ideal_.type() == CV_8UC4,
                 "EffectsCamera: the renderer's image does not match the camera");
      if (distort) {
        ApplyDistortion(ideal_, map_, r0, r1, bgra);
      } else {
        cv::Mat dst = bgra->rowRange(r0, r1);
        ideal_.rowRange(r0, r1).copyTo(dst);
      }
    }
  }
  if (config_.noise.enabled) AddSensorNoise(bgra, config_.noise, rng);
}

}  // namespace isim::render
