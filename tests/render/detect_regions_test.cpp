// Detection in a window and by tiles (no GL): the window geometry, and the HSV detector's
// window/tile results against its full-frame result on a synthetic frame.
#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "isim/base/errors.hpp"
#include "isim/render/detect_regions.hpp"
#include "isim/render/target_detector.hpp"

namespace isim::render {
namespace {

// Sky and grass, a red disc of radius r at (cu, cv).
cv::Mat FrameWithDisc(double cu, double cv_, double r) {
  cv::Mat img(720, 1280, CV_8UC3);
  img(cv::Rect(0, 0, 1280, 360)).setTo(cv::Scalar(230, 200, 150));
  img(cv::Rect(0, 360, 1280, 360)).setTo(cv::Scalar(40, 120, 60));
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      if ((u - cu) * (u - cu) + (v - cv_) * (v - cv_) <= r * r) img.at<cv::Vec3b>(v, u) = {13, 15, 220};
  return img;
}

TEST(DetectRegions, WindowIsCentredAndClampedInsideTheFrame) {
  // Centred: pixel centres x0 .. x0 + w - 1 average to the centre.
  EXPECT_EQ(WindowAround({640.5, 360.5}, 512, 288, 1280, 720), cv::Rect(385, 217, 512, 288));
  EXPECT_EQ(WindowAround({639.6, 359.4}, 512, 288, 1280, 720), cv::Rect(384, 216, 512, 288));
  EXPECT_EQ(WindowAround({10, 700}, 512, 288, 1280, 720), cv::Rect(0, 432, 512, 288));
  EXPECT_EQ(WindowAround({5000, -300}, 512, 288, 1280, 720), cv::Rect(768, 0, 512, 288));
  // Larger than the frame: the frame.
  EXPECT_EQ(WindowAround({100, 100}, 2000, 1000, 1280, 720), cv::Rect(0, 0, 1280, 720));
}

TEST(DetectRegions, TilesCoverTheFrameWithTheOverlap) {
  const std::vector<cv::Rect> tiles = TileGrid(1280, 720, 512, 288, 0.25);
  // Strides 384 and 216: x 0, 384, 768; y 0, 216, 432.
  ASSERT_EQ(tiles.size(), 9u);
  cv::Mat covered(720, 1280, CV_8U, cv::Scalar(0));
  for (const cv::Rect& t : tiles) {
    EXPECT_EQ(t & cv::Rect(0, 0, 1280, 720), t);
    covered(t).setTo(255);
  }
  EXPECT_EQ(cv::countNonZero(covered), 1280 * 720);
  EXPECT_EQ(tiles.back(), cv::Rect(768, 432, 512, 288));
  EXPECT_EQ(TileGrid(400, 200, 512, 288, 0.25), std::vector<cv::Rect>{cv::Rect(0, 0, 400, 200)});
}

// The HSV detector sees the same pixels in a window: the same centre and box up to the shift,
// to floating-point rounding; a window without the disc finds nothing; tiles find it too.
TEST(DetectRegions, HsvWindowAndTilesEqualTheFullFrameDetection) {
  const std::unique_ptr<TargetDetector> hsv = CreateDetector(DetectorConfig{}, "");
  for (const Eigen::Vector2d& c : {Eigen::Vector2d(700.3, 300.6), Eigen::Vector2d(20.5, 700.2),
                                   Eigen::Vector2d(1100.0, 400.0)}) {
    const cv::Mat frame = FrameWithDisc(c.x(), c.y(), 6.0);
    const Detection full = hsv->Detect(frame);
    ASSERT_TRUE(full.detected);
    const Detection win = DetectInWindow(hsv.get(), frame, WindowAround(c + Eigen::Vector2d(40, -30), 512, 288, 1280, 720));
    ASSERT_TRUE(win.detected);
    EXPECT_LT((win.centre_px - full.centre_px).norm(), 1e-6);
    EXPECT_LT((win.bbox_px - full.bbox_px).norm(), 1e-6);
    const Detection tiled = DetectTiled(hsv.get(), frame, TileGrid(1280, 720, 512, 288, 0.25), 0.45);
    ASSERT_TRUE(tiled.detected);
    EXPECT_LT((tiled.centre_px - full.centre_px).norm(), 1e-6);
  }
  const cv::Mat frame = FrameWithDisc(1100, 600, 6.0);
  EXPECT_FALSE(DetectInWindow(hsv.get(), frame, cv::Rect(0, 0, 512, 288)).detected);
  EXPECT_THROW(DetectInWindow(hsv.get(), frame, cv::Rect(900, 500, 512, 288)), InvariantError);
}

TEST(DetectRegions, SuppressionKeepsTheBestOfOverlappingBoxes) {
  auto box = [](double x, double conf) {
    Detection d;
    d.detected = true;
    d.bbox_px = {x, 0, x + 10, 10};
    d.centre_px = {x + 5, 5};
    d.confidence = conf;
    return d;
  };
  const std::vector<Detection> kept = SuppressDetections({box(0, 0.5), box(1, 0.9), box(50, 0.7), Detection{}}, 0.45);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(kept[0].confidence, 0.9);
  EXPECT_DOUBLE_EQ(kept[1].confidence, 0.7);
}

}  // namespace
}  // namespace isim::render
