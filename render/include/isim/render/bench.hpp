// Rendering and detection throughput, for `interceptsim bench --json`.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "isim/render/scene.hpp"

namespace isim::render {

struct RenderBenchmarkOptions {
  int frames = 300;                   // timed frames per figure
  int repeats = 1;                    // timed passes per figure; the fastest counts
  int warmup_frames = 20;             // untimed frames first (shader compilation, caches)
  std::vector<std::string> backends;  // empty: every GL back-end that initialises here
  std::string ground_pattern = "field";  // scene.ground.pattern of the benchmark scene
  // The benchmark scene instead of the default one with ground_pattern (e.g. a scenario's).
  std::optional<SceneConfig> scene;
};

struct BackendBenchmark {
  std::string backend;                    // "osmesa", "egl"
  std::string description;                // GL_RENDERER / GL_VERSION
  double render_fps_640x480 = 0.0;        // frames/s, rendered and read back into a cv::Mat
  double render_fps_1280x720 = 0.0;
  double detect_fps_1280x720 = 0.0;       // detector alone on rendered 1280x720 BGRA frames
  // Render + detect, one after the other, as the camera sensor does in the loop: the BGRA
  // read-back (Renderer::RenderBgra) goes straight to the detector.
  double render_detect_fps_1280x720 = 0.0;
  // CPU time per frame over all threads (llvmpipe's and OpenCV's included), ms: the figure
  // that does not depend on what else the machine is running. With n idle cores the frame
  // rate can reach about n * 1000 / (render_cpu_ms + detect_cpu_ms).
  double render_cpu_ms_1280x720 = 0.0;
  double detect_cpu_ms_1280x720 = 0.0;
};

struct RenderBenchmarkResult {
  std::vector<BackendBenchmark> backends;
  std::string lp_num_threads;  // value of LP_NUM_THREADS ("" = llvmpipe default: all cores)
};

// Renders a scripted approach to the balloon over the default scene, or options.scene
// (f = width/2, 90° HFOV).
// Throws std::runtime_error if a requested back-end cannot be created.
RenderBenchmarkResult RunRenderBenchmark(const RenderBenchmarkOptions& options);

// Flat key → value list for JSON: "<figure>_<backend>" for every back-end, plus "<figure>"
// without suffix for the first one (the "auto" choice).
std::vector<std::pair<std::string, double>> BenchmarkFigures(const RenderBenchmarkResult& result);

}  // namespace isim::render
