// The image-space tracker against synthetic tracks with known answers: convergence on a
// constant-velocity target, coasting and loss on dropouts, gating of a distractor, N-of-M start.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "isim/base/errors.hpp"
#include "isim/base/random.hpp"
#include "isim/render/image_tracker.hpp"

namespace isim::render {
namespace {

constexpr double kDt = 0.1;  // 10 Hz camera

Detection At(const Eigen::Vector2d& c, double confidence = 0.9) {
  Detection d;
  d.detected = true;
  d.centre_px = c;
  d.bbox_px = {c.x() - 2, c.y() - 2, c.x() + 2, c.y() + 2};
  d.area_px2 = 16;
  d.confidence = confidence;
  return d;
}

Eigen::Vector2d Truth(int k, const Eigen::Vector2d& p0 = {300, 200},
                      const Eigen::Vector2d& v = {40, -25}) {
  return p0 + k * kDt * v;
}

TrackerConfig Config(double sigma_m, double sigma_a) {
  TrackerConfig c;
  c.enabled = true;
  c.measurement_noise_px = sigma_m;
  c.process_noise_px_s2 = sigma_a;
  c.confirm_hits = 1;
  c.confirm_window = 1;
  return c;
}

// Noise-free measurements of a constant-velocity point: the estimate becomes the truth (only the
// zero-velocity prior of std initial_speed_px_s pulls, and it is forgotten in a few frames).
TEST(ImageTracker, NoiseFreeConstantVelocityConvergesToTheTruth) {
  ImageTracker t(Config(1.0, 1.0));
  for (int k = 0; k < 50; ++k) t.Step(kDt, {At(Truth(k))});
  EXPECT_LT((t.x().head<2>() - Truth(49)).norm(), 1e-2);
  EXPECT_LT((t.x().tail<2>() - Eigen::Vector2d(40, -25)).norm(), 0.05);
}

// Noisy measurements (σ_m = 1.5 px, portable normal draws): the 99 % gate lets through about
// 99 % of the true measurements; after 200 frames the estimate is within 3σ of the truth per
// component, σ from the filter's own covariance, and that covariance is below what a single
// measurement gives (σ_m for position; σ_m √2 / dt for a two-frame velocity), so a filter that
// did not filter would fail.
TEST(ImageTracker, NoisyConstantVelocityWithinThreeSigmaOfTheTruth) {
  const double sigma_m = 1.5;
  ImageTracker t(Config(sigma_m, 0.5));
  std::mt19937_64 rng(DeriveSeed(7, 0));
  int outside = 0, gated_out = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d z = Truth(k) + Eigen::Vector2d(Normal(&rng, 0, sigma_m), Normal(&rng, 0, sigma_m));
    const TrackerFrame f = t.Step(kDt, {At(z)});
    ASSERT_TRUE(f.detection.detected) << "frame " << k;
    gated_out += !f.associated;
    if (k >= 20) {
      const Eigen::Vector4d truth(Truth(k).x(), Truth(k).y(), 40, -25);
      for (int i = 0; i < 4; ++i) outside += std::abs(t.x()(i) - truth(i)) > 3.0 * std::sqrt(t.P()(i, i));
    }
  }
  // 180 frames x 4 components at 3σ: about 0.3 % expected outside; allow 2 %.
  EXPECT_LE(outside, 14);
  // 1 % of 200 expected; 6 is beyond the binomial's 99.5 % quantile.
  EXPECT_LE(gated_out, 6);
  EXPECT_LT(std::sqrt(t.P()(0, 0)), sigma_m);
  EXPECT_LT(std::sqrt(t.P()(2, 2)), sigma_m * std::sqrt(2.0) / kDt / 3.0);
  const Eigen::Vector4d truth(Truth(199).x(), Truth(199).y(), 40, -25);
  EXPECT_LT((t.x().head<2>() - truth.head<2>()).norm(), 3.0 * sigma_m);
  EXPECT_LT((t.x().tail<2>() - truth.tail<2>()).norm(), 5.0);
}

// Dropouts: the coasted outputs are the constant-velocity prediction x + k dt v exactly; the
// track is lost at the max_coast_frames-th consecutive miss, and survives max_coast_frames - 1.
TEST(ImageTracker, CoastsOnThePredictionAndIsLostExactlyAfterMaxCoastFrames) {
  for (int max_coast : {0, 1, 4}) {
    TrackerConfig c = Config(1.0, 1.0);
    c.max_coast_frames = max_coast;
    ImageTracker t(c);
    for (int k = 0; k < 30; ++k) t.Step(kDt, {At(Truth(k))});
    const Eigen::Vector4d x = t.x();
    for (int miss = 1; miss <= max_coast; ++miss) {
      const TrackerFrame f = t.Step(kDt, {});
      ASSERT_TRUE(f.coasted) << max_coast << " miss " << miss;
      EXPECT_TRUE(f.detection.detected);
      EXPECT_FALSE(f.associated);
      EXPECT_LT((f.detection.centre_px - (x.head<2>() + miss * kDt * x.tail<2>())).norm(), 1e-9);
      EXPECT_EQ(f.state, miss < max_coast ? TrackState::kConfirmed : TrackState::kNone)
          << max_coast << " miss " << miss;
    }
    if (max_coast == 0) {
      const TrackerFrame f = t.Step(kDt, {});
      EXPECT_FALSE(f.coasted);
      EXPECT_FALSE(f.detection.detected);
      EXPECT_EQ(f.state, TrackState::kNone);
    }
    EXPECT_FALSE(t.HasTrack()) << max_coast;
  }
  // max_coast_frames - 1 misses, then the target again: the same track, associated.
  TrackerConfig c = Config(1.0, 1.0);
  c.max_coast_frames = 4;
  ImageTracker t(c);
  for (int k = 0; k < 30; ++k) t.Step(kDt, {At(Truth(k))});
  for (int k = 30; k < 33; ++k) EXPECT_TRUE(t.Step(kDt, {}).coasted);
  const TrackerFrame back = t.Step(kDt, {At(Truth(33))});
  EXPECT_TRUE(back.associated);
  EXPECT_FALSE(back.coasted);
  EXPECT_EQ(back.state, TrackState::kConfirmed);
  EXPECT_EQ(back.detection.centre_px, Truth(33));
}

// A distractor crossing the target's path, 40 px from the target at its nearest (frame 40),
// with a higher confidence:
// outside the gate every frame, never associated; the track reports the true target. Alone (the
// target missing) it is ignored too and the track coasts.
TEST(ImageTracker, DistractorOutsideTheGateIsNotAssociated) {
  TrackerConfig c = Config(1.5, 50.0);
  c.max_coast_frames = 3;
  ImageTracker t(c);
  for (int k = 0; k < 20; ++k) t.Step(kDt, {At(Truth(k))});
  for (int k = 20; k < 60; ++k) {
    // Moves at (-40, +25) px/s, the target at (40, -25): relative velocity (-80, 50) px/s; at
    // frame 40 it is 40 px from the target, perpendicular to that velocity.
    const Eigen::Vector2d off = -40.0 * Eigen::Vector2d(50, 80).normalized();
    const Eigen::Vector2d distractor = Truth(40) + off + (k - 40) * kDt * Eigen::Vector2d(-40, 25);
    ASSERT_GT((distractor - Truth(k)).norm(), 39.99);
    EXPECT_GT(t.MahalanobisSquared(kDt, distractor), c.gate_chi2) << "frame " << k;
    const bool target_seen = k % 10 != 5;  // the target drops out now and then
    std::vector<Detection> candidates = {At(distractor, 0.99)};
    if (target_seen) candidates.push_back(At(Truth(k), 0.6));
    const TrackerFrame f = t.Step(kDt, candidates);
    ASSERT_TRUE(f.detection.detected) << "frame " << k;
    EXPECT_EQ(f.associated, target_seen) << "frame " << k;
    EXPECT_EQ(f.coasted, !target_seen) << "frame " << k;
    EXPECT_LT((f.detection.centre_px - Truth(k)).norm(), target_seen ? 1e-12 : 3.0) << "frame " << k;
  }
}

// N of M: 2 of 3 confirms on hit-miss-hit, drops on hit-miss-miss; 1 of 1 confirms at once;
// nothing is reported before confirmation.
TEST(ImageTracker, StartsAfterConfirmHitsWithinConfirmWindow) {
  TrackerConfig c = Config(1.0, 50.0);
  c.confirm_hits = 2;
  c.confirm_window = 3;
  {
    ImageTracker t(c);
    TrackerFrame f = t.Step(kDt, {At(Truth(0))});
    EXPECT_EQ(f.state, TrackState::kTentative);
    EXPECT_FALSE(f.detection.detected);
    f = t.Step(kDt, {});
    EXPECT_EQ(f.state, TrackState::kTentative);
    EXPECT_FALSE(f.detection.detected);
    EXPECT_FALSE(f.coasted);
    f = t.Step(kDt, {At(Truth(2))});
    EXPECT_EQ(f.state, TrackState::kConfirmed);
    EXPECT_TRUE(f.detection.detected);
    EXPECT_EQ(f.detection.centre_px, Truth(2));
  }
  {
    ImageTracker t(c);
    t.Step(kDt, {At(Truth(0))});
    EXPECT_EQ(t.Step(kDt, {}).state, TrackState::kTentative);
    EXPECT_EQ(t.Step(kDt, {}).state, TrackState::kNone);
  }
  {
    // Hit, hit: confirmed at the second frame.
    ImageTracker t(c);
    t.Step(kDt, {At(Truth(0))});
    EXPECT_EQ(t.Step(kDt, {At(Truth(1))}).state, TrackState::kConfirmed);
  }
  c.confirm_hits = 3;
  {
    ImageTracker t(c);
    t.Step(kDt, {At(Truth(0))});
    EXPECT_EQ(t.Step(kDt, {At(Truth(1))}).state, TrackState::kTentative);
    EXPECT_EQ(t.Step(kDt, {At(Truth(2))}).state, TrackState::kConfirmed);
  }
  c.confirm_hits = 1;
  c.confirm_window = 1;
  {
    ImageTracker t(c);
    const TrackerFrame f = t.Step(kDt, {At(Truth(0))});
    EXPECT_EQ(f.state, TrackState::kConfirmed);
    EXPECT_TRUE(f.detection.detected);
  }
}

TEST(ImageTracker, ConfirmHitsAboveWindowIsAFieldError) {
  TrackerConfig c;
  c.confirm_hits = 4;
  c.confirm_window = 3;
  try {
    ImageTracker t(c);
    FAIL() << "no error";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.key(), "tracker.confirm_window");
  }
}

}  // namespace
}  // namespace isim::render
