// The colour check on detector boxes (colour_check.hpp): the contrast hue against OpenCV's own
// HSV hue of the same contrast, its invariance to haze-like blending and partial coverage, and
// the checked detector's filtering.
#include "isim/render/colour_check.hpp"

#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "isim/render/target_detector.hpp"

namespace isim::render {
namespace {

const cv::Vec3b kSky(234, 212, 188);  // BGR: the daylight sky near the horizon
const cv::Vec3b kGrass(50, 120, 80);

// A frame of `bg` with a w x h patch at (x, y) of colour a * bgr + (1 - a) * bg, rounded.
cv::Mat Patch(const cv::Vec3d& bgr, double a, int x = 40, int y = 30, int w = 4, int h = 4,
              const cv::Vec3b& bg = kSky) {
  cv::Mat img(80, 100, CV_8UC3, cv::Scalar(bg[0], bg[1], bg[2]));
  cv::Vec3b c;
  for (int k = 0; k < 3; ++k) c[k] = cv::saturate_cast<uchar>(a * bgr[k] + (1.0 - a) * bg[k]);
  img(cv::Rect(x, y, w, h)).setTo(cv::Scalar(c[0], c[1], c[2]));
  return img;
}

// The box of that patch (continuous pixel edges).
Eigen::Vector4d BoxOf(int x = 40, int y = 30, int w = 4, int h = 4) {
  return {x - 0.5, y - 0.5, x + w - 0.5, y + h - 0.5};
}

// OpenCV's HSV hue of the contrast `patch - sky`, shifted to be non-negative (hue does not
// change when a constant is added to all channels), in (-180, 180].
double OpenCvHue(const cv::Mat& img, int x, int y) {
  const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
  cv::Vec3f d;
  for (int k = 0; k < 3; ++k) d[k] = static_cast<float>(p[k]) - static_cast<float>(kSky[k]);
  const float lo = std::min({d[0], d[1], d[2]});
  cv::Mat px(1, 1, CV_32FC3, cv::Scalar(d[0] - lo, d[1] - lo, d[2] - lo)), hsv;
  cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
  const double h = hsv.at<cv::Vec3f>(0, 0)[0];
  return h > 180.0 ? h - 360.0 : h;
}

const cv::Vec3d kRed(20, 25, 200), kDarkRed(8, 8, 40), kYellow(25, 205, 240), kBlue(215, 90, 40),
    kGrey(128, 128, 128), kBlack(0, 0, 0);

TEST(ColourCheck, ContrastHueIsOpenCvsHueOfTheBoxMinusItsRing) {
  for (const cv::Vec3d& c : {kRed, kDarkRed, kYellow, kBlue, kGrey, kBlack})
    for (double a : {1.0, 0.6, 0.3}) {
      const cv::Mat img = Patch(c, a);
      const std::optional<double> hue = ContrastHueDeg(img, BoxOf(), 3);
      ASSERT_TRUE(hue.has_value());
      EXPECT_NEAR(*hue, OpenCvHue(img, 41, 31), 1e-3) << c << " a " << a;
    }
}

// Haze and partial coverage blend the balloon with what is behind it: the contrast shrinks but
// keeps its hue (to the rounding of 8-bit pixels), so red stays red where its pixels look blue.
TEST(ColourCheck, BlendingWithTheBackgroundKeepsTheHue) {
  const double red = *ContrastHueDeg(Patch(kRed, 1.0), BoxOf(), 3);
  const cv::Mat faint = Patch(kRed, 0.15);
  const cv::Vec3b p = faint.at<cv::Vec3b>(31, 41);
  EXPECT_GT(p[0], p[2]);  // the faint red balloon's pixels are bluer than red ...
  EXPECT_NEAR(*ContrastHueDeg(faint, BoxOf(), 3), red, 3.0);  // ... its contrast is red
  EXPECT_LT(std::abs(red), 10.0);
  EXPECT_LT(std::abs(*ContrastHueDeg(Patch(kDarkRed, 0.5), BoxOf(), 3)), 25.0);
  EXPECT_GT(*ContrastHueDeg(Patch(kYellow, 0.25), BoxOf(), 3), 40.0);  // outside [-60, 30]
  EXPECT_LT(*ContrastHueDeg(Patch(kBlue, 0.5), BoxOf(), 3), -100.0);
  // Against grass, the green taken away turns red's contrast magenta: negative, inside the
  // default range.
  const double on_grass = *ContrastHueDeg(Patch(kRed, 0.5, 40, 30, 4, 4, kGrass), BoxOf(), 3);
  EXPECT_LT(on_grass, -10.0);
  EXPECT_GT(on_grass, -60.0);
  // Grey and black against the blue sky: the sky's blue taken away, orange, 25-30 degrees (the
  // default range's top is 30: they pass, the check is on colour, not on shape).
  EXPECT_NEAR(*ContrastHueDeg(Patch(kGrey, 1.0), BoxOf(), 3), 28.7, 0.5);
  EXPECT_NEAR(*ContrastHueDeg(Patch(kBlack, 1.0), BoxOf(), 3), 28.7, 0.5);
}

TEST(ColourCheck, RingIsTheMedianAroundTheGrownBox) {
  // A green stripe through a third of the ring moves no channel's median.
  cv::Mat img = Patch(kRed, 1.0);
  const double clean = *ContrastHueDeg(img, BoxOf(), 3);
  img(cv::Rect(35, 25, 14, 4)).setTo(cv::Scalar(30, 160, 40));  // rows 25..28: the ring's top
  EXPECT_DOUBLE_EQ(*ContrastHueDeg(img, BoxOf(), 3), clean);
  // The 1 px band just outside the box (anti-aliasing) is in neither the box nor the ring: a
  // blue fringe there changes nothing.
  cv::Mat fringe = Patch(kRed, 1.0);
  cv::rectangle(fringe, cv::Rect(39, 29, 6, 6), cv::Scalar(255, 0, 0));
  EXPECT_DOUBLE_EQ(*ContrastHueDeg(fringe, BoxOf(), 3), clean);
  // A sub-pixel box is judged on the 3x3 around its centre.
  const cv::Mat three = Patch(kRed, 1.0, 40, 30, 3, 3);
  EXPECT_DOUBLE_EQ(*ContrastHueDeg(three, {40.9, 30.9, 41.1, 31.1}, 3),
                   *ContrastHueDeg(three, BoxOf(40, 30, 3, 3), 3));
}

TEST(ColourCheck, NoHueWithoutChromaOrPixels) {
  // The patch is the sky made brighter by the same amount in every channel: no chroma.
  cv::Mat img(80, 100, CV_8UC3, cv::Scalar(kSky[0], kSky[1], kSky[2]));
  img(cv::Rect(40, 30, 4, 4)).setTo(cv::Scalar(kSky[0] + 20, kSky[1] + 20, kSky[2] + 20));
  EXPECT_FALSE(ContrastHueDeg(img, BoxOf(), 3).has_value());
  EXPECT_FALSE(ContrastHueDeg(img, {500, 500, 510, 510}, 3).has_value());  // off the image
  EXPECT_FALSE(ContrastHueDeg(img, {-0.5, -0.5, 99.5, 79.5}, 3).has_value());  // no ring
  EXPECT_FALSE(ContrastHueDeg(img, {NAN, 0, 1, 1}, 3).has_value());
  EXPECT_FALSE(ContrastHueDeg(img, {1e300, 1e300, 2e300, 2e300}, 3).has_value());
  EXPECT_FALSE(ContrastHueDeg(img, {-2e300, -2e300, -1e300, -1e300}, 3).has_value());
  // BGRA is read as BGR.
  cv::Mat bgra;
  cv::cvtColor(Patch(kRed, 1.0), bgra, cv::COLOR_BGR2BGRA);
  EXPECT_DOUBLE_EQ(*ContrastHueDeg(bgra, BoxOf(), 3), *ContrastHueDeg(Patch(kRed, 1.0), BoxOf(), 3));
}

// A detector that lists fixed boxes, best first.
class FixedBoxes : public TargetDetector {
 public:
  explicit FixedBoxes(std::vector<Eigen::Vector4d> boxes) : boxes_(std::move(boxes)) {}
  Detection Detect(const cv::Mat& image) override {
    const std::vector<Detection> all = DetectAll(image, 1);
    return all.empty() ? Detection{} : all.front();
  }
  std::vector<Detection> DetectAll(const cv::Mat&, int max_count) override {
    std::vector<Detection> out;
    for (const Eigen::Vector4d& b : boxes_) {
      if (static_cast<int>(out.size()) >= max_count) break;
      Detection d;
      d.detected = true;
      d.bbox_px = b;
      d.centre_px = 0.5 * (b.head<2>() + b.tail<2>());
      out.push_back(d);
    }
    return out;
  }

 private:
  std::vector<Eigen::Vector4d> boxes_;
};

TEST(ColourCheck, CheckedDetectorKeepsTheRedContrastsInOrder) {
  // Yellow, red, blue and a second red balloon, faint as far ones are.
  cv::Mat img(80, 100, CV_8UC3, cv::Scalar(kSky[0], kSky[1], kSky[2]));
  const int xs[] = {10, 30, 50, 70};
  const cv::Vec3d colours[] = {kYellow, kRed, kBlue, kRed};
  std::vector<Eigen::Vector4d> boxes;
  for (int i = 0; i < 4; ++i) {
    Patch(colours[i], 0.3)(cv::Rect(40, 30, 4, 4)).copyTo(img(cv::Rect(xs[i], 30, 4, 4)));
    boxes.push_back(BoxOf(xs[i], 30));
  }
  ColourCheckConfig config;
  config.enabled = true;
  std::unique_ptr<TargetDetector> checked =
      WithColourCheck(std::make_unique<FixedBoxes>(boxes), config);
  const std::vector<Detection> kept = checked->DetectAll(img, 5);
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].bbox_px, boxes[1]);
  EXPECT_EQ(kept[1].bbox_px, boxes[3]);
  ASSERT_EQ(checked->DetectAll(img, 1).size(), 1u);
  EXPECT_EQ(checked->Detect(img).bbox_px, boxes[1]);
  // Wide open, every box with a hue passes.
  config.min_hue_deg = -180.0;
  config.max_hue_deg = 180.0;
  EXPECT_EQ(WithColourCheck(std::make_unique<FixedBoxes>(boxes), config)->DetectAll(img, 5).size(), 4u);
  // Nothing red: nothing detected.
  EXPECT_FALSE(WithColourCheck(std::make_unique<FixedBoxes>(std::vector<Eigen::Vector4d>{boxes[0], boxes[2]}),
                               ColourCheckConfig{true, -60.0, 30.0, 3})
                   ->Detect(img)
                   .detected);
}

}  // namespace
}  // namespace isim::render
