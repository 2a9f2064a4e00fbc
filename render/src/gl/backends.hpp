// The isim_gl module (private to render/): the OpenGL renderers, OSMesa and EGL, and what links
// Mesa. isim_render's CreateRenderer (renderer.cpp) loads it the first time a GL back-end is
// asked for (isim/base/module_loader.hpp), so only the processes that render load Mesa (and
// LLVM behind llvmpipe). A back-end that was not compiled in throws std::runtime_error saying so.
#pragma once

#include <memory>

#include "isim/render/renderer.hpp"

namespace isim::render {

// Module side: the constructors of the concrete renderers.
std::unique_ptr<Renderer> CreateOsmesaRenderer(const CameraConfig& camera, const SceneConfig& scene);
std::unique_ptr<Renderer> CreateEglRenderer(const CameraConfig& camera, const SceneConfig& scene);

// Which GL back-end made its context current last on this thread (switching needs a real
// make-current on both sides: OSMesa and EGL share Mesa's dispatch).
const void*& CurrentGlOwner();

// What the module provides (each as the constructor above).
class GlModule {
 public:
  virtual std::unique_ptr<Renderer> CreateOsmesa(const CameraConfig& camera, const SceneConfig& scene) const = 0;
  virtual std::unique_ptr<Renderer> CreateEgl(const CameraConfig& camera, const SceneConfig& scene) const = 0;

 protected:
  ~GlModule() = default;
};

}  // namespace isim::render
