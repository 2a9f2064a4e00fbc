// What a detector reports (Detection, which the oracle also produces), which detector runs and
// its settings (DetectorConfig, the sensor.detector section), and the overlay that draws a
// detection onto a frame. The detectors: hsv_detector.hpp (colour), onnx_detector.hpp (learned),
// behind target_detector.hpp.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "isim/render/camera.hpp"
#include "isim/render/colour_check.hpp"
#include "isim/base/serialize.hpp"

namespace isim::render {

// One target measurement in the STRAPDOWN image, pixels.
struct Detection {
  bool detected = false;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  // sub-pixel (u, v)
  // Bounding box edges (u_min, v_min, u_max, v_max) in continuous pixel coordinates: a blob
  // covering pixel columns i..j has u_min = i - 0.5, u_max = j + 0.5.
  Eigen::Vector4d bbox_px = Eigen::Vector4d::Zero();
  double area_px2 = 0.0;    // pixels²
  double confidence = 0.0;  // 0..1
};

// Which detector runs and its settings, all in one flat map (sensor.detector). type "hsv" uses
// the HSV keys below; type "onnx" loads `model` with cv::dnn (see onnx_detector.hpp for the
// layouts and the letterbox) and ignores them.
struct DetectorConfig {
  std::string type = "hsv";     // "hsv" (colour segmentation) or "onnx" (a learned detector)
  // ONNX file; a relative name is resolved by DetectorModelPath (target_detector.hpp).
  std::string model;
  std::vector<int> input_size = {512, 288};  // network input [W, H], pixels
  double conf = 0.25;           // keep boxes whose score is above this, 0..1
  double nms_iou = 0.45;        // NMS: drop a box overlapping a better one by more IoU, 0..1
  std::string layout = "yolov5";  // output tensor layout: "yolov5", "yolov8" or "boxes"
  double hue_max_deg = 10.0;    // accept hue in [0, hue_max_deg] ...
  double hue_min_deg = 345.0;   // ... or in [hue_min_deg, 360), degrees
  double sat_min = 0.45;        // HSV saturation threshold, 0..1
  double val_min = 0.18;        // HSV value threshold, 0..1
  int close_kernel_px = 3;      // closing kernel size (odd; 1 = off)
  int open_kernel_px = 1;       // opening kernel size (odd; 1 = off: erodes far balloons)
  double min_area_px2 = 3.0;    // smaller blobs are noise
  double min_axis_ratio = 0.35; // minor/major axis of the blob's moment ellipse
  double min_fill = 0.55;       // blob area / area of its moment ellipse
  // Either type: keep only the boxes whose contrast to their surroundings is red
  // (colour_check.hpp); off by default.
  ColourCheckConfig colour_check;

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("type", &type, {"hsv", "onnx"});
    a->Visit("model", &model);
    a->Visit("input_size", &input_size, Bounds::Closed(1, 8192));
    a->Visit("conf", &conf, Bounds::Closed(0.0, 1.0));
    a->Visit("nms_iou", &nms_iou, Bounds::Closed(0.0, 1.0));
    a->VisitChoice("layout", &layout, {"yolov5", "yolov8", "boxes"});
    a->Visit("hue_max_deg", &hue_max_deg, Bounds::Closed(0.0, 60.0));
    a->Visit("hue_min_deg", &hue_min_deg, Bounds::Closed(300.0, 360.0));
    a->Visit("sat_min", &sat_min, Bounds::Closed(0.0, 1.0));
    a->Visit("val_min", &val_min, Bounds::Closed(0.0, 1.0));
    a->Visit("close_kernel_px", &close_kernel_px, Bounds::Closed(1, 31));
    a->Visit("open_kernel_px", &open_kernel_px, Bounds::Closed(1, 31));
    a->Visit("min_area_px2", &min_area_px2, Bounds::NonNegative());
    a->Visit("min_axis_ratio", &min_axis_ratio, Bounds::Closed(0.0, 1.0));
    a->Visit("min_fill", &min_fill, Bounds::Closed(0.0, 1.0));
    a->Visit("colour_check", &colour_check);
  }
};

// Throws FieldError ("detector.<key>") for even kernel sizes, hue limits out of range, and for
// type "onnx" an empty model or an input_size that is not [W, H].
void ValidateDetectorConfig(const DetectorConfig& config);

// Draws the detection (box, centre) and a crosshair at the principal point onto *bgr.
void DrawDetectionOverlay(cv::Mat* bgr, const Detection& detection, const Intrinsics& K);

}  // namespace isim::render
