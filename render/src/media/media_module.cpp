// The isim_media module: OpenCV's imgcodecs and videoio behind media_module.hpp.
#include "media_module.hpp"

#include <cstring>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "isim/base/module_loader.hpp"

namespace isim::render {
namespace {

class CvVideoStream final : public VideoStream {
 public:
  explicit CvVideoStream(cv::VideoWriter writer) : writer_(std::move(writer)) {}
  void Write(const cv::Mat& bgr) override { writer_.write(bgr); }
  void Release() override { writer_.release(); }

 private:
  cv::VideoWriter writer_;
};

class CvMediaModule final : public MediaModule {
 public:
  bool WriteImage(const std::string& path, const cv::Mat& image) const override { return cv::imwrite(path, image); }
  cv::Mat ReadColourImage(const std::string& path) const override { return cv::imread(path, cv::IMREAD_COLOR); }
  std::unique_ptr<VideoStream> OpenH264(const std::string& path, double fps, const cv::Size& size) const override {
    cv::VideoWriter w;
    w.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), fps, size, true);
    if (!w.isOpened()) return nullptr;
    return std::make_unique<CvVideoStream>(std::move(w));
  }
};

}  // namespace
}  // namespace isim::render

extern "C" __attribute__((visibility("default"))) const void* isim_module_isim_media(const char* abi) {
  static const isim::render::CvMediaModule module;
  return std::strcmp(abi, isim::kModuleAbi) == 0 ? &module : nullptr;
}
