#include "isim/render/video_writer.hpp"

#include <filesystem>
#include <stdexcept>
#include <system_error>

namespace isim::render {

namespace fs = std::filesystem;

Mp4Writer::Mp4Writer(const std::string& path, double fps, const cv::Size& size) : path_(path), size_(size) {
  const fs::path p(path);
  if (p.extension() != ".mp4") throw std::runtime_error(path + ": a video file must end in .mp4");
  if (!(fps > 0)) throw std::runtime_error(path + ": frame rate must be positive");
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  // The container follows the extension, so the temporary name keeps .mp4.
  tmp_ = (p.parent_path() / ("." + p.stem().string() + ".partial.mp4")).string();
  writer_ = OpenH264Stream(tmp_, fps, size_);
  if (!writer_)
    throw std::runtime_error(path + ": cannot open an H.264 encoder (OpenCV's FFmpeg back-end with libx264)");
}

Mp4Writer::~Mp4Writer() {
  if (!closed_) {
    if (writer_) writer_->Release();
    std::error_code ec;
    fs::remove(tmp_, ec);
  }
}

void Mp4Writer::Write(const cv::Mat& bgr) {
  if (bgr.size() != size_ || bgr.type() != CV_8UC3)
    throw std::runtime_error(path_ + ": frame size differs from the video's");
  writer_->Write(bgr);
  ++frames_;
}

void Mp4Writer::Close() {
  if (closed_) return;
  writer_->Release();
  if (frames_ == 0) throw std::runtime_error(path_ + ": no frames to write");
  fs::rename(tmp_, path_);
  closed_ = true;
}

}  // namespace isim::render
