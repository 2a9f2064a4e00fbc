// Red-balloon detector on BGR 8-bit frames, and the Detection type the oracle also produces.
//
// Pipeline: HSV segmentation of red (hue near both ends of the circle, enough saturation and
// value) → morphological closing (fills the highlight and edge gaps) → external contours → each
// blob filled (holes closed) and measured by its pixel moments → the best blob by
// area x roundness → bounding box, sub-pixel centre, area, confidence.
// The HSV test is fused into one pass over the BGR image (same maths as cv::cvtColor to HSV
// followed by cv::inRange, without materialising the HSV image; ReferenceRedMask() is that
// OpenCV path, kept for the cross-check test), and only regions holding red pixels are
// processed further, which keeps the detector well under a millisecond at 1280x720.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "isim/render/detection.hpp"

namespace isim::render {

// Red mask (255 where red) with the fused HSV test; BGR or BGRA.
cv::Mat RedMask(const cv::Mat& bgr, const DetectorConfig& config);
// The same with cv::cvtColor(COLOR_BGR2HSV) on float pixels + cv::inRange (reference for tests).
cv::Mat ReferenceRedMask(const cv::Mat& bgr, const DetectorConfig& config);

// Holds scratch buffers between frames; one instance per thread.
class RedBalloonDetector {
 public:
  explicit RedBalloonDetector(DetectorConfig config = {});
  // bgr: CV_8UC3 (BGR) or CV_8UC4 (BGRA, alpha ignored); InvariantError otherwise. Returns
  // detected = false when no blob passes the tests.
  Detection Detect(const cv::Mat& bgr);
  const DetectorConfig& config() const { return config_; }

 private:
  DetectorConfig config_;
  cv::Mat mask_;
  std::vector<unsigned char> tiles_;
};

}  // namespace isim::render
