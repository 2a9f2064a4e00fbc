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
  const cv::Rect frame(0, 0, 1280, 720);  // one window for all: plain NMS
  const std::vector<Detection> kept = MergeWindowDetections(
      {{box(0, 0.5), frame}, {box(1, 0.9), frame}, {box(50, 0.7), frame}, {Detection{}, frame}}, frame.size(), 0.45);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_DOUBLE_EQ(kept[0].confidence, 0.9);
  EXPECT_DOUBLE_EQ(kept[1].confidence, 0.7);
}

Detection Box(double u0, double v0, double u1, double v1, double conf) {
  Detection d;
  d.detected = true;
  d.bbox_px = {u0, v0, u1, v1};
  d.centre_px = {0.5 * (u0 + u1), 0.5 * (v0 + v1)};
  d.confidence = conf;
  return d;
}

TEST(DetectRegions, WindowCutsABoxAtItsInnerEdgesOnly) {
  const cv::Size frame(1280, 720);
  const cv::Rect tile(384, 216, 512, 288);  // edges at 383.5, 215.5, 895.5, 503.5
  EXPECT_FALSE(CutByWindow({400, 300, 410, 310}, tile, frame));
  EXPECT_TRUE(CutByWindow({383.5, 300, 393, 310}, tile, frame));
  EXPECT_TRUE(CutByWindow({880, 300, 895.0, 310}, tile, frame));
  EXPECT_TRUE(CutByWindow({400, 495, 410, 503.5}, tile, frame));
  // An edge on the frame's edge cuts nothing the frame does not: the corner tile, the whole frame.
  EXPECT_FALSE(CutByWindow({-0.5, -0.5, 10, 10}, cv::Rect(0, 0, 512, 288), frame));
  EXPECT_TRUE(CutByWindow({500, 10, 511.5, 20}, cv::Rect(0, 0, 512, 288), frame));
  EXPECT_FALSE(CutByWindow({-0.5, 700, 20, 719.5}, cv::Rect(0, 0, 1280, 720), frame));
}

// A far balloon: the shrunk whole frame's box is 2 px off and more confident, IoU 0.28 with the
// tile's: one detection, the tile's. A near balloon that a tile cuts: the whole frame's box. Two
// objects apart stay two, in confidence order.
TEST(DetectRegions, MergeTakesTheFinestWindowThatDoesNotCutTheBox) {
  const cv::Size frame(1280, 720);
  const cv::Rect tile(384, 216, 512, 288), whole(0, 0, 1280, 720);
  const Detection far_tile = Box(508.4, 299.7, 513.4, 304.2, 0.90), far_whole = Box(509.7, 300.6, 515.1, 306.0, 0.99);
  std::vector<Detection> m = MergeWindowDetections({{far_whole, whole}, {far_tile, tile}}, frame, 0.45);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].bbox_px, far_tile.bbox_px);
  EXPECT_DOUBLE_EQ(m[0].confidence, 0.90);
  // The tile sees the left part of a balloon that crosses its right edge (895.5); the whole frame all of it.
  const Detection near_tile = Box(860, 300, 895.4, 360, 0.99), near_whole = Box(860, 300, 921, 361, 0.95);
  m = MergeWindowDetections({{near_tile, tile}, {near_whole, whole}}, frame, 0.45);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].bbox_px, near_whole.bbox_px);
  // Both whole in two windows of one size: the more confident.
  const cv::Rect other(0, 216, 512, 288);
  m = MergeWindowDetections({{Box(450, 300, 456, 306, 0.7), other}, {Box(450.5, 300, 456.5, 306, 0.8), tile}}, frame, 0.45);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].confidence, 0.8);
  // A small balloon before a large red roof, both whole in one tile: two objects, though the
  // roof's box holds the balloon's centre.
  m = MergeWindowDetections({{Box(400, 300, 460, 340, 0.9), tile}, {Box(428, 318, 434, 324, 0.8), tile}}, frame, 0.45);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[1].confidence, 0.8);
  // Apart: both, the groups in the order of their best confidence; undetected entries ignored.
  m = MergeWindowDetections({{far_tile, tile}, {Box(100, 100, 110, 110, 0.95), whole}, {Detection{}, tile}}, frame, 0.45);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_DOUBLE_EQ(m[0].confidence, 0.95);
  EXPECT_EQ(m[1].bbox_px, far_tile.bbox_px);
}

}  // namespace
}  // namespace isim::render
