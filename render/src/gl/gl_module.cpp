// The isim_gl module's entry point (backends.hpp).
#include <cstring>
#include <stdexcept>

#include "backends.hpp"
#include "isim/base/module_loader.hpp"

namespace isim::render {

const void*& CurrentGlOwner() {
  thread_local const void* owner = nullptr;
  return owner;
}

// A back-end this build has not is refused before the module is asked (renderer.cpp).
#ifndef ISIM_RENDER_HAVE_OSMESA
std::unique_ptr<Renderer> CreateOsmesaRenderer(const CameraConfig&, const SceneConfig&) {
  throw std::runtime_error("render backend 'osmesa' is not compiled in");
}
#endif
#ifndef ISIM_RENDER_HAVE_EGL
std::unique_ptr<Renderer> CreateEglRenderer(const CameraConfig&, const SceneConfig&) {
  throw std::runtime_error("render backend 'egl' is not compiled in");
}
#endif

namespace {

class MesaModule final : public GlModule {
 public:
  std::unique_ptr<Renderer> CreateOsmesa(const CameraConfig& camera, const SceneConfig& scene) const override {
    return CreateOsmesaRenderer(camera, scene);
  }
  std::unique_ptr<Renderer> CreateEgl(const CameraConfig& camera, const SceneConfig& scene) const override {
    return CreateEglRenderer(camera, scene);
  }
};

}  // namespace
}  // namespace isim::render

extern "C" __attribute__((visibility("default"))) const void* isim_module_isim_gl(const char* abi) {
  static const isim::render::MesaModule module;
  return std::strcmp(abi, isim::kModuleAbi) == 0 ? &module : nullptr;
}
