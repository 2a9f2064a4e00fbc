#include "isim/render/bench.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>

#include "isim/render/camera.hpp"
#include "isim/render/hsv_detector.hpp"
#include "isim/render/renderer.hpp"

namespace isim::render {

namespace {

using Clock = std::chrono::steady_clock;

// Frame i of a scripted approach: from 80 m out towards the balloon, with some sway.
void ScriptedFrame(int i, const CameraConfig& camera, CameraPose* pose, SceneState* state) {
  const double t = 0.02 * i;
  const Eigen::Vector3d p_WB(-80.0 + 12.0 * std::fmod(t, 6.0), 2.0 * std::sin(0.7 * t),
                             -10.0 - 0.5 * std::sin(0.3 * t));
  const Eigen::Matrix3d R = RotationFromRpy(0.15 * std::sin(1.3 * t), -0.2 + 0.05 * std::sin(t),
                                            0.1 * std::sin(0.5 * t));
  *pose = StrapdownPose(camera, Eigen::Quaterniond(R), p_WB);
  state->target_present = true;
  state->p_WT_W = {0.0, 1.0, -11.0};
  state->target_radius_m = 0.15;
}

CameraConfig BenchCamera(int w, int h) {
  CameraConfig c;
  c.width_px = w;
  c.height_px = h;
  c.focal_px = 0.5 * w;
  return c;
}

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

// Process CPU time (all threads), s.
double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Wall and CPU seconds of the fastest (by wall time) of `repeats` calls of `pass`.
struct Timing {
  double wall_s = 0.0, cpu_s = 0.0;
};
template <class Pass>
Timing Fastest(int repeats, Pass pass) {
  Timing best;
  for (int k = 0; k < std::max(1, repeats); ++k) {
    const auto t0 = Clock::now();
    const double c0 = CpuSeconds();
    pass();
    const Timing t{Seconds(t0, Clock::now()), CpuSeconds() - c0};
    if (k == 0 || t.wall_s < best.wall_s) best = t;
  }
  return best;
}

}  // namespace

RenderBenchmarkResult RunRenderBenchmark(const RenderBenchmarkOptions& options) {
  RenderBenchmarkResult result;
  const char* lp = std::getenv("LP_NUM_THREADS");
  result.lp_num_threads = lp ? lp : "";
  const std::vector<std::string> backends =
      options.backends.empty() ? AvailableGlBackends() : options.backends;
  SceneConfig scene;
  scene.ground.pattern = options.ground_pattern;
  if (options.scene) scene = *options.scene;
  ValidateSceneConfig(scene);
  const int n = std::max(1, options.frames);
  for (const std::string& name : backends) {
    BackendBenchmark b;
    b.backend = name;
    RenderConfig rc;
    rc.backend = name;
    CameraPose pose;
    SceneState state;
    cv::Mat frame;
    // Render only, 640x480.
    {
      const CameraConfig cam = BenchCamera(640, 480);
      auto r = CreateRenderer(rc, cam, scene);
      b.description = r->description();
      for (int i = 0; i < options.warmup_frames; ++i) {
        ScriptedFrame(i, cam, &pose, &state);
        r->Render(state, pose, &frame);
      }
      b.render_fps_640x480 = n / Fastest(options.repeats, [&] {
                                   for (int i = 0; i < n; ++i) {
                                     ScriptedFrame(i, cam, &pose, &state);
                                     r->Render(state, pose, &frame);
                                   }
                                 }).wall_s;
    }
    // 1280x720: render only; detect only (on stored frames); render + detect.
    {
      const CameraConfig cam = BenchCamera(1280, 720);
      auto r = CreateRenderer(rc, cam, scene);
      RedBalloonDetector detector;
      cv::Mat bgra;
      for (int i = 0; i < options.warmup_frames; ++i) {
        ScriptedFrame(i, cam, &pose, &state);
        r->Render(state, pose, &frame);
        r->RenderBgra(state, pose, &bgra);
        detector.Detect(bgra);
      }
      const Timing render = Fastest(options.repeats, [&] {
        for (int i = 0; i < n; ++i) {
          ScriptedFrame(i, cam, &pose, &state);
          r->Render(state, pose, &frame);
        }
      });
      b.render_fps_1280x720 = n / render.wall_s;
      b.render_cpu_ms_1280x720 = 1e3 * render.cpu_s / n;

      // Detection as in the loop: on the BGRA read-back (CameraSensor::Capture).
      std::vector<cv::Mat> stored(16);
      for (int i = 0; i < 16; ++i) {
        ScriptedFrame(i * std::max(1, n / 16), cam, &pose, &state);
        r->RenderBgra(state, pose, &stored[i]);
      }
      int hits = 0;
      const Timing detect = Fastest(options.repeats, [&] {
        for (int i = 0; i < n; ++i) hits += detector.Detect(stored[i % stored.size()]).detected;
      });
      b.detect_fps_1280x720 = n / detect.wall_s;
      b.detect_cpu_ms_1280x720 = 1e3 * detect.cpu_s / n;

      b.render_detect_fps_1280x720 = n / Fastest(options.repeats, [&] {
                                           for (int i = 0; i < n; ++i) {
                                             ScriptedFrame(i, cam, &pose, &state);
                                             r->RenderBgra(state, pose, &bgra);
                                             hits += detector.Detect(bgra).detected;
                                           }
                                         }).wall_s;
      (void)hits;
    }
    result.backends.push_back(b);
  }
  return result;
}

std::vector<std::pair<std::string, double>> BenchmarkFigures(const RenderBenchmarkResult& result) {
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < result.backends.size(); ++i) {
    const BackendBenchmark& b = result.backends[i];
    const std::vector<std::pair<std::string, double>> figures = {
        {"render_fps_640x480", b.render_fps_640x480},
        {"render_fps_1280x720", b.render_fps_1280x720},
        {"detect_fps_1280x720", b.detect_fps_1280x720},
        {"render_detect_fps_1280x720", b.render_detect_fps_1280x720},
        {"render_cpu_ms_1280x720", b.render_cpu_ms_1280x720},
        {"detect_cpu_ms_1280x720", b.detect_cpu_ms_1280x720}};
    for (const auto& [key, value] : figures) {
      if (i == 0) out.emplace_back(key, value);
      out.emplace_back(key + "_" + b.backend, value);
    }
  }
  return out;
}

}  // namespace isim::render
