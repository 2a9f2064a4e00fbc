// Writes the onboard view of the default scene with the detection drawn on it:
//   isim_render_snapshot [--out FILE.png] [--backend auto|osmesa|egl|null]
// Vehicle hovering level at 10 m altitude facing north, balloon 30 m ahead, 2 m right, 1 m up.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "isim/render/renderer.hpp"
#include "isim/render/sensor.hpp"

int main(int argc, char** argv) {
  std::string out = "snapshot.png";
  isim::render::SensorConfig cfg;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--out") == 0) out = argv[i + 1];
    else if (std::strcmp(argv[i], "--backend") == 0) cfg.render.backend = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: %s [--out FILE.png] [--backend NAME]\n", argv[0]);
      return 2;
    }
  }
  try {
    isim::render::WorldSample s;
    s.p_WB_W = {0.0, 0.0, -10.0};
    s.p_WT_W = {30.0, 2.0, -11.0};
    isim::render::Detection d;
    const cv::Mat img = isim::render::RenderSnapshot(isim::render::CameraConfig{}, cfg,
                                                     isim::render::SceneConfig{}, s, &d);
    // PNG, maximum compression: keeps the committed image small.
    if (!cv::imwrite(out, img, std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 9})) {
      std::fprintf(stderr, "cannot write %s\n", out.c_str());
      return 1;
    }
    std::printf("%s: detected %d centre (%.2f, %.2f) px area %.1f px2 confidence %.2f\n",
                out.c_str(), d.detected, d.centre_px.x(), d.centre_px.y(), d.area_px2,
                d.confidence);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
