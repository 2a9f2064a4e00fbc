#include "isim/render/image_tracker.hpp"

#include <limits>

#include <Eigen/Dense>

#include "isim/base/errors.hpp"

namespace isim::render {

void ValidateTrackerConfig(const TrackerConfig& c) {
  if (c.confirm_hits < 1) throw FieldError("tracker.confirm_hits", "must be >= 1");
  if (c.confirm_window < c.confirm_hits)
    throw FieldError("tracker.confirm_window", "must be >= confirm_hits (" +
                                                   std::to_string(c.confirm_hits) + ")");
  if (c.max_coast_frames < 0) throw FieldError("tracker.max_coast_frames", "must be >= 0");
  if (!(c.gate_chi2 > 0.0)) throw FieldError("tracker.gate_chi2", "must be > 0");
  if (!(c.measurement_noise_px > 0.0))
    throw FieldError("tracker.measurement_noise_px", "must be > 0");
  if (!(c.process_noise_px_s2 >= 0.0))
    throw FieldError("tracker.process_noise_px_s2", "must be >= 0");
  if (!(c.initial_speed_px_s >= 0.0)) throw FieldError("tracker.initial_speed_px_s", "must be >= 0");
  if (!(c.search.crop_scale > 0.0)) throw FieldError("tracker.search.crop_scale", "must be > 0");
  if (c.search.acquire != "full" && c.search.acquire != "tiles" && c.search.acquire != "tiles_and_full")
    throw FieldError("tracker.search.acquire",
                     "expected 'full', 'tiles' or 'tiles_and_full', got '" + c.search.acquire + "'");
  if (!(c.search.tile_overlap >= 0.0 && c.search.tile_overlap <= 0.75))
    throw FieldError("tracker.search.tile_overlap", "must be in [0, 0.75]");
}

ImageTracker::ImageTracker(const TrackerConfig& config) : config_(config) {
  ValidateTrackerConfig(config_);
}

void ImageTracker::Predict(double dt, Eigen::Vector4d* x, Eigen::Matrix4d* P) const {
  Eigen::Matrix4d F = Eigen::Matrix4d::Identity();
  F(0, 2) = F(1, 3) = dt;
  const double qa = config_.process_noise_px_s2 * config_.process_noise_px_s2;
  const double q11 = qa * dt * dt * dt * dt / 4.0, q12 = qa * dt * dt * dt / 2.0, q22 = qa * dt * dt;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q(0, 0) = Q(1, 1) = q11;
  Q(0, 2) = Q(2, 0) = Q(1, 3) = Q(3, 1) = q12;
  Q(2, 2) = Q(3, 3) = q22;
  *x = F * x_;
  *P = F * P_ * F.transpose() + Q;
}

Eigen::Vector2d ImageTracker::PredictedCentre(double dt_s) const {
  return x_.head<2>() + dt_s * x_.tail<2>();
}

double ImageTracker::MahalanobisSquared(double dt_s, const Eigen::Vector2d& z) const {
  Eigen::Vector4d x;
  Eigen::Matrix4d P;
  Predict(dt_s, &x, &P);
  const double r = config_.measurement_noise_px * config_.measurement_noise_px;
  const Eigen::Matrix2d S = P.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d y = z - x.head<2>();
  return y.dot(S.ldlt().solve(y));
}

void ImageTracker::Start(const Detection& d) {
  state_ = config_.confirm_hits <= 1 ? TrackState::kConfirmed : TrackState::kTentative;
  x_ << d.centre_px, 0.0, 0.0;
  const double r = config_.measurement_noise_px * config_.measurement_noise_px;
  const double s = config_.initial_speed_px_s * config_.initial_speed_px_s;
  P_ = Eigen::Vector4d(r, r, s, s).asDiagonal();
  last_ = d;
  frames_ = 1;
  hits_ = 1;
  misses_ = 0;
}

TrackerFrame ImageTracker::Step(double dt_s, const std::vector<Detection>& candidates) {
  if (!(dt_s > 0.0)) throw InvariantError("ImageTracker::Step: dt must be positive");
  TrackerFrame out;
  if (state_ == TrackState::kNone) {
    // No track: the best-scoring candidate starts one.
    const Detection* best = nullptr;
    for (const Detection& d : candidates)
      if (d.detected && (best == nullptr || d.confidence > best->confidence)) best = &d;
    if (best != nullptr) {
      Start(*best);
      out.associated = true;
    }
  } else {
    Eigen::Vector4d x;
    Eigen::Matrix4d P;
    Predict(dt_s, &x, &P);
    const double r = config_.measurement_noise_px * config_.measurement_noise_px;
    const Eigen::Matrix2d S = P.topLeftCorner<2, 2>() + r * Eigen::Matrix2d::Identity();
    const Eigen::LDLT<Eigen::Matrix2d> S_ldlt = S.ldlt();
    // The candidate nearest in d², if inside the gate.
    const Detection* best = nullptr;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (const Detection& d : candidates) {
      if (!d.detected) continue;
      const Eigen::Vector2d y = d.centre_px - x.head<2>();
      const double d2 = y.dot(S_ldlt.solve(y));
      if (d2 < config_.gate_chi2 && d2 < best_d2) {
        best = &d;
        best_d2 = d2;
      }
    }
    x_ = x;
    P_ = P;
    ++frames_;
    if (best != nullptr) {
      // Kalman update with H = [I 0]: K = P Hᵀ S⁻¹.
      const Eigen::Matrix<double, 4, 2> K = S_ldlt.solve(P.topRows<2>()).transpose();
      x_ += K * (best->centre_px - x.head<2>());
      P_ = P - K * P.topRows<2>();
      P_ = 0.5 * (P_ + P_.transpose());
      last_ = *best;
      ++hits_;
      misses_ = 0;
      out.associated = true;
    } else {
      ++misses_;
    }
    if (state_ == TrackState::kTentative) {
      if (hits_ >= config_.confirm_hits && frames_ <= config_.confirm_window) {
        state_ = TrackState::kConfirmed;
      } else if (hits_ + (config_.confirm_window - frames_) < config_.confirm_hits) {
        state_ = TrackState::kNone;  // cannot reach confirm_hits any more
      }
    } else if (best == nullptr) {
      out.coasted = misses_ <= config_.max_coast_frames;
      if (misses_ >= config_.max_coast_frames) state_ = TrackState::kNone;
    }
  }
  out.state = state_;
  // What the sensor reports: a confirmed track's measurement, or its prediction when coasted.
  if (out.associated && state_ == TrackState::kConfirmed) {
    out.detection = last_;
  } else if (out.coasted) {
    out.detection = last_;
    const Eigen::Vector2d shift = x_.head<2>() - last_.centre_px;
    out.detection.centre_px = x_.head<2>();
    out.detection.bbox_px += Eigen::Vector4d(shift.x(), shift.y(), shift.x(), shift.y());
  }
  return out;
}

}  // namespace isim::render
