// Off-screen renderer of the onboard camera view (conventions #10: behind an interface).
//
// Back-ends: "osmesa" (Mesa's off-screen library) and "egl" (EGL surfaceless/device platform);
// both run the same OpenGL 3.3 core drawing code into a framebuffer object, on Mesa llvmpipe
// (no display, no X, no GPU). "null" draws without GL: a flat sky/ground split at the horizon and
// the balloon's exact projected ellipse (no distractors, no texture) — for tests and machines
// without GL. "auto" takes the environment variable ISIM_RENDER_BACKEND if set, else the first
// of egl, osmesa that initialises; it never falls back to "null".
//
// A Renderer owns its GL context; use one instance from one thread at a time (a thread may
// switch between instances). Images are BGR 8-bit (BGRA from RenderBgra), rows top to bottom,
// and follow the pixel convention of camera.hpp: the GL projection is built from the same
// Intrinsics, so a world point lands on the pixel ProjectPoint() reports.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "isim/render/camera.hpp"
#include "isim/render/scene.hpp"
#include "isim/base/serialize.hpp"

namespace isim::render {

struct RenderConfig {
  std::string backend = "auto";  // "auto", "osmesa", "egl", "null"

  template <class Archive>
  void Serialize(Archive* a) {
    a->VisitChoice("backend", &backend, {"auto", "osmesa", "egl", "null"});
  }
};

class Renderer {
 public:
  virtual ~Renderer() = default;
  // Renders the view of camera `pose` into *bgr (reallocated to height x width CV_8UC3 if
  // needed). Throws std::runtime_error on a GL failure.
  virtual void Render(const SceneState& state, const CameraPose& pose, cv::Mat* bgr) = 0;
  cv::Mat Render(const SceneState& state, const CameraPose& pose) {
    cv::Mat out;
    Render(state, pose, &out);
    return out;
  }
  // The same view as BGRA (alpha 255) into *bgra, CV_8UC4. The GL back-ends hand over their
  // read-back as is, skipping the BGR conversion; the camera sensor feeds this to the detector.
  // The default converts Render()'s image.
  virtual void RenderBgra(const SceneState& state, const CameraPose& pose, cv::Mat* bgra);
  // "osmesa", "egl" or "null".
  virtual std::string backend() const = 0;
  // GL_RENDERER and GL_VERSION strings ("none" for null).
  virtual std::string description() const = 0;
};

// True if the back-end was compiled in (it may still fail to initialise at run time).
bool BackendCompiledIn(const std::string& backend);
// Compiled-in GL back-ends that initialise here, in "auto" order (cached after the first call).
std::vector<std::string> AvailableGlBackends();

// Creates a renderer. Throws InputError for an unknown backend name, and std::runtime_error
// naming the back-end and the reason when it is not compiled in or fails to initialise.
std::unique_ptr<Renderer> CreateRenderer(const RenderConfig& config, const CameraConfig& camera,
                                         const SceneConfig& scene);

}  // namespace isim::render
