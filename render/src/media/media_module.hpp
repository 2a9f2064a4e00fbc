// The isim_media module's interface (private to render/; image_files.hpp is the public face).
#pragma once

#include <memory>
#include <string>

#include "isim/render/image_files.hpp"

namespace isim::render {

class MediaModule {
 public:
  virtual bool WriteImage(const std::string& path, const cv::Mat& image) const = 0;
  virtual cv::Mat ReadColourImage(const std::string& path) const = 0;
  virtual std::unique_ptr<VideoStream> OpenH264(const std::string& path, double fps, const cv::Size& size) const = 0;

 protected:
  ~MediaModule() = default;
};

}  // namespace isim::render
