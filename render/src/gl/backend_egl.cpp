// EGL back-end: Mesa's surfaceless platform (EGL_MESA_platform_surfaceless), else the device
// platform (EGL_EXT_platform_device), with a core 3.3 context made current without a surface
// (EGL_KHR_surfaceless_context) or, failing that, with a 16x16 pbuffer. Drawing goes to the
// shared framebuffer object.
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "backends.hpp"
#include "gl_renderer.hpp"

namespace isim::render {

namespace {

void* EglProc(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

bool HasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string EglError(const char* what) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "0x%04x", static_cast<unsigned>(eglGetError()));
  return std::string("egl: ") + what + " failed (error " + buf + ")";
}

// eglTerminate would invalidate every context on the display, so displays are reference counted
// across renderers.
std::mutex& DisplayMutex() {
  static std::mutex m;
  return m;
}
std::map<EGLDisplay, int>& DisplayRefs() {
  static std::map<EGLDisplay, int> refs;
  return refs;
}

EGLDisplay OpenDisplay(std::string* platform) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  std::string tried;
  if (get_platform_display != nullptr && HasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    EGLint major = 0, minor = 0;
    if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
      *platform = "surfaceless";
      return d;
    }
    tried += " surfaceless";
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  if (get_platform_display != nullptr && query_devices != nullptr &&
      HasExtension(client, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[16];
    EGLint n = 0;
    if (query_devices(16, devices, &n)) {
      for (EGLint i = 0; i < n; ++i) {
        EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        EGLint major = 0, minor = 0;
        if (d != EGL_NO_DISPLAY && eglInitialize(d, &major, &minor)) {
          *platform = "device";
          return d;
        }
      }
    }
    tried += " device";
  }
  throw std::runtime_error("egl: no usable display (tried:" + tried +
                           "); Mesa's EGL (libegl-mesa0) with llvmpipe is needed");
}

class EglRenderer final : public GlRenderer {
 public:
  EglRenderer(const CameraConfig& camera, const SceneConfig& scene) {
    {
      std::lock_guard<std::mutex> lock(DisplayMutex());
      display_ = OpenDisplay(&platform_);
      ++DisplayRefs()[display_];
    }
    try {
      Create(camera, scene);
    } catch (...) {
      Destroy();
      throw;
    }
  }
  ~EglRenderer() override { Destroy(); }

  std::string backend() const override { return "egl"; }

 private:
  std::string DescriptionSuffix() const override { return " (EGL " + platform_ + ")"; }

  void Create(const CameraConfig& camera, const SceneConfig& scene) {
    if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error(EglError("eglBindAPI(OpenGL)"));
    const char* ext = eglQueryString(display_, EGL_EXTENSIONS);
    const bool surfaceless = HasExtension(ext, "EGL_KHR_surfaceless_context");
    const EGLint config_attribs[] = {EGL_SURFACE_TYPE, surfaceless ? 0 : EGL_PBUFFER_BIT,
                                     EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                     EGL_NONE};
    EGLConfig config = nullptr;
    EGLint n = 0;
    if (!eglChooseConfig(display_, config_attribs, &config, 1, &n) || n < 1) {
      if (!surfaceless || !HasExtension(ext, "EGL_KHR_no_config_context"))
        throw std::runtime_error(EglError("eglChooseConfig"));
      config = EGL_NO_CONFIG_KHR;
    }
    const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3,
                                      EGL_CONTEXT_MINOR_VERSION, 3,
                                      EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                      EGL_NONE};
    context_ = eglCreateContext(display_, config, EGL_NO_CONTEXT, context_attribs);
    if (context_ == EGL_NO_CONTEXT)
      throw std::runtime_error(EglError("eglCreateContext(OpenGL 3.3 core)"));
    if (!surfaceless) {
      const EGLint pbuffer_attribs[] = {EGL_WIDTH, 16, EGL_HEIGHT, 16, EGL_NONE};
      surface_ = eglCreatePbufferSurface(display_, config, pbuffer_attribs);
      if (surface_ == EGL_NO_SURFACE) throw std::runtime_error(EglError("eglCreatePbufferSurface"));
    }
    CreateDrawer(&EglProc, "egl", camera, scene);
  }

  void MakeCurrent() override {
    if (CurrentGlOwner() == this && eglGetCurrentContext() == context_) return;
    // Another back-end may have re-pointed Mesa's dispatch behind EGL's back: release first so
    // the make-current below is not skipped as a no-op.
    if (eglGetCurrentContext() == context_)
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (!eglMakeCurrent(display_, surface_, surface_, context_))
      throw std::runtime_error(EglError("eglMakeCurrent"));
    CurrentGlOwner() = this;
  }

  void Destroy() {
    if (display_ == EGL_NO_DISPLAY) return;
    if (context_ != EGL_NO_CONTEXT) {
      DestroyDrawer();
      if (eglGetCurrentContext() == context_)
        eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
      context_ = EGL_NO_CONTEXT;
    }
    if (CurrentGlOwner() == this) CurrentGlOwner() = nullptr;
    if (surface_ != EGL_NO_SURFACE) eglDestroySurface(display_, surface_);
    surface_ = EGL_NO_SURFACE;
    std::lock_guard<std::mutex> lock(DisplayMutex());
    if (--DisplayRefs()[display_] == 0) {
      DisplayRefs().erase(display_);
      eglTerminate(display_);
    }
    display_ = EGL_NO_DISPLAY;
  }

  EGLDisplay display_ = EGL_NO_DISPLAY;
  EGLContext context_ = EGL_NO_CONTEXT;
  EGLSurface surface_ = EGL_NO_SURFACE;
  std::string platform_;
};

}  // namespace

std::unique_ptr<Renderer> CreateEglRenderer(const CameraConfig& camera, const SceneConfig& scene) {
  return std::make_unique<EglRenderer>(camera, scene);
}

}  // namespace isim::render
