// The ONNX detector's pure pieces (letterbox, decoders, NMS, mapping back to the frame) and the
// whole detector, against the known outputs of the tiny models in tests/render/data (written by
// tests/render/make_tiny_onnx.py, whose tables the expectations below repeat), loaded by cv::dnn.
#include <filesystem>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>
#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "isim/base/data_dir.hpp"
#include "isim/base/errors.hpp"
#include "isim/render/detect_regions.hpp"
#include "isim/render/hsv_detector.hpp"
#include "isim/render/onnx_detector.hpp"
#include "isim/render/target_detector.hpp"

namespace isim::render {
namespace {

namespace fs = std::filesystem;
const std::string kData = ISIM_RENDER_TEST_DATA;
const std::string kYolov5 = kData + "/tiny_yolov5.onnx";
const std::string kYolov8 = kData + "/tiny_yolov8.onnx";
const std::string kBoxes = kData + "/tiny_boxes.onnx";

// The raw output of `model` on a grey W x H input.
cv::Mat RawOutput(const std::string& model, int w, int h) {
  cv::dnn::Net net = cv::dnn::readNetFromONNX(model);
  const int shape[] = {1, 3, h, w};
  net.setInput(cv::Mat(4, shape, CV_32F, cv::Scalar(0.45)));
  return net.forward().clone();
}

DetectorConfig OnnxConfig(const std::string& model, int w, int h, const std::string& layout) {
  DetectorConfig c;
  c.type = "onnx";
  c.model = model;
  c.input_size = {w, h};
  c.layout = layout;
  return c;
}

void ExpectBox(const Eigen::Vector4d& got, double x1, double y1, double x2, double y2) {
  EXPECT_NEAR(got(0), x1, 1e-4);
  EXPECT_NEAR(got(1), y1, 1e-4);
  EXPECT_NEAR(got(2), x2, 1e-4);
  EXPECT_NEAR(got(3), y2, 1e-4);
}

// The scale and the resized and padded sizes of a letterbox.
void ExpectLetterbox(const LetterboxGeometry& g, double r, int resized_w_px, int resized_h_px, int pad_left_px,
                     int pad_top_px) {
  EXPECT_DOUBLE_EQ(g.r, r);
  EXPECT_EQ(g.resized_w_px, resized_w_px);
  EXPECT_EQ(g.resized_h_px, resized_h_px);
  EXPECT_EQ(g.pad_left_px, pad_left_px);
  EXPECT_EQ(g.pad_top_px, pad_top_px);
}

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

std::string WriteFile(const std::string& name, const std::string& bytes) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string Slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(Letterbox, GeometryCentresTheScaledFrame) {
  // 640 x 480 into 320 x 192: r = min(0.5, 0.4) = 0.4, 256 x 192, 32 px each side.
  ExpectLetterbox(ComputeLetterbox(640, 480, 320, 192), 0.4, 256, 192, 32, 0);
  // 1280 x 720 into 500 x 300: r = 0.390625, 500 x 281 (281.25 rounded), top floor(19 / 2) = 9;
  // the vertical scale actually applied is 281 / 720, not r.
  const LetterboxGeometry b = ComputeLetterbox(1280, 720, 500, 300);
  ExpectLetterbox(b, 0.390625, 500, 281, 0, 9);
  EXPECT_DOUBLE_EQ(b.sx, 0.390625);
  EXPECT_DOUBLE_EQ(b.sy, 281.0 / 720.0);
  ExpectBox(InputBoxToFrame({0, 9, 500, 290}, b), -0.5, -0.5, 1279.5, 719.5);
}

TEST(Letterbox, PadsWithGreyAroundTheResizedFrame) {
  cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar(10, 60, 200)), bgra;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  LetterboxGeometry g;
  const cv::Mat in = LetterboxImage(bgr, 320, 192, &g);
  ASSERT_EQ(in.type(), CV_8UC3);
  ASSERT_EQ(in.size(), cv::Size(320, 192));
  for (int y : {0, 100, 191}) {
    EXPECT_EQ(in.at<cv::Vec3b>(y, 31), cv::Vec3b(114, 114, 114));
    EXPECT_EQ(in.at<cv::Vec3b>(y, 32), cv::Vec3b(10, 60, 200));
    EXPECT_EQ(in.at<cv::Vec3b>(y, 287), cv::Vec3b(10, 60, 200));
    EXPECT_EQ(in.at<cv::Vec3b>(y, 288), cv::Vec3b(114, 114, 114));
  }
  // Alpha is dropped: the BGRA frame gives the same input.
  EXPECT_EQ(cv::norm(in, LetterboxImage(bgra, 320, 192), cv::NORM_INF), 0.0);
}

TEST(Letterbox, WholeInputAndImageRegionMapToTheWholeFrame) {
  const LetterboxGeometry g = ComputeLetterbox(640, 480, 320, 192);
  ExpectBox(InputBoxToFrame({32, 0, 288, 192}, g), -0.5, -0.5, 639.5, 479.5);
  ExpectBox(InputBoxToFrame({0, 0, 320, 192}, g), -0.5, -0.5, 639.5, 479.5);  // clipped
  // Inside: x_img = (x_in - 32) / 0.4 - 0.5, y_img = y_in / 0.4 - 0.5.
  ExpectBox(InputBoxToFrame({42, 8, 52, 20}, g), 24.5, 19.5, 49.5, 49.5);
}

TEST(OnnxDecoders, Yolov5ScoreIsObjectnessTimesClassAndOtherClassesAreDropped) {
  const cv::Mat out = RawOutput(kYolov5, 320, 192);
  const std::vector<ScoredBox> boxes = DecodeYolov5(out, 0.25);
  // Rows 0 (0.9 x 0.8) and 1 (0.8 x 0.7); row 2 scores 0.2 < conf; row 3's best class is 1.
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_NEAR(boxes[0].score, 0.72, 1e-6);
  ExpectBox(boxes[0].box_in_px, 140, 81, 180, 111);
  EXPECT_NEAR(boxes[1].score, 0.56, 1e-6);
  ExpectBox(boxes[1].box_in_px, 144, 83, 184, 113);
  // A lower threshold lets row 2 (0.5 x 0.4) through.
  const std::vector<ScoredBox> low = DecodeYolov5(out, 0.1);
  ASSERT_EQ(low.size(), 3u);
  ExpectBox(low[2].box_in_px, 30, 30, 50, 50);
}

TEST(OnnxDecoders, NmsSuppressesTheOverlappingLowerScoreDuplicate) {
  const std::vector<ScoredBox> kept = SuppressOverlaps(DecodeYolov5(RawOutput(kYolov5, 320, 192), 0.25), 0.25, 0.45);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_NEAR(kept[0].score, 0.72, 1e-6);
  // With an IoU limit above theirs (1008 / 1392 = 0.72) both stay, best first.
  const std::vector<ScoredBox> loose = SuppressOverlaps(DecodeYolov5(RawOutput(kYolov5, 320, 192), 0.25), 0.25, 0.8);
  ASSERT_EQ(loose.size(), 2u);
  EXPECT_GT(loose[0].score, loose[1].score);
}

TEST(OnnxDecoders, Yolov8ReadsChannelsFirst) {
  const cv::Mat out = RawOutput(kYolov8, 256, 256);
  ASSERT_EQ(out.dims, 3);
  EXPECT_EQ(out.size[1], 5);
  EXPECT_EQ(out.size[2], 3);
  const std::vector<ScoredBox> boxes = DecodeYolov8(out, 0.25);
  ASSERT_EQ(boxes.size(), 3u);
  ExpectBox(boxes[0].box_in_px, 0, 0, 256, 256);
  EXPECT_NEAR(boxes[0].score, 0.6, 1e-6);
  ExpectBox(boxes[1].box_in_px, 50, 54, 70, 74);
  EXPECT_NEAR(boxes[1].score, 0.3, 1e-6);
  ExpectBox(boxes[2].box_in_px, 195, 123, 205, 133);
  EXPECT_NEAR(boxes[2].score, 0.9, 1e-6);
  EXPECT_EQ(DecodeYolov8(out, 0.5).size(), 2u);
}

TEST(OnnxDecoders, BoxesIgnoresOtherClassesAndStillAppliesNms) {
  const cv::Mat out = RawOutput(kBoxes, 123, 77);  // any input size: [5, 6] out
  ASSERT_EQ(out.dims, 2);
  const std::vector<ScoredBox> boxes = DecodeBoxes(out, 0.25);
  ASSERT_EQ(boxes.size(), 3u);  // the class-1 row and the 0.1 row are gone
  const std::vector<ScoredBox> kept = SuppressOverlaps(boxes, 0.25, 0.45);
  ASSERT_EQ(kept.size(), 2u);
  ExpectBox(kept[0].box_in_px, 10, 20, 50, 60);
  EXPECT_NEAR(kept[0].score, 0.7, 1e-6);
  ExpectBox(kept[1].box_in_px, 200, 50, 220, 90);
  // The batched [1, N, 6] form decodes the same.
  const int shape[] = {1, 5, 6};
  const cv::Mat batched(3, shape, CV_32F, const_cast<float*>(out.ptr<float>()));
  EXPECT_EQ(DecodeBoxes(batched, 0.25).size(), 3u);
}

TEST(OnnxDecoders, SingleClassYolov5RowsAreObjectnessTimesClassZero) {
  // [1, 2, 6] by hand: C = 1.
  const float rows[] = {10, 10, 4, 6, 0.5, 0.9, 50, 50, 2, 2, 0.2, 0.9};
  const int shape[] = {1, 2, 6};
  const std::vector<ScoredBox> b = DecodeYolov5(cv::Mat(3, shape, CV_32F, const_cast<float*>(rows)), 0.25);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b[0].score, 0.45, 1e-6);
  ExpectBox(b[0].box_in_px, 8, 7, 12, 13);
}

TEST(OnnxDecoders, ShapesThatDoNotFitTheLayoutAreRejected) {
  const cv::Mat v8 = RawOutput(kYolov8, 256, 256), boxes = RawOutput(kBoxes, 64, 64);
  EXPECT_NE(MessageOf([&] { DecodeYolov5(v8, 0.25); }).find("[1 x 5 x 3] does not fit layout 'yolov5'"),
            std::string::npos);
  EXPECT_THROW(DecodeYolov8(boxes, 0.25), InputError);
  EXPECT_THROW(DecodeBoxes(v8, 0.25), InputError);
  EXPECT_THROW(DecodeOutput(v8, "ssd", 0.25), InputError);
}

TEST(OnnxDetector, MapsTheBestBoxBackToANonSquareFrame) {
  OnnxDetector det(kYolov5, OnnxConfig(kYolov5, 320, 192, "yolov5"));
  const Detection d = det.Detect(cv::Mat(480, 640, CV_8UC3, cv::Scalar(90, 120, 30)));
  ASSERT_TRUE(d.detected);
  // Row 0 (140, 81, 180, 111) through r = 0.4, left pad 32: x = (x_in - 32) / 0.4 - 0.5.
  ExpectBox(d.bbox_px, 269.5, 202.0, 369.5, 277.0);
  EXPECT_NEAR(d.centre_px.x(), 319.5, 1e-4);
  EXPECT_NEAR(d.centre_px.y(), 239.5, 1e-4);
  EXPECT_NEAR(d.area_px2, 100.0 * 75.0, 1e-2);
  EXPECT_NEAR(d.confidence, 0.72, 1e-6);
}

TEST(OnnxDetector, Yolov8BestAnchorOnAWideFrame) {
  OnnxDetector det(kYolov8, OnnxConfig(kYolov8, 256, 256, "yolov8"));
  cv::Mat bgra(720, 1280, CV_8UC4, cv::Scalar(0, 0, 0, 255));
  const Detection d = det.Detect(bgra);
  ASSERT_TRUE(d.detected);
  // Anchor 2 (195, 123, 205, 133) through r = 0.2, top pad 56: y = (y_in - 56) / 0.2 - 0.5.
  ExpectBox(d.bbox_px, 974.5, 334.5, 1024.5, 384.5);
  EXPECT_NEAR(d.confidence, 0.9, 1e-6);
}

// DetectAll lists the NMS survivors best first; its first is Detect's; max_count cuts the list.
// tiny_boxes keeps rows 0 (0.7) and 3 (0.3); at input size the letterbox is the identity, so a
// box's frame pixels are its input pixels - 0.5 (pixel centres), shifted by a window's origin.
TEST(OnnxDetector, DetectAllListsTheSurvivorsBestFirst) {
  OnnxDetector det(kBoxes, OnnxConfig(kBoxes, 320, 192, "boxes"));
  const cv::Mat frame(192, 320, CV_8UC3, cv::Scalar(60, 90, 120));
  const std::vector<Detection> all = det.DetectAll(frame, 5);
  ASSERT_EQ(all.size(), 2u);
  ExpectBox(all[0].bbox_px, 9.5, 19.5, 49.5, 59.5);
  ExpectBox(all[1].bbox_px, 199.5, 49.5, 219.5, 89.5);
  EXPECT_NEAR(all[0].confidence, 0.7, 1e-6);
  EXPECT_NEAR(all[1].confidence, 0.3, 1e-6);
  const Detection best = det.Detect(frame);
  EXPECT_EQ(best.bbox_px, all[0].bbox_px);
  EXPECT_EQ(best.confidence, all[0].confidence);
  ASSERT_EQ(det.DetectAll(frame, 1).size(), 1u);
  EXPECT_EQ(det.DetectAll(frame, 1)[0].bbox_px, all[0].bbox_px);
}

TEST(OnnxDetector, DetectAllInWindowAndTilesMapEveryBoxToTheFrame) {
  OnnxDetector det(kBoxes, OnnxConfig(kBoxes, 320, 192, "boxes"));
  const cv::Mat frame(384, 640, CV_8UC3, cv::Scalar(60, 90, 120));
  const std::vector<Detection> win = DetectAllInWindow(&det, frame, cv::Rect(100, 40, 320, 192), 5);
  ASSERT_EQ(win.size(), 2u);
  ExpectBox(win[0].bbox_px, 109.5, 59.5, 149.5, 99.5);
  ExpectBox(win[1].bbox_px, 299.5, 89.5, 319.5, 129.5);
  EXPECT_NEAR(win[1].centre_px.x(), 309.5, 1e-4);
  // Four tiles without overlap: each tile's two boxes, none overlapping another tile's.
  const std::vector<cv::Rect> tiles = TileGrid(640, 384, 320, 192, 0.0);
  ASSERT_EQ(tiles.size(), 4u);
  const std::vector<Detection> tiled = DetectAllTiled(&det, frame, tiles, 0.45, 100);
  ASSERT_EQ(tiled.size(), 8u);
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(tiled[i].confidence, i < 4 ? 0.7 : 0.3, 1e-6) << i;
  ASSERT_EQ(DetectAllTiled(&det, frame, tiles, 0.45, 3).size(), 3u);
  const Detection one = DetectTiled(&det, frame, tiles, 0.45);
  EXPECT_EQ(DetectAllTiled(&det, frame, tiles, 0.45, 1).at(0).bbox_px, one.bbox_px);
}

TEST(OnnxDetector, ConfAboveEveryScoreDetectsNothing) {
  DetectorConfig c = OnnxConfig(kBoxes, 320, 192, "boxes");
  c.conf = 0.8;
  OnnxDetector det(kBoxes, c);
  EXPECT_FALSE(det.Detect(cv::Mat(720, 1280, CV_8UC3, cv::Scalar(0, 0, 255))).detected);
  EXPECT_TRUE(det.DetectAll(cv::Mat(720, 1280, CV_8UC3, cv::Scalar(0, 0, 255)), 5).empty());
}

TEST(OnnxDetector, LayoutMismatchAtRunTimeNamesTheFile) {
  OnnxDetector det(kYolov8, OnnxConfig(kYolov8, 256, 256, "yolov5"));
  const std::string msg = MessageOf([&] { det.Detect(cv::Mat(64, 64, CV_8UC3, cv::Scalar(0))); });
  EXPECT_NE(msg.find(kYolov8 + ": output tensor"), std::string::npos) << msg;
}

TEST(CheckOnnxModel, AcceptsEachTinyModelAtASizeItTakes) {
  EXPECT_NO_THROW(CheckOnnxModel(kYolov5, 320, 192, "yolov5"));
  EXPECT_NO_THROW(CheckOnnxModel(kYolov5, 640, 320, "yolov5"));
  EXPECT_NO_THROW(CheckOnnxModel(kYolov8, 256, 256, "yolov8"));
  EXPECT_NO_THROW(CheckOnnxModel(kBoxes, 123, 77, "boxes"));
}

TEST(CheckOnnxModel, YoloV8DeclaredAsYoloV5IsRejectedNamingTheFile) {
  const std::string msg = MessageOf([] { CheckOnnxModel(kYolov8, 256, 256, "yolov5"); });
  EXPECT_EQ(msg.rfind(kYolov8 + ": output tensor [1 x 5 x 3] does not fit layout 'yolov5'", 0), 0u) << msg;
}

TEST(CheckOnnxModel, InputSizesTheNetworkRejects) {
  // Not a multiple of the stride-32 model's stride; not the fixed 256 x 256 shape.
  const std::string stride = MessageOf([] { CheckOnnxModel(kYolov5, 330, 192, "yolov5"); });
  EXPECT_EQ(stride.rfind(kYolov5 + ": the network rejects input size 330x192 (cv::dnn: ", 0), 0u) << stride;
  const std::string fixed = MessageOf([] { CheckOnnxModel(kYolov8, 320, 256, "yolov8"); });
  EXPECT_EQ(fixed.rfind(kYolov8 + ": the network rejects input size 320x256", 0), 0u) << fixed;
}

TEST(CheckOnnxModel, GarbageAndTruncatedFilesAreNotOnnx) {
  const std::string garbage = WriteFile("garbage.onnx", std::string(3000, '\x7f') + "not a model");
  const std::string truncated = WriteFile("truncated.onnx", Slurp(kYolov5).substr(0, 400));
  for (const std::string& f : {garbage, truncated}) {
    const std::string msg = MessageOf([&] { CheckOnnxModel(f, 320, 192, "yolov5"); });
    EXPECT_EQ(msg.rfind(f + ": cv::dnn cannot read it as an ONNX model", 0), 0u) << msg;
  }
}

TEST(CheckOnnxModel, EachDistinctModelAndSizeIsCheckedOncePerProcess) {
  // A file that becomes valid after its first check keeps its first verdict.
  const std::string path = WriteFile("becomes_valid.onnx", "junk");
  EXPECT_THROW(CheckOnnxModel(path, 320, 192, "yolov5"), InputError);
  WriteFile("becomes_valid.onnx", Slurp(kYolov5));
  EXPECT_THROW(CheckOnnxModel(path, 320, 192, "yolov5"), InputError);
  // Another size is another check, of the file as it is now.
  EXPECT_NO_THROW(CheckOnnxModel(path, 640, 192, "yolov5"));
}

TEST(TargetDetector, ModelPathsResolveAsGivenThenBesideTheScenarioThenInTheDataDir) {
  DetectorConfig c = OnnxConfig(kBoxes, 320, 192, "boxes");
  EXPECT_EQ(DetectorModelPath(c, "/nowhere"), kBoxes);
  c.model = "tiny_boxes.onnx";
  EXPECT_EQ(DetectorModelPath(c, kData), (fs::path(kData) / "tiny_boxes.onnx").string());
  c.model = "render/models/none.onnx";
  EXPECT_EQ(DetectorModelPath(c, kData), (fs::path(DataDir()) / c.model).string());
}

TEST(TargetDetector, HsvTypeDetectsLikeTheColourDetector) {
  cv::Mat img(240, 320, CV_8UC3, cv::Scalar(200, 180, 150));
  cv::circle(img, {150, 100}, 12, cv::Scalar(30, 30, 220), cv::FILLED);
  const Detection a = CreateDetector(DetectorConfig{}, "")->Detect(img);
  const Detection b = RedBalloonDetector(DetectorConfig{}).Detect(img);
  ASSERT_TRUE(a.detected);
  EXPECT_EQ(a.centre_px, b.centre_px);
  EXPECT_EQ(a.bbox_px, b.bbox_px);
  EXPECT_EQ(a.area_px2, b.area_px2);
}

TEST(TargetDetector, OnnxTypeNeedsAModelThatLoads) {
  DetectorConfig c = OnnxConfig("", 320, 192, "boxes");
  EXPECT_THROW(CreateDetector(c, kData), FieldError);
  c.model = "no_such_model.onnx";
  const std::string msg = MessageOf([&] { CreateDetector(c, kData); });
  EXPECT_NE(msg.find("no_such_model.onnx: cv::dnn cannot read it"), std::string::npos) << msg;
  c.model = "tiny_boxes.onnx";
  EXPECT_TRUE(CreateDetector(c, kData)->Detect(cv::Mat(100, 100, CV_8UC3, cv::Scalar(0))).detected);
}

}  // namespace
}  // namespace isim::render
