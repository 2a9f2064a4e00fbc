// Red-balloon detector on synthetic frames (no GL).
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "isim/render/hsv_detector.hpp"
#include "isim/base/errors.hpp"

namespace isim::render {
namespace {

cv::Mat Background(int w = 1280, int h = 720) {
  cv::Mat img(h, w, CV_8UC3);
  // Sky above, grass below, a few white lines: nothing red.
  img(cv::Rect(0, 0, w, h / 2)).setTo(cv::Scalar(230, 200, 150));
  img(cv::Rect(0, h / 2, w, h - h / 2)).setTo(cv::Scalar(40, 120, 60));
  for (int x = 0; x < w; x += 97) cv::line(img, {x, h / 2}, {x + 200, h}, cv::Scalar(210, 220, 215), 2);
  return img;
}

// Paints the pixels whose centres fall inside the circle, shaded darker towards one side, with
// an optional white highlight; rgb in 0..1.
void PaintDisc(cv::Mat* img, double cu, double cv_, double r, const cv::Vec3d& rgb,
               bool highlight = false) {
  for (int v = std::max(0, int(cv_ - r - 1)); v <= std::min(img->rows - 1, int(cv_ + r + 1)); ++v)
    for (int u = std::max(0, int(cu - r - 1)); u <= std::min(img->cols - 1, int(cu + r + 1)); ++u) {
      const double du = u - cu, dv = v - cv_;
      if (du * du + dv * dv > r * r) continue;
      const double shade = 0.45 + 0.55 * std::max(0.0, 0.5 - 0.5 * (du + dv) / r);
      cv::Vec3d c = rgb * shade;
      if (highlight && (du + 0.3 * r) * (du + 0.3 * r) + (dv + 0.3 * r) * (dv + 0.3 * r) < 0.04 * r * r)
        c += cv::Vec3d(0.25, 0.25, 0.25);
      img->at<cv::Vec3b>(v, u) = cv::Vec3b(cv::saturate_cast<uchar>(255 * c[2]),
                                           cv::saturate_cast<uchar>(255 * c[1]),
                                           cv::saturate_cast<uchar>(255 * c[0]));
    }
}

const cv::Vec3d kRed(0.86, 0.06, 0.05);
const cv::Vec3d kReddishBrown(0.55, 0.27, 0.17);

TEST(Detector, FusedHsvMaskMatchesOpenCvReference) {
  // Every 4th value of each channel: 64^3 colours.
  cv::Mat img(512, 512, CV_8UC3);
  int i = 0;
  for (int b = 0; b < 256; b += 4)
    for (int g = 0; g < 256; g += 4)
      for (int r = 0; r < 256; r += 4, ++i) img.at<cv::Vec3b>(i / 512, i % 512) = cv::Vec3b(b, g, r);
  const DetectorConfig cfg;
  const cv::Mat fused = RedMask(img, cfg), ref = ReferenceRedMask(img, cfg);
  const int positives = cv::countNonZero(ref);
  cv::Mat diff;
  cv::bitwise_xor(fused, ref, diff);
  EXPECT_GT(positives, 1000);
  // A mismatch is allowed only for a colour exactly on a threshold, where float rounding in
  // OpenCV's conversion may fall either way.
  int off_threshold = 0, mismatches = 0;
  for (int k = 0; k < img.rows * img.cols; ++k) {
    if (!diff.at<uchar>(k / img.cols, k % img.cols)) continue;
    ++mismatches;
    const cv::Vec3b p = img.at<cv::Vec3b>(k / img.cols, k % img.cols);
    const double b = p[0], g = p[1], r = p[2], chroma = r - std::min(g, b);
    auto near = [](double a, double x) { return std::abs(a - x) < 1e-4; };
    const bool on = chroma > 0 && (near(60.0 * (g - b) / chroma, cfg.hue_max_deg) ||
                                   near(360.0 - 60.0 * (b - g) / chroma, cfg.hue_min_deg) ||
                                   near(chroma / r, cfg.sat_min));
    if (!on) ++off_threshold;
  }
  EXPECT_EQ(off_threshold, 0) << mismatches << " mismatches of " << positives;
}

TEST(Detector, FindsDiscWithSubPixelCentreAndArea) {
  RedBalloonDetector det;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  for (double r : {1.7, 2.5, 3.0, 5.0, 10.0, 40.0}) {
    for (int k = 0; k < 5; ++k) {
      cv::Mat img = Background();
      const double cu = 300 + 600 * frac(rng), cv_ = 100 + 500 * frac(rng);
      PaintDisc(&img, cu, cv_, r, kRed, true);
      const Detection d = det.Detect(img);
      ASSERT_TRUE(d.detected) << "r=" << r;
      EXPECT_NEAR(d.centre_px.x(), cu, r >= 3 ? 0.25 : 0.5) << "r=" << r;
      EXPECT_NEAR(d.centre_px.y(), cv_, r >= 3 ? 0.25 : 0.5) << "r=" << r;
      if (r >= 3.0) {
        EXPECT_NEAR(d.area_px2 / (M_PI * r * r), 1.0, 0.10) << "r=" << r;
      }
      EXPECT_LE(d.bbox_px(0), cu - r + 0.5);
      EXPECT_GE(d.bbox_px(2), cu + r - 0.5);
      EXPECT_GT(d.confidence, 0.0);
      EXPECT_LE(d.confidence, 1.0);
    }
  }
}

// The camera sensor hands the detector the renderer's BGRA read-back: the alpha channel must
// change nothing, down to the last bit of every field and of the mask.
TEST(Detector, BgraInputGivesTheSameDetectionAsBgr) {
  RedBalloonDetector det_bgr, det_bgra;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  int detected = 0;
  for (int k = 0; k < 30; ++k) {
    cv::Mat img = Background();
    const int n = k % 3;  // 0, 1 or 2 balloons, one reddish-brown decoy
    for (int i = 0; i < n; ++i)
      PaintDisc(&img, 20 + 1240 * frac(rng), 20 + 680 * frac(rng), 1.5 + 30 * frac(rng), kRed,
                i == 0);
    PaintDisc(&img, 20 + 1240 * frac(rng), 400 + 300 * frac(rng), 12, kReddishBrown);
    cv::Mat bgra;
    cv::cvtColor(img, bgra, cv::COLOR_BGR2BGRA);
    // Any alpha: the read-back's is 255, but nothing may depend on it.
    bgra.forEach<cv::Vec4b>([](cv::Vec4b& p, const int* pos) { p[3] = uchar(pos[0] * 7 + pos[1]); });
    const Detection a = det_bgr.Detect(img), b = det_bgra.Detect(bgra);
    ASSERT_EQ(a.detected, b.detected) << "frame " << k;
    detected += a.detected;
    EXPECT_EQ(a.centre_px, b.centre_px) << "frame " << k;
    EXPECT_EQ(a.bbox_px, b.bbox_px) << "frame " << k;
    EXPECT_EQ(a.area_px2, b.area_px2) << "frame " << k;
    EXPECT_EQ(a.confidence, b.confidence) << "frame " << k;
    cv::Mat diff;
    cv::absdiff(RedMask(img, DetectorConfig{}), RedMask(bgra, DetectorConfig{}), diff);
    EXPECT_EQ(cv::countNonZero(diff), 0) << "frame " << k;
  }
  EXPECT_GE(detected, 15);
}

TEST(Detector, OtherImageTypesAreRejected) {
  RedBalloonDetector det;
  EXPECT_THROW(det.Detect(cv::Mat(72, 128, CV_8UC1, cv::Scalar(0))), InvariantError);
  EXPECT_THROW(det.Detect(cv::Mat(72, 128, CV_32FC3, cv::Scalar(0))), InvariantError);
}

TEST(Detector, BothHueEndsCountAsRed) {
  RedBalloonDetector det;
  cv::Mat img = Background();
  PaintDisc(&img, 400, 300, 12, cv::Vec3d(0.85, 0.05, 0.15));  // hue ≈ 353°
  EXPECT_TRUE(det.Detect(img).detected);
  img = Background();
  PaintDisc(&img, 400, 300, 12, cv::Vec3d(0.85, 0.15, 0.05));  // hue ≈ 7°
  EXPECT_TRUE(det.Detect(img).detected);
}

TEST(Detector, NoDetectionWithoutRed) {
  RedBalloonDetector det;
  EXPECT_FALSE(det.Detect(Background()).detected);
  cv::Mat img = Background();
  PaintDisc(&img, 500, 300, 15, cv::Vec3d(0.95, 0.55, 0.1));  // orange, hue ≈ 30°
  PaintDisc(&img, 700, 300, 15, cv::Vec3d(0.8, 0.1, 0.7));    // magenta, hue ≈ 306°
  PaintDisc(&img, 900, 300, 15, cv::Vec3d(0.5, 0.45, 0.45));  // greyish pink, low saturation
  EXPECT_FALSE(det.Detect(img).detected);
}

TEST(Detector, IgnoresReddishBrownUnderAnyLighting) {
  RedBalloonDetector det;
  for (double light : {0.3, 0.6, 1.0, 1.4}) {
    cv::Mat img = Background();
    PaintDisc(&img, 640, 360, 25, kReddishBrown * light);
    cv::rectangle(img, cv::Rect(200, 100, 12, 300),
                  cv::Scalar(255 * 0.17 * light, 255 * 0.27 * light, 255 * 0.55 * light), cv::FILLED);
    EXPECT_FALSE(det.Detect(img).detected) << "light " << light;
  }
}

TEST(Detector, RejectsElongatedRedAndPrefersTheRoundBlob) {
  RedBalloonDetector det;
  cv::Mat img = Background();
  cv::rectangle(img, cv::Rect(100, 100, 8, 200), cv::Scalar(13, 15, 220), cv::FILLED);  // red pole
  EXPECT_FALSE(det.Detect(img).detected);
  PaintDisc(&img, 800.3, 400.6, 6, kRed);
  const Detection d = det.Detect(img);
  ASSERT_TRUE(d.detected);
  EXPECT_NEAR(d.centre_px.x(), 800.3, 0.3);
  EXPECT_NEAR(d.centre_px.y(), 400.6, 0.3);
}

TEST(Detector, PicksTheLargerOfTwoBalloons) {
  RedBalloonDetector det;
  cv::Mat img = Background();
  PaintDisc(&img, 300, 300, 4, kRed);
  PaintDisc(&img, 900, 500, 9, kRed);
  const Detection d = det.Detect(img);
  ASSERT_TRUE(d.detected);
  EXPECT_NEAR(d.centre_px.x(), 900, 0.3);
}

TEST(Detector, HighlightHoleIsFilled) {
  RedBalloonDetector det;
  cv::Mat img = Background();
  PaintDisc(&img, 500, 300, 20, kRed);
  cv::circle(img, {495, 295}, 4, cv::Scalar(255, 255, 255), cv::FILLED);
  const Detection d = det.Detect(img);
  ASSERT_TRUE(d.detected);
  EXPECT_NEAR(d.area_px2 / (M_PI * 400), 1.0, 0.05);
  EXPECT_NEAR(d.centre_px.x(), 500, 0.2);
}

TEST(Detector, StateDoesNotLeakBetweenFrames) {
  RedBalloonDetector det;
  cv::Mat a = Background();
  PaintDisc(&a, 640, 360, 10, kRed);
  ASSERT_TRUE(det.Detect(a).detected);
  EXPECT_FALSE(det.Detect(Background()).detected);
  // Sizes that are not multiples of the tile edge, balloon on the border.
  cv::Mat odd = Background(637, 359);
  PaintDisc(&odd, 633, 355, 6, kRed);
  const Detection d = det.Detect(odd);
  ASSERT_TRUE(d.detected);
  EXPECT_GT(d.centre_px.x(), 630);
}

TEST(Detector, EvenKernelIsBadInput) {
  DetectorConfig c;
  c.close_kernel_px = 4;
  EXPECT_THROW(RedBalloonDetector{c}, InputError);
}

TEST(Detector, OverlayDrawsSomething) {
  cv::Mat img = Background();
  PaintDisc(&img, 640, 300, 5, kRed);
  const cv::Mat before = img.clone();
  RedBalloonDetector det;
  const Detection d = det.Detect(img);
  Intrinsics K;
  DrawDetectionOverlay(&img, d, K);
  cv::Mat diff;
  cv::absdiff(img, before, diff);
  EXPECT_GT(cv::countNonZero(diff.reshape(1)), 100);
}

}  // namespace
}  // namespace isim::render
