// Running a TargetDetector on part of a frame: a window (the tracker's re-detection around its
// prediction, at the frame's native resolution when the window has the network's input size)
// and a tiled search of the whole frame (windows of the input size, overlapping, merged by NMS).
// Detections come back in full-frame STRAPDOWN pixels: a window's pixel (i, j) is the frame's
// pixel (x0 + i, y0 + j), so continuous coordinates shift by (x0, y0).
#pragma once

#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "isim/render/detection.hpp"
#include "isim/render/target_detector.hpp"

namespace isim::render {

// The w x h window (each at least 1 px, at most the frame) whose centre is nearest to
// centre_px (continuous pixels) while lying inside a frame_w x frame_h frame.
cv::Rect WindowAround(const Eigen::Vector2d& centre_px, int w, int h, int frame_w, int frame_h);

// The windows of w x h covering the frame, adjacent ones overlapping by at least overlap
// (0..0.9) of their size, the last row/column flush with the frame's edge; one window = the
// frame when the frame is not larger than w x h.
std::vector<cv::Rect> TileGrid(int frame_w, int frame_h, int w, int h, double overlap);

// The detector's best detection in `window` of the frame, mapped back to frame pixels
// (detected = false if none). The window must lie inside the frame (InvariantError otherwise).
Detection DetectInWindow(TargetDetector* detector, const cv::Mat& frame, const cv::Rect& window);
// The detector's DetectAll (up to max_count, best first) in `window`, mapped back to frame pixels.
std::vector<Detection> DetectAllInWindow(TargetDetector* detector, const cv::Mat& frame,
                                         const cv::Rect& window, int max_count);

// A detection and the window of the frame it was found in.
struct WindowDetection {
  Detection d;
  cv::Rect window;
};

// True when one of the box's edges lies within 1 px of an edge of `window` that is not on the
// frame's edge: the window may have cut the object, and a larger window sees more of it.
bool CutByWindow(const Eigen::Vector4d& box_px, const cv::Rect& window, const cv::Size& frame);

// Detections from several windows, merged: greedy NMS (best confidence first) groups the boxes
// that overlap by IoU above nms_iou or, of sizes within 4x, hold each other's centre, and each
// group, in that order, gives one detection: one that its window does not cut (CutByWindow),
// from the smallest window among those, the most confident among those. A window of the network's input size sees the frame at native
// resolution, the whole frame shrunk (tiles_and_full): a far balloon's box is the tile's, and a
// near one that the tiles cut is the whole frame's. Undetected entries are ignored.
std::vector<Detection> MergeWindowDetections(std::vector<WindowDetection> found, const cv::Size& frame,
                                             double nms_iou);

// Each tile's best detection (DetectInWindow), merged by MergeWindowDetections: the first.
Detection DetectTiled(TargetDetector* detector, const cv::Mat& frame,
                      const std::vector<cv::Rect>& tiles, double nms_iou);
// Each tile's DetectAll (up to max_count), merged by MergeWindowDetections: the first max_count.
// With max_count = 1 the first is DetectTiled's.
std::vector<Detection> DetectAllTiled(TargetDetector* detector, const cv::Mat& frame,
                                      const std::vector<cv::Rect>& tiles, double nms_iou,
                                      int max_count);

}  // namespace isim::render
