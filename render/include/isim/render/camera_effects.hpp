// The camera's imperfections: motion blur, rolling shutter, lens distortion and sensor noise,
// applied to the renderer's clean, instantaneous pinhole frames. All are OFF by default, and a
// sensor with every effect off takes the clean path unchanged (bit-identical frames).
//
// Timing. A frame "captured at t" (WorldSample::t_s) is exposed around t: the exposure centre of
// the middle image row is t, so the measurement is unbiased in time. The world during the frame
// is WorldSample extrapolated at constant velocity (ExtrapolateWorldSample, world_sample.hpp).
//   Motion blur: the frame is the average of `subframes` renders at the midpoints
//     c - e/2 + (k + 0.5) e / n, k = 0..n-1, of the exposure [c - e/2, c + e/2] (e = exposure_s,
//     c = the row's exposure centre), summed in float and rounded to 8 bits once. A point moving
//     at u̇ px/s leaves a streak of (n - 1)/n |u̇| e plus its own width (sampled at n positions).
//   Rolling shutter: image row r is exposed centred at t + (r + 0.5 - H/2) / H * readout_s. The
//     image is cut into `bands` horizontal bands (band b: rows [b H / bands, (b + 1) H / bands),
//     integer division) and each band is copied from a full (blurred, if on) render at its
//     band's mean row time, so times are quantised to readout_s / bands (a row is at most half
//     that away from its exact time). Cost: bands x subframes renders per frame.
//   Both off: one render at t.
// Distortion: OpenCV's radial/tangential model (cv::projectPoints with distCoeffs
//   (k1, k2, p1, p2, k3) and the camera's K = [f 0 cx; 0 f cy; 0 0 1]). Output pixel (u_d, v_d)
//   takes the ideal render at the undistorted point (cv::undistortPoints of the pixel grid,
//   built once per camera), sampled bilinearly by cv::remap with 1/32-pixel interpolation
//   tables. Pixels whose ideal point falls outside the rendered field of view replicate the
//   nearest border pixel (BORDER_REPLICATE): the renderer draws only the pinhole image. With
//   a rolling shutter the bands are rows of the distorted (sensor) image.
// Noise, applied last, per 8-bit channel value DN (B, G and R drawn independently, alpha kept):
//   electrons e = gain * DN / 255 * full_well_e; e' = e + sqrt(e) N1 + read_noise_e N2 (shot
//   noise as the Gaussian approximation of Poisson, plus read noise); drawn as one normal deviate
//   e' = e + sqrt(e + read_noise_e^2) N (the same distribution); DN' = clamp(round(e' /
//   full_well_e * 255), 0, 255). DN' is drawn exactly from that distribution by inverting its
//   cumulative distribution (erfc, to 2^-32) with one 32-bit uniform per value, two per draw of
//   the caller's generator, in row-major order, channel B, G, R: the same seed gives the same
//   image.
#pragma once

#include <random>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "isim/render/camera.hpp"
#include "isim/render/detection.hpp"
#include "isim/render/renderer.hpp"
#include "isim/render/world_sample.hpp"
#include "isim/base/serialize.hpp"

namespace isim::render {

struct MotionBlurConfig {
  double exposure_s = 0.0;  // exposure time of one row, s; 0 = off (instantaneous)
  int subframes = 8;        // renders averaged over the exposure, [2, 64]

  bool enabled() const { return exposure_s > 0.0; }
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("exposure_s", &exposure_s, Bounds::Closed(0.0, 1.0));
    a->Visit("subframes", &subframes, Bounds::Closed(2, 64));
  }
};

struct RollingShutterConfig {
  double readout_s = 0.0;  // time from the first row's exposure centre to the last's, s; 0 = off
  int bands = 16;          // horizontal bands rendered at their own time, [2, 720]

  bool enabled() const { return readout_s > 0.0; }
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("readout_s", &readout_s, Bounds::Closed(0.0, 1.0));
    a->Visit("bands", &bands, Bounds::Closed(2, 720));
  }
};

// OpenCV's coefficients (dimensionless, on normalised image coordinates); all 0 = off.
struct DistortionConfig {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  // The sensor maps the detector's centre and box back to the pinhole model before the gimbal
  // conversion (as a calibrated camera would); false hands the distorted pixels on.
  bool undistort_detections = true;

  bool enabled() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0 || k3 != 0.0; }
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("k1", &k1, Bounds::Closed(-10.0, 10.0));
    a->Visit("k2", &k2, Bounds::Closed(-10.0, 10.0));
    a->Visit("p1", &p1, Bounds::Closed(-1.0, 1.0));
    a->Visit("p2", &p2, Bounds::Closed(-1.0, 1.0));
    a->Visit("k3", &k3, Bounds::Closed(-10.0, 10.0));
    a->Visit("undistort_detections", &undistort_detections);
  }
};

struct NoiseConfig {
  bool enabled = false;
  double full_well_e = 6000.0;  // electrons at DN 255 (after gain), e-
  double read_noise_e = 4.0;    // read noise standard deviation, e-
  double gain = 1.0;            // exposure gain applied to the clean DN (dimensionless)

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("full_well_e", &full_well_e, Bounds::Closed(1.0, 1e7));
    a->Visit("read_noise_e", &read_noise_e, Bounds::Closed(0.0, 1e5));
    a->Visit("gain", &gain, Bounds::Closed(1e-3, 1e3));
  }
};

// `sensor.effects` of a scenario.
struct CameraEffectsConfig {
  MotionBlurConfig motion_blur;
  RollingShutterConfig rolling_shutter;
  DistortionConfig distortion;
  NoiseConfig noise;

  bool any() const {
    return motion_blur.enabled() || rolling_shutter.enabled() || distortion.enabled() || noise.enabled;
  }
  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("motion_blur", &motion_blur);
    a->Visit("rolling_shutter", &rolling_shutter);
    a->Visit("distortion", &distortion);
    a->Visit("noise", &noise);
  }
};

// Checks the fields' ranges (also for configs built in code, which skip the YAML bounds), that
// exposure_s and readout_s do not exceed the frame period 1 / camera.rate_hz, and that the
// distortion is invertible over the image (every border pixel undistorts and distorts back
// within 1e-3 px). Throws FieldError keyed "effects.<group>.<field>" (relative to SensorConfig,
// like ValidateDetectorConfig).
void ValidateCameraEffectsConfig(const CameraEffectsConfig& config, const CameraConfig& camera);

// K = [f 0 cx; 0 f cy; 0 0 1] and (k1, k2, p1, p2, k3) as OpenCV takes them.
cv::Matx33d CameraMatrix(const Intrinsics& K);
cv::Matx<double, 1, 5> DistortionCoefficients(const DistortionConfig& config);

// Ideal (pinhole) pixel → distorted pixel by OpenCV's model; exact (closed form).
Eigen::Vector2d DistortPixel(const Intrinsics& K, const DistortionConfig& config,
                             const Eigen::Vector2d& ideal_px);
// Distorted pixel → ideal pixel (cv::undistortPoints iterated to 1e-10 px, at most 100 times).
// DistortPixel(UndistortPixel(p)) = p within 1e-6 px over the image for a config that passes
// ValidateCameraEffectsConfig.
Eigen::Vector2d UndistortPixel(const Intrinsics& K, const DistortionConfig& config,
                               const Eigen::Vector2d& distorted_px);

// cv::remap tables (CV_16SC2 + CV_16UC1) taking each distorted pixel from its ideal point.
struct DistortionMap {
  cv::Mat map1, map2;
};
DistortionMap BuildDistortionMap(const Intrinsics& K, const DistortionConfig& config);
// Rows [row0, row1) of the distorted image of `ideal` (same size and type as the map's image;
// any 8-bit channel count) into the same rows of *out, which must already have that size and
// type. Bilinear, border replicate.
void ApplyDistortion(const cv::Mat& ideal, const DistortionMap& map, int row0, int row1,
                     cv::Mat* out);
// The whole distorted image.
cv::Mat ApplyDistortion(const cv::Mat& ideal, const DistortionMap& map);

// The detection moved back to the pinhole model: centre undistorted, box = the bounding box of
// its four undistorted corners; area and confidence kept (distorted pixels). Unchanged if not
// detected.
Detection UndistortDetection(const Intrinsics& K, const DistortionConfig& config,
                             const Detection& detection);

// Adds shot + read noise in place (model above). *image: CV_8UC1, CV_8UC3 or CV_8UC4 (the 4th
// channel, alpha, is left as it is); InvariantError otherwise. No-op if !config.enabled.
void AddSensorNoise(cv::Mat* image, const NoiseConfig& config, std::mt19937_64* rng);

// Renders frames with every effect of the config (the camera sensor uses it when any is on; a
// dataset generator can use it on its own). Holds the distortion map and scratch images: one
// instance per thread.
class EffectsCamera {
 public:
  // Throws FieldError as ValidateCameraEffectsConfig.
  EffectsCamera(const CameraConfig& camera, const CameraEffectsConfig& config);
  // The BGRA frame (CV_8UC4, alpha 255) of `sample` through `renderer` (whose camera must be
  // `camera`), strapdown pose from the camera mount. rng: drawn from only if noise is on (may
  // be null otherwise). With every effect off this is renderer->RenderBgra at t.
  void Render(Renderer* renderer, const WorldSample& sample, std::mt19937_64* rng, cv::Mat* bgra);

  const CameraEffectsConfig& config() const { return config_; }
  const Intrinsics& intrinsics() const { return K_; }

 private:
  // The (blurred) ideal frame centred at t + tau_s into *bgra.
  void RenderExposure(Renderer* renderer, const WorldSample& sample, double tau_s, cv::Mat* bgra);

  CameraConfig camera_;
  CameraEffectsConfig config_;
  Intrinsics K_;
  DistortionMap map_;
  cv::Mat ideal_, sub_, acc_;
};

}  // namespace isim::render
