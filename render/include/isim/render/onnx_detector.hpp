// A learned target detector: an ONNX network run by OpenCV's DNN module (cv::dnn, CPU), with
// the pure pieces around it (letterbox, output decoders, NMS, best box) exposed for tests.
//
// Pre-processing (letterbox; a training script must do exactly this). For a frame of w x h
// pixels and a network input of W x H:
//   r = min(W / w, H / h); nw = round(w r), nh = round(h r); resize to nw x nh with
//   cv::INTER_LINEAR (at every scale); pad to W x H with (114, 114, 114), the image placed at
//   left = floor((W - nw) / 2), top = floor((H - nh) / 2); then RGB order, float / 255, NCHW
//   (cv::dnn::blobFromImage with swapRB). BGRA frames lose their alpha first.
//
// Input-image coordinates (what the network outputs, pixels): continuous, the letterboxed input
// covering [0, W] x [0, H] (pixel column i spans [i, i + 1)). They map back to the frame's
// continuous coordinates of camera.hpp (pixel i spans [i - 0.5, i + 0.5), the frame covers
// [-0.5, w - 0.5] x [-0.5, h - 0.5]) by the scales the resize actually applied,
// sx = nw / w and sy = nh / h (both r up to the rounding of nw, nh):
//   x_img = (x_in - left) / sx - 0.5,   y_img = (y_in - top) / sy - 0.5,
// and boxes are then clipped to the frame. So the box [left, top, left + nw, top + nh] (the
// image inside the input), or the whole input [0, 0, W, H], maps to the whole frame.
//
// Output layouts (N candidates, C >= 1 classes, class 0 = the balloon; boxes in input pixels):
//   yolov5: [1, N, 5 + C], rows (cx, cy, w, h, objectness, C class scores). A row counts only
//           if class 0 has the highest class score (ties go to class 0); its score is
//           objectness x that max class score (= objectness x class 0).
//   yolov8: [1, 4 + C, N], channels first: (cx, cy, w, h, C class scores) per column; score =
//           the class 0 score.
//   boxes:  [1, N, 6] or [N, 6], rows (x1, y1, x2, y2, score, class), already decoded (an
//           end-to-end export); rows whose class (rounded) is not 0 are ignored.
// Then boxes with score > conf go through NMS (cv::dnn::NMSBoxes, IoU threshold nms_iou) and
// the highest-scoring survivor not wholly in the padding is the Detection: centre = box centre, bbox = the box,
// area = box area (pixels², after clipping), confidence = score.
//
// Threads. Each OnnxDetector owns its cv::dnn::Net (DNN_BACKEND_OPENCV, DNN_TARGET_CPU); a Net
// is used by one thread at a time. cv::dnn spreads a forward pass over OpenCV's parallel
// framework. Debian's OpenCV 4.6 uses TBB for that: parallel loops started from several
// campaign threads at once share one TBB worker pool of (cores - 1) threads, so running J
// detectors at once keeps at most J + cores - 1 threads busy, not J x cores. cv::setNumThreads
// is process-wide (it would also slow the HSV detector and every other OpenCV call, and setting
// it from run threads would race), so this code never calls it; a program that wants strictly
// one thread per run calls cv::setNumThreads(1) once at start-up.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/dnn/dnn.hpp>

#include "isim/render/detection.hpp"
#include "isim/render/target_detector.hpp"

namespace isim::render {

// Where the frame sits in the network input.
struct LetterboxGeometry {
  double r = 1.0;         // min(W / w, H / h)
  int resized_w_px = 0;   // nw = round(w r)
  int resized_h_px = 0;   // nh = round(h r)
  int pad_left_px = 0;    // floor((W - nw) / 2)
  int pad_top_px = 0;     // floor((H - nh) / 2)
  double sx = 1.0;        // nw / w: the horizontal scale the resize applies
  double sy = 1.0;        // nh / h
  int frame_w_px = 0;     // w
  int frame_h_px = 0;     // h
};

// The geometry for a w x h frame into a W x H input. InvariantError unless all are positive.
LetterboxGeometry ComputeLetterbox(int frame_w_px, int frame_h_px, int input_w_px, int input_h_px);

// The letterboxed W x H BGR 8-bit image of a BGR or BGRA frame (see the top of this file);
// writes the geometry to *geometry if not null. InvariantError for other image types.
cv::Mat LetterboxImage(const cv::Mat& bgr_or_bgra, int input_w_px, int input_h_px,
                       LetterboxGeometry* geometry = nullptr);

// One decoded candidate in input-image pixels.
struct ScoredBox {
  Eigen::Vector4d box_in_px = Eigen::Vector4d::Zero();  // x1, y1, x2, y2
  double score = 0.0;                                    // 0..1
};

// The layout decoders: every class-0 candidate with score > conf, in output order. They take
// the raw output tensor (CV_32F, shaped as the layout says) and throw InputError naming the
// shape found and the one expected when it does not fit.
std::vector<ScoredBox> DecodeYolov5(const cv::Mat& output, double conf);
std::vector<ScoredBox> DecodeYolov8(const cv::Mat& output, double conf);
std::vector<ScoredBox> DecodeBoxes(const cv::Mat& output, double conf);
// Dispatches on layout ("yolov5", "yolov8", "boxes"; InputError otherwise).
std::vector<ScoredBox> DecodeOutput(const cv::Mat& output, const std::string& layout, double conf);

// cv::dnn::NMSBoxes over the candidates: the survivors, best score first.
std::vector<ScoredBox> SuppressOverlaps(const std::vector<ScoredBox>& boxes, double conf,
                                        double nms_iou);

// An input-pixel box (x1, y1, x2, y2) in frame pixels, clipped to the frame.
Eigen::Vector4d InputBoxToFrame(const Eigen::Vector4d& box_in_px, const LetterboxGeometry& g);

// The Detection of the best survivor (the first of `survivors` whose clipped box keeps some
// area in the frame); detected = false if there is none.
Detection BestDetection(const std::vector<ScoredBox>& survivors, const LetterboxGeometry& g);
// The Detections of the first max_count survivors that keep some area in the frame, in order.
std::vector<Detection> FrameDetections(const std::vector<ScoredBox>& survivors,
                                       const LetterboxGeometry& g, int max_count);

// Loads `model_path` with cv::dnn, runs it once on a W x H input and checks that the output
// fits `layout`. Each distinct (path, W, H, layout) is checked once per process (thread-safe
// cache); later calls repeat the first answer. Throws InputError "<model_path>: <reason>" for a
// file cv::dnn cannot read as ONNX, an input size the network rejects (cv::dnn's own message)
// and an output tensor that does not fit the layout.
void CheckOnnxModel(const std::string& model_path, int input_w_px, int input_h_px,
                    const std::string& layout);

class OnnxDetector : public TargetDetector {
 public:
  // model_path: the resolved file (DetectorModelPath). Throws InputError "<model_path>: ..."
  // if cv::dnn cannot read it; FieldError for a bad config.
  OnnxDetector(const std::string& model_path, const DetectorConfig& config);
  // Letterbox, forward, decode, NMS, best box. InputError "<model_path>: ..." if the network
  // rejects the input or its output does not fit the layout.
  Detection Detect(const cv::Mat& bgr_or_bgra) override;
  // The same pass; the NMS survivors with area in the frame, best first, at most max_count.
  std::vector<Detection> DetectAll(const cv::Mat& bgr_or_bgra, int max_count) override;

 private:
  std::vector<ScoredBox> Survivors(const cv::Mat& bgr_or_bgra, LetterboxGeometry* g);

  std::string path_;
  DetectorConfig config_;
  cv::dnn::Net net_;
  cv::Mat blob_;
};

}  // namespace isim::render
