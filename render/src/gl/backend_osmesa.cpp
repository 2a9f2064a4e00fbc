// OSMesa back-end: a core-profile OSMesa context with a tiny default buffer; the drawing goes to
// the shared framebuffer object.
#include <GL/osmesa.h>

#include <stdexcept>
#include <vector>

#include "backends.hpp"
#include "gl_renderer.hpp"

namespace isim::render {

namespace {

void* OsmesaProc(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

class OsmesaRenderer final : public GlRenderer {
 public:
  OsmesaRenderer(const CameraConfig& camera, const SceneConfig& scene) : buffer_(16 * 16 * 4) {
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA,
                           OSMESA_DEPTH_BITS, 0,
                           OSMESA_STENCIL_BITS, 0,
                           OSMESA_ACCUM_BITS, 0,
                           OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3,
                           OSMESA_CONTEXT_MINOR_VERSION, 3,
                           0};
    context_ = OSMesaCreateContextAttribs(attribs, nullptr);
    if (context_ == nullptr)
      throw std::runtime_error("osmesa: cannot create an OpenGL 3.3 core context");
    try {
      CreateDrawer(&OsmesaProc, "osmesa", camera, scene);
    } catch (...) {
      Destroy();
      throw;
    }
  }
  ~OsmesaRenderer() override { Destroy(); }

  std::string backend() const override { return "osmesa"; }

 private:
  void MakeCurrent() override {
    if (CurrentGlOwner() == this && OSMesaGetCurrentContext() == context_) return;
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, 16, 16))
      throw std::runtime_error("osmesa: OSMesaMakeCurrent failed");
    CurrentGlOwner() = this;
  }
  void Destroy() {
    if (context_ == nullptr) return;
    DestroyDrawer();
    if (OSMesaGetCurrentContext() == context_) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    if (CurrentGlOwner() == this) CurrentGlOwner() = nullptr;
    OSMesaDestroyContext(context_);
    context_ = nullptr;
  }

  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
};

}  // namespace

std::unique_ptr<Renderer> CreateOsmesaRenderer(const CameraConfig& camera, const SceneConfig& scene) {
  return std::make_unique<OsmesaRenderer>(camera, scene);
}

}  // namespace isim::render
