// image_files.hpp: the isim_media module, loaded on first use.
#include "isim/render/image_files.hpp"

#include "isim/base/module_loader.hpp"
#include "media_module.hpp"

namespace isim::render {
namespace {

const MediaModule& Media() {
  static const MediaModule* module = static_cast<const MediaModule*>(
      LoadModule("isim_media", "image and video files (OpenCV imgcodecs, videoio)"));
  return *module;
}

}  // namespace

bool WriteImageFile(const std::string& path, const cv::Mat& image) { return Media().WriteImage(path, image); }

cv::Mat ReadColourImageFile(const std::string& path) { return Media().ReadColourImage(path); }

std::unique_ptr<VideoStream> OpenH264Stream(const std::string& path, double fps, const cv::Size& size) {
  return Media().OpenH264(path, fps, size);
}

}  // namespace isim::render
