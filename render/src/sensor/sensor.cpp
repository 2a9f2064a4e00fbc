#include "isim/render/sensor.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "isim/base/errors.hpp"
#include "isim/render/detect_regions.hpp"

namespace isim::render {

namespace {

// d seen by the camera turned by R_21 (RotatedPixel): its centre turned, its box moved with it;
// not detected when the centre leaves the front of the turned camera.
Detection TurnedDetection(const Intrinsics& K, const Eigen::Matrix3d& R_21, const Detection& d) {
  if (!d.detected) return d;
  Eigen::Vector2d c;
  if (!RotatedPixel(K, R_21, d.centre_px, &c)) return Detection{};
  Detection out = d;
  const Eigen::Vector2d shift = c - d.centre_px;
  out.centre_px = c;
  out.bbox_px += Eigen::Vector4d(shift.x(), shift.y(), shift.x(), shift.y());
  return out;
}

}  // namespace

CameraSensor::CameraSensor(const CameraConfig& camera, const SensorConfig& sensor,
                           const SceneConfig& scene)
    : CameraSensor(camera, sensor, scene,
                   sensor.source == "render" ? CreateRenderer(sensor.render, camera, scene)
                                             : nullptr) {}

CameraSensor::CameraSensor(const CameraConfig& camera, const SensorConfig& sensor,
                           const SceneConfig& scene, std::unique_ptr<Renderer> renderer)
    : camera_(camera), config_(sensor), K_(IntrinsicsOf(camera)), renderer_(std::move(renderer)) {
  ValidateSceneConfig(scene);
  mode_ = ParseConversionMode(config_.conversion);
  if (config_.source != "oracle" && config_.source != "render")
    throw InputError("sensor.source: expected 'oracle' or 'render', got '" + config_.source + "'");
  if (!(std::abs(config_.attitude_time_offset_s) <= 1.0))
    throw InputError("sensor.attitude_time_offset_s: must be within [-1, 1] s");
  if (config_.oracle.pixel_noise_px < 0.0 || config_.oracle.dropout_probability < 0.0 ||
      config_.oracle.dropout_probability > 1.0)
    throw InputError("sensor.oracle: pixel_noise_px must be >= 0 and dropout_probability in [0, 1]");
  if (config_.source == "render") {
    if (!renderer_) throw InvariantError("CameraSensor: source 'render' needs a renderer");
    detector_ = CreateDetector(config_.detector, config_.base_dir);
  }
  // Camera effects act on rendered images; the clean path stays as it is when all are off.
  try {
    ValidateCameraEffectsConfig(config_.effects, camera_);
  } catch (const FieldError& e) {
    throw FieldError("sensor." + e.key(), e.reason());
  }
  if (config_.effects.any()) {
    if (config_.source != "render")
      throw FieldError("sensor.effects", "camera effects need sensor.source 'render'");
    effects_ = std::make_unique<EffectsCamera>(camera_, config_.effects);
  }
  try {
    ValidateTrackerConfig(config_.tracker);
  } catch (const FieldError& e) {
    throw FieldError("sensor." + e.key(), e.reason());
  }
  if (config_.tracker.enabled) tracker_ = std::make_unique<ImageTracker>(config_.tracker);
}

CameraSensor::~CameraSensor() = default;
CameraSensor::CameraSensor(CameraSensor&&) noexcept = default;
CameraSensor& CameraSensor::operator=(CameraSensor&&) noexcept = default;

void CameraSensor::RecordAttitude(double t_s, const Eigen::Quaterniond& q_WB) {
  if (!attitudes_.empty() && t_s < attitudes_.back().first)
    throw InvariantError("CameraSensor::RecordAttitude: time went backwards");
  if (!attitudes_.empty() && t_s == attitudes_.back().first) {
    attitudes_.back().second = q_WB.normalized();
  } else {
    attitudes_.emplace_back(t_s, q_WB.normalized());
  }
  // Keep what pending frames (or the next one) may still ask for, plus one older entry.
  const double oldest_needed =
      (pending_.empty() ? t_s : pending_.front().capture_time_s) +
      std::min(0.0, config_.attitude_time_offset_s) - 0.5;
  while (attitudes_.size() >= 2 && attitudes_[1].first <= oldest_needed) attitudes_.pop_front();
}

Eigen::Quaterniond CameraSensor::AttitudeAt(double t) const {
  if (attitudes_.empty()) return Eigen::Quaterniond::Identity();
  if (t <= attitudes_.front().first) return attitudes_.front().second;
  if (t >= attitudes_.back().first) return attitudes_.back().second;
  const auto it = std::lower_bound(
      attitudes_.begin(), attitudes_.end(), t,
      [](const std::pair<double, Eigen::Quaterniond>& e, double v) { return e.first < v; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  const double s = (t - a.first) / (b.first - a.first);
  return a.second.slerp(s, b.second);
}

void CameraSensor::Capture(const WorldSample& sample, std::mt19937_64* rng) {
  if (frames_ > 0 && sample.t_s < last_capture_time_s_)
    throw InvariantError("CameraSensor::Capture: time went backwards");
  last_capture_time_s_ = sample.t_s;
  const CameraPose pose = StrapdownPose(camera_, sample.q_WB, sample.p_WB_W);
  const SceneState state = SceneStateOf(sample);

  SensorOutput out;
  std::vector<Detection> candidates;  // the tracker's choice; without one, the frame's best
  out.has_frame = true;
  out.frame_index = frames_++;
  out.capture_time_s = sample.t_s;
  out.available_time_s = sample.t_s + camera_.latency_s;
  if (config_.source == "oracle") {
    candidates = {OracleDetect(config_.oracle, K_, pose, state, rng)};
  } else {
    if (effects_) {
      effects_->Render(renderer_.get(), sample, rng, &frame_);
    } else {
      renderer_->RenderBgra(state, pose, &frame_);
    }
    candidates = DetectRendered(pose.R_WC);
    // A calibrated camera measures in the pinhole model.
    const DistortionConfig& distortion = config_.effects.distortion;
    if (effects_ && distortion.enabled() && distortion.undistort_detections)
      for (Detection& d : candidates) d = UndistortDetection(K_, distortion, d);
    if (config_.keep_frames) cv::cvtColor(frame_, last_frame_, cv::COLOR_BGRA2BGR);
  }
  if (tracker_) {
    // tracker.stabilise: the detections in the track's camera orientation, the output back.
    const bool stabilise = config_.tracker.stabilise;
    if (stabilise && !tracker_->HasTrack()) R_WC_track_ = pose.R_WC;
    const Eigen::Matrix3d R_track_now = R_WC_track_.transpose() * pose.R_WC;
    if (stabilise)
      for (Detection& d : candidates) d = TurnedDetection(K_, R_track_now, d);
    const TrackerFrame f = tracker_->Step(1.0 / camera_.rate_hz, candidates);
    out.strapdown = stabilise ? TurnedDetection(K_, R_track_now.transpose(), f.detection) : f.detection;
    out.coasted = f.coasted && out.strapdown.detected;
  } else {
    out.strapdown = candidates.front();
  }
  out.p_bar_s = PixelToNormalised(K_, out.strapdown.centre_px);
  // Ground truth in the gimbal frame at capture time.
  const PointProjection truth =
      ProjectPoint(K_, GimbalPose(sample.q_WB, sample.p_WB_W), sample.p_WT_W);
  out.c_z_true_m = truth.depth_m;
  out.p_bar_g_true = truth.p_bar;

  if (!attitudes_.empty() && attitudes_.back().first > sample.t_s) {
    // The runner recorded attitudes ahead of this capture; keep the history as it is.
  } else {
    RecordAttitude(sample.t_s, sample.q_WB);
  }
  pending_.push_back(out);
  next_capture_time_s_ = sample.t_s + 1.0 / camera_.rate_hz;
}

// The detector on the rendered frame_: without a tracker, the whole frame's best detection
// (detected or not: one entry). With one, up to tracker.candidates detections (none when nothing
// is found) in a window around the track's prediction for this frame, or in the acquisition
// windows (AcquisitionWindows) when there is no track, or in the whole frame (as configured).
std::vector<Detection> CameraSensor::DetectRendered(const Eigen::Matrix3d& R_WC) {
  if (!tracker_) return {detector_->Detect(frame_)};
  const TrackerSearchConfig& s = config_.tracker.search;
  const int n = config_.tracker.candidates;
  const int in_w = config_.detector.input_size.at(0), in_h = config_.detector.input_size.at(1);
  // Where the track is predicted in this frame (turned from the track's orientation into this
  // frame's with tracker.stabilise); a prediction that has left the front of the camera is
  // searched for as if there were no track.
  Eigen::Vector2d predicted = Eigen::Vector2d::Zero();
  bool tracked = tracker_->HasTrack();
  if (tracked) {
    predicted = tracker_->PredictedCentre(1.0 / camera_.rate_hz);
    if (config_.tracker.stabilise)
      tracked = RotatedPixel(K_, R_WC.transpose() * R_WC_track_, predicted, &predicted);
  }
  if (tracked && s.crop) {
    const int w = std::max(1, static_cast<int>(std::lround(in_w * s.crop_scale)));
    const int h = std::max(1, static_cast<int>(std::lround(in_h * s.crop_scale)));
    const cv::Rect window = WindowAround(predicted, w, h, frame_.cols, frame_.rows);
    return DetectAllInWindow(detector_.get(), frame_, window, n);
  }
  if (!tracked && s.acquire != "full")
    return DetectAllTiled(detector_.get(), frame_,
                          AcquisitionWindows(config_.tracker, config_.detector, frame_.cols, frame_.rows),
                          config_.detector.nms_iou, n);
  return detector_->DetectAll(frame_, n);
}

void CameraSensor::Finish(SensorOutput* out) const {
  out->attitude_time_s = out->capture_time_s + config_.attitude_time_offset_s;
  out->q_WB_used = AttitudeAt(out->attitude_time_s);
  const GimbalConversion conv = ConvertToGimbal(camera_, out->q_WB_used, out->p_bar_s, mode_);
  out->strapdown_angles = conv.strapdown_angles;
  out->detected = out->strapdown.detected && conv.ok;
  if (out->detected) {
    out->p_bar_g = conv.p_bar_g;
    out->p_g_px = K_.focal_px * conv.p_bar_g;
  }
}

SensorOutput CameraSensor::Latest(double t_s) {
  while (!pending_.empty() && pending_.front().available_time_s <= t_s + 1e-12) {
    current_ = pending_.front();
    pending_.pop_front();
    Finish(&current_);
  }
  return current_;
}

std::vector<cv::Rect> AcquisitionWindows(const TrackerConfig& tracker, const DetectorConfig& detector,
                                         int frame_w, int frame_h) {
  if (tracker.search.acquire == "full") return {};
  std::vector<cv::Rect> windows = TileGrid(frame_w, frame_h, detector.input_size.at(0),
                                           detector.input_size.at(1), tracker.search.tile_overlap);
  if (tracker.search.acquire == "tiles_and_full") windows.emplace_back(0, 0, frame_w, frame_h);
  return windows;
}

cv::Mat RenderSnapshot(const CameraConfig& camera, const SensorConfig& sensor,
                       const SceneConfig& scene, const WorldSample& sample, Detection* detection) {
  std::unique_ptr<Renderer> renderer = CreateRenderer(sensor.render, camera, scene);
  cv::Mat frame = renderer->Render(SceneStateOf(sample), StrapdownPose(camera, sample.q_WB, sample.p_WB_W));
  const Detection d = CreateDetector(sensor.detector, sensor.base_dir)->Detect(frame);
  DrawDetectionOverlay(&frame, d, IntrinsicsOf(camera));
  if (detection != nullptr) *detection = d;
  return frame;
}

}  // namespace isim::render
