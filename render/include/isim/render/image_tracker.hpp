// A single-target tracker on the detection centre in the STRAPDOWN image (sensor.tracker; with
// tracker.stabilise the sensor hands it the image of a camera that does not turn, see below):
// a constant-velocity Kalman filter on (u, v, du/dt, dv/dt), pixels and pixels/s, with a
// chi-square gate on the innovation, N-of-M track start, loss after K misses and coasting
// (the predicted position reported while the track lives and a frame has no associated
// detection). Pure: no image, no I/O; the camera sensor (sensor.hpp) feeds it one frame at a time.
//
// Model, per frame of dt seconds (dt = 1 / camera.rate_hz in the sensor):
//   x' = F x, F = [I dt I; 0 I];  Q = σ_a² [dt⁴/4 I, dt³/2 I; dt³/2 I, dt² I] (white acceleration
//   of standard deviation σ_a = process_noise_px_s2);  z = H x + w, H = [I 0], R = σ_m² I
//   (σ_m = measurement_noise_px). A track starts at its first detection with velocity 0 and
//   velocity standard deviation initial_speed_px_s.
// Association: the candidate with the smallest d² = yᵀ S⁻¹ y (y = z - H x⁻, S = H P⁻ Hᵀ + R)
// is associated if d² < gate_chi2 (9.21: 99 % for 2 degrees of freedom); others are ignored.
// Track start: a tentative track is confirmed once confirm_hits of its first confirm_window
// frames (the starting one included) had an associated detection (confirm_hits = 1: at once);
// a tentative track that can no longer reach confirm_hits is dropped.
// Track loss: a confirmed track coasts through up to max_coast_frames consecutive misses (each
// reported as coasted) and is dropped at the end of the max_coast_frames-th one (0: at the
// first miss, which is then reported as not detected). A frame that drops a track starts none;
// the next frame's candidates may.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/render/detection.hpp"
#include "isim/base/serialize.hpp"

namespace isim::render {

// Where the detector looks when the tracker is on (sensor.tracker.search).
struct TrackerSearchConfig {
  // With a track: run the detector on a window centred on the prediction, clamped inside the
  // frame, of crop_scale x detector.input_size pixels (1 = native resolution for the ONNX
  // detector); false: the whole frame, as without a tracker.
  bool crop = true;
  double crop_scale = 1.0;        // window / detector.input_size, > 0
  // Without a track: "full" (the whole frame, shrunk into the input as without a tracker) or
  // "tiles" (windows of detector.input_size at native resolution covering the frame, adjacent
  // ones overlapping by at least tile_overlap of their size, results merged by NMS) or
  // "tiles_and_full" (those tiles and the whole frame shrunk into the input, merged by NMS: the
  // tiles find the far balloons, the whole frame the near ones that span several tiles).
  std::string acquire = "full";
  double tile_overlap = 0.25;     // 0..0.75

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("crop", &crop);
    a->Visit("crop_scale", &crop_scale, Bounds::Closed(0.05, 16.0));
    a->VisitChoice("acquire", &acquire, {"full", "tiles", "tiles_and_full"});
    a->Visit("tile_overlap", &tile_overlap, Bounds::Closed(0.0, 0.75));
  }
};

struct TrackerConfig {
  bool enabled = false;                // off: the sensor reports each frame's raw detection
  double gate_chi2 = 9.21;             // association gate on d², chi-square with 2 dof
  // σ_a, standard deviation of the image acceleration, px/s²: strapdown pixels move with the
  // vehicle's attitude, and a manoeuvring quadrotor accelerates the image by ~10³ px/s².
  double process_noise_px_s2 = 2000.0;
  double measurement_noise_px = 1.5;   // σ_m, standard deviation of a detected centre, px
  double initial_speed_px_s = 200.0;   // velocity standard deviation of a new track, px/s
  int confirm_hits = 2;                // N: associated detections needed ...
  int confirm_window = 3;              // ... within the first M frames of a track (N <= M)
  int max_coast_frames = 5;            // K: consecutive misses a confirmed track survives
  // Detections per frame the tracker chooses from (best first; the learned detector lists its
  // NMS survivors, the colour detector has one): 1 = the frame's best only.
  int candidates = 1;
  // The sensor (sensor.hpp) turns each frame's detections into the camera orientation at the
  // track's start, by the rotation since (from the attitude the frame was taken at, as a gyro
  // gives it), and the tracker's output back: the filter then sees the target's own motion,
  // not the vehicle's rotation, and a coasted prediction holds the target's direction while
  // the vehicle pitches or yaws. false: the filter runs on raw strapdown pixels.
  bool stabilise = true;
  TrackerSearchConfig search;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("gate_chi2", &gate_chi2, Bounds::Closed(0.01, 1000.0));
    a->Visit("process_noise_px_s2", &process_noise_px_s2, Bounds::Closed(0.0, 1e6));
    a->Visit("measurement_noise_px", &measurement_noise_px, Bounds::Closed(0.01, 1000.0));
    a->Visit("initial_speed_px_s", &initial_speed_px_s, Bounds::Closed(0.0, 1e6));
    a->Visit("confirm_hits", &confirm_hits, Bounds::Closed(1, 100));
    a->Visit("confirm_window", &confirm_window, Bounds::Closed(1, 100));
    a->Visit("max_coast_frames", &max_coast_frames, Bounds::Closed(0, 1000));
    a->Visit("candidates", &candidates, Bounds::Closed(1, 100));
    a->Visit("stabilise", &stabilise);
    a->Visit("search", &search);
  }
};

// FieldError ("tracker.<key>") for what Bounds cannot say: confirm_hits > confirm_window.
void ValidateTrackerConfig(const TrackerConfig& config);

enum class TrackState { kNone, kTentative, kConfirmed };

// What one frame gives.
struct TrackerFrame {
  // detected: the track was confirmed in this frame (a frame coasted at its last allowed miss
  // counts, though the track is dropped at its end); centre_px is then the associated
  // measurement, or the prediction when coasted (bbox moved with it, area and confidence those
  // of the last associated detection). Before confirmation nothing is reported.
  Detection detection;
  bool coasted = false;      // detection is a prediction (no associated detection this frame)
  bool associated = false;   // one of the candidates was associated with the track
  TrackState state = TrackState::kNone;  // after this frame
};

class ImageTracker {
 public:
  // Throws FieldError for a bad config (ValidateTrackerConfig).
  explicit ImageTracker(const TrackerConfig& config);

  // Whether a track (tentative or confirmed) exists, and its prediction dt_s ahead of the last
  // frame (the window the next frame's detector looks in); valid only when HasTrack().
  bool HasTrack() const { return state_ != TrackState::kNone; }
  Eigen::Vector2d PredictedCentre(double dt_s) const;

  // One frame, dt_s (> 0) after the previous one: predict, associate the best candidate inside
  // the gate (candidates with detected = false are ignored), update, run the track logic.
  TrackerFrame Step(double dt_s, const std::vector<Detection>& candidates);

  TrackState state() const { return state_; }
  const Eigen::Vector4d& x() const { return x_; }         // u, v px; du/dt, dv/dt px/s
  const Eigen::Matrix4d& P() const { return P_; }
  // d² of a measurement against the prediction dt_s ahead (for tests and logs).
  double MahalanobisSquared(double dt_s, const Eigen::Vector2d& z_px) const;

 private:
  void Start(const Detection& d);
  void Predict(double dt_s, Eigen::Vector4d* x, Eigen::Matrix4d* P) const;

  TrackerConfig config_;
  TrackState state_ = TrackState::kNone;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
  Detection last_;       // the last associated detection
  int frames_ = 0;       // frames of the track so far, the starting one included
  int hits_ = 0;         // associated detections of the track so far
  int misses_ = 0;       // consecutive frames without one
};

}  // namespace isim::render
