// H.264 MP4 files through OpenCV's FFmpeg back-end (yuv420p, playable in browsers). Frames go to
// a temporary file beside the target, renamed on Close(): a crash or error never leaves a
// half-written video under the final name.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "isim/render/image_files.hpp"

namespace isim::render {

class Mp4Writer {
 public:
  // Throws std::runtime_error naming the file if the encoder cannot be opened.
  Mp4Writer(const std::string& path, double fps, const cv::Size& size);
  ~Mp4Writer();  // without Close(): removes the temporary file
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // `bgr` must have the size given at construction (CV_8UC3).
  void Write(const cv::Mat& bgr);
  // Finishes the file and moves it to its name. Throws if nothing was written.
  void Close();
  int frames() const { return frames_; }

 private:
  std::string path_, tmp_;
  cv::Size size_;
  std::unique_ptr<VideoStream> writer_;  // image_files.hpp: OpenCV videoio, loaded on demand
  int frames_ = 0;
  bool closed_ = false;
};

}  // namespace isim::render
