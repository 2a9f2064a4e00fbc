// Image files (PNG and the other formats of OpenCV's imgcodecs) and H.264 video streams, through
// the isim_media module (isim/base/module_loader.hpp): OpenCV's imgcodecs and videoio pull in
// GDAL, FFmpeg and GStreamer (~0.3 s and ~60 MB per process), so only a process that reads or
// writes an image or a video file loads them.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace isim::render {

// cv::imwrite: false if the image could not be written (the format follows the extension).
bool WriteImageFile(const std::string& path, const cv::Mat& image);

// cv::imread with IMREAD_COLOR: a BGR CV_8UC3 image, empty if the file cannot be read as one.
cv::Mat ReadColourImageFile(const std::string& path);

// An encoded video stream being written (cv::VideoWriter).
class VideoStream {
 public:
  virtual ~VideoStream() = default;
  virtual void Write(const cv::Mat& bgr) = 0;
  // Finishes the file; further writes are not allowed.
  virtual void Release() = 0;
};

// An H.264 stream (fourcc avc1, OpenCV's FFmpeg back-end) of BGR frames of `size` at `fps`
// frames per second into `path` (the container follows the extension); null if the encoder
// cannot be opened.
std::unique_ptr<VideoStream> OpenH264Stream(const std::string& path, double fps, const cv::Size& size);

}  // namespace isim::render
