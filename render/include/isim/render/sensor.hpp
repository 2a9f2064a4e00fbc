// The camera sensor in the loop: capture at the camera rate, detect (rendered or oracle),
// deliver after the latency, converted into virtual-gimbal image coordinates.
//
// Runner protocol (plain structs in, plain structs out; independent of the runner):
//   each sim/policy tick at time t:
//     sensor.RecordAttitude(t, q_WB);                 // optional; needed for time offsets
//     while (sensor.NextCaptureTime() <= t + 1e-9)    // camera ticks
//       sensor.Capture(world_sample_at(sensor.NextCaptureTime()), &rng);
//     SensorOutput out = sensor.Latest(t);            // newest frame with available <= t
// With sensor.tracker on (image_tracker.hpp), each capture's detections go through the tracker
// (frame time 1 / camera.rate_hz): the detector of a rendered frame looks in a window around
// the track's prediction (search.crop) or, without a track, in tiles (search.acquire), see
// detect_regions.hpp, and hands the tracker up to tracker.candidates of what it finds, best
// first; what is reported is the tracker's output, coasted frames flagged.
// Capture() renders (with sensor.effects, camera_effects.hpp, when any is on: the frame is then
// exposed around the capture time; source "render" only) and detects at once (so the world state is the one at capture time);
// the conversion into gimbal coordinates uses the attitude at capture + attitude_time_offset_s,
// interpolated (slerp) from the attitudes seen so far, and is done when the frame becomes
// available, so an offset up to the latency sees real later attitudes; a larger offset gets the
// newest attitude known at that moment (it cannot see the future).
#pragma once

#include <deque>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "isim/render/camera.hpp"
#include "isim/render/camera_effects.hpp"
#include "isim/render/detection.hpp"
#include "isim/render/target_detector.hpp"
#include "isim/render/gimbal.hpp"
#include "isim/render/image_tracker.hpp"
#include "isim/render/oracle.hpp"
#include "isim/render/renderer.hpp"
#include "isim/render/scene.hpp"
#include "isim/render/world_sample.hpp"
#include "isim/base/serialize.hpp"

namespace isim::render {

// The windows a sensor with `tracker` on searches a frame_w x frame_h frame in when it has no
// track (tracker.search.acquire): none for "full" (the whole frame, as without a tracker), the
// tiles of the detector's input size for "tiles", and those and the whole frame for
// "tiles_and_full".
std::vector<cv::Rect> AcquisitionWindows(const TrackerConfig& tracker, const DetectorConfig& detector,
                                         int frame_w, int frame_h);

struct SensorConfig {
  std::string source = "oracle";       // "oracle" (no GL) or "render" (renderer + detector)
  std::string conversion = "paper";    // "paper" (Eqs. convert1-2) or "exact"
  // The attitude used for the conversion is the one at capture time + this offset, s
  // (image/attitude desynchronisation; e.g. = latency for "the newest attitude").
  double attitude_time_offset_s = 0.0;
  bool keep_frames = false;            // keep the last rendered frame (snapshot, video)
  OracleConfig oracle;
  DetectorConfig detector;
  RenderConfig render;
  CameraEffectsConfig effects;         // blur, rolling shutter, distortion, noise (all off)
  TrackerConfig tracker;               // image-space tracker, re-detection windows (off)
  // Not part of the file: the folder a relative detector.model is resolved against (the
  // scenario's folder; see DetectorModelPath). Empty: the working folder, then DataDir().
  std::string base_dir;

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("source", &source, {"oracle", "render"});
    a->VisitChoice("conversion", &conversion, {"paper", "exact"});
    a->Visit("attitude_time_offset_s", &attitude_time_offset_s, Bounds::Closed(-1.0, 1.0));
    a->Visit("keep_frames", &keep_frames);
    a->Visit("oracle", &oracle);
    a->Visit("detector", &detector);
    a->Visit("render", &render);
    a->Visit("effects", &effects);
    a->Visit("tracker", &tracker);
  }
};

// What reaches the policy.
struct SensorOutput {
  bool has_frame = false;         // false until the first frame is available
  bool detected = false;          // target found in that frame (and in front of the gimbal)
  long frame_index = -1;          // 0-based count of captures
  double capture_time_s = 0.0;    // s
  double available_time_s = 0.0;  // capture + latency, s
  double attitude_time_s = 0.0;   // time of the attitude used for the conversion, s
  Eigen::Quaterniond q_WB_used = Eigen::Quaterniond::Identity();
  CameraAngles strapdown_angles;  // φ_s, θ_s, ψ_s from q_WB_used and the mount
  // The detection, strapdown pixels: the detector's (or oracle's) raw one, or with
  // sensor.tracker on the confirmed track's associated one or, when coasted, its prediction.
  Detection strapdown;
  bool coasted = false;           // strapdown is the tracker's prediction (no detection this frame)
  Eigen::Vector2d p_bar_s = Eigen::Vector2d::Zero();  // normalised strapdown coordinates
  Eigen::Vector2d p_bar_g = Eigen::Vector2d::Zero();  // normalised GIMBAL coordinates (policy)
  Eigen::Vector2d p_g_px = Eigen::Vector2d::Zero();   // f_oc * p_bar_g, pixels from centre
  // Ground truth, for logging and truth-fed policies (not a measurement): depth c_z of the
  // target in the gimbal frame at capture time, m, and its exact gimbal p̄.
  double c_z_true_m = 0.0;
  Eigen::Vector2d p_bar_g_true = Eigen::Vector2d::Zero();
};

class CameraSensor {
 public:
  // Throws InputError for bad configs (a detector model that cannot be read included);
  // std::runtime_error if source = "render" and the renderer cannot be created.
  CameraSensor(const CameraConfig& camera, const SensorConfig& sensor, const SceneConfig& scene);
  // Same, with a renderer supplied by the caller (source "render" only; may be null for
  // "oracle").
  CameraSensor(const CameraConfig& camera, const SensorConfig& sensor, const SceneConfig& scene,
               std::unique_ptr<Renderer> renderer);
  ~CameraSensor();
  CameraSensor(CameraSensor&&) noexcept;
  CameraSensor& operator=(CameraSensor&&) noexcept;

  // Time of the next camera tick: 0 before the first capture, then last capture + 1/rate.
  double NextCaptureTime() const { return next_capture_time_s_; }
  // Takes a frame of `sample` (its t_s is the capture time; must not decrease).
  void Capture(const WorldSample& sample, std::mt19937_64* rng);
  // Adds an attitude to the history used for the conversion (t must not decrease).
  void RecordAttitude(double t_s, const Eigen::Quaterniond& q_WB);
  // Newest frame available at t (capture + latency <= t); has_frame = false if none yet.
  SensorOutput Latest(double t_s);

  // The last rendered frame, BGR (empty unless keep_frames and source = "render").
  const cv::Mat& last_frame() const { return last_frame_; }
  const Intrinsics& intrinsics() const { return K_; }
  // The renderer (null for the oracle source).
  Renderer* renderer() const { return renderer_.get(); }

 private:
  Eigen::Quaterniond AttitudeAt(double t_s) const;
  std::vector<Detection> DetectRendered(const Eigen::Matrix3d& R_WC);
  void Finish(SensorOutput* out) const;

  CameraConfig camera_;
  SensorConfig config_;
  Intrinsics K_;
  ConversionMode mode_ = ConversionMode::kPaper;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<TargetDetector> detector_;
  std::unique_ptr<EffectsCamera> effects_;  // null when every effect is off (the clean path)
  std::unique_ptr<ImageTracker> tracker_;   // null when sensor.tracker is off
  // tracker.stabilise: the camera orientation the track lives in (the one at its start).
  Eigen::Matrix3d R_WC_track_ = Eigen::Matrix3d::Identity();
  cv::Mat frame_;  // BGRA, as the renderer reads it back
  cv::Mat last_frame_;
  std::deque<std::pair<double, Eigen::Quaterniond>> attitudes_;
  std::deque<SensorOutput> pending_;  // captured, not yet available
  SensorOutput current_;
  long frames_ = 0;
  double last_capture_time_s_ = 0.0;
  double next_capture_time_s_ = 0.0;
};

// Renders one frame of `sample`, detects, and draws the overlay: for `interceptsim snapshot`.
// Uses a "render" pipeline whatever sensor.source says, with sensor.detector (its model resolved
// against sensor.base_dir). Returns the annotated BGR image and
// writes the detection to *detection if not null.
cv::Mat RenderSnapshot(const CameraConfig& camera, const SensorConfig& sensor,
                       const SceneConfig& scene, const WorldSample& sample,
                       Detection* detection = nullptr);

}  // namespace isim::render
