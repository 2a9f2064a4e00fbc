#include "isim/render/renderer.hpp"

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "gl/backends.hpp"
#include "isim/base/errors.hpp"
#include "isim/base/module_loader.hpp"

namespace isim::render {

namespace {

// The GL back-ends, in the isim_gl module (gl/backends.hpp), loaded when first asked for.
const GlModule& Gl(const std::string& backend) {
  if (!BackendCompiledIn(backend))
    throw std::runtime_error(
        backend == "osmesa"
            ? "render backend 'osmesa' is not compiled in (OSMesa was not found at build time; "
              "install libosmesa6-dev and rebuild, or use backend 'egl')"
            : "render backend 'egl' is not compiled in (EGL was not found at build time; install "
              "libegl-dev and libegl1-mesa-dev and rebuild, or use backend 'osmesa')");
  static const GlModule* module =
      static_cast<const GlModule*>(LoadModule("isim_gl", "the OpenGL renderers (OSMesa, EGL)"));
  return *module;
}

}  // namespace

void Renderer::RenderBgra(const SceneState& state, const CameraPose& pose, cv::Mat* bgra) {
  cv::Mat bgr;
  Render(state, pose, &bgr);
  cv::cvtColor(bgr, *bgra, cv::COLOR_BGR2BGRA);
}

namespace {

// No GL: flat sky and ground split at the horizon, and the balloon's exact image.
class NullRenderer final : public Renderer {
 public:
  NullRenderer(const CameraConfig& camera, const SceneConfig& scene)
      : K_(IntrinsicsOf(camera)), scene_(scene) {}

  void Render(const SceneState& state, const CameraPose& pose, cv::Mat* bgr) override {
    auto colour = [](const Eigen::Vector3d& rgb) {
      return cv::Scalar(255.0 * rgb.z(), 255.0 * rgb.y(), 255.0 * rgb.x());
    };
    bgr->create(K_.height_px, K_.width_px, CV_8UC3);
    bgr->setTo(colour(scene_.sky.horizon_rgb));
    // Ground: the part of the image rectangle where the ray points down, g(u, v) > 0 with
    // g affine in (u, v); one Sutherland-Hodgman clip of the rectangle.
    const double height = scene_.ground.ground_down_m - pose.p_WC_W.z();
    if (height > 0.0) {
      const Eigen::Vector3d r3 = pose.R_WC.row(2).transpose();
      auto g = [&](const Eigen::Vector2d& px) {
        const Eigen::Vector2d p = PixelToNormalised(K_, px);
        return r3.x() * p.x() + r3.y() * p.y() + r3.z();
      };
      const double w = K_.width_px - 0.5, h = K_.height_px - 0.5;
      const Eigen::Vector2d corners[4] = {{-0.5, -0.5}, {w, -0.5}, {w, h}, {-0.5, h}};
      std::vector<cv::Point> poly;
      constexpr int kShift = 4;
      auto push = [&](const Eigen::Vector2d& p) {
        poly.emplace_back(static_cast<int>(std::lround(p.x() * (1 << kShift))),
                          static_cast<int>(std::lround(p.y() * (1 << kShift))));
      };
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector2d& a = corners[i];
        const Eigen::Vector2d& b = corners[(i + 1) % 4];
        const double ga = g(a), gb = g(b);
        if (ga > 0) push(a);
        if ((ga > 0) != (gb > 0)) push(a + (b - a) * (ga / (ga - gb)));
      }
      if (poly.size() >= 3)
        cv::fillConvexPoly(*bgr, poly.data(), static_cast<int>(poly.size()),
                           colour(scene_.ground.grass_rgb), cv::LINE_8, kShift);
    }
    // Balloon: a pixel is balloon iff its centre ray hits the sphere (as in the GL shader).
    if (state.target_present) {
      const SphereImage img = ProjectSphere(K_, pose, state.p_WT_W, state.target_radius_m);
      if (img.valid) {
        const Eigen::Vector3d c = pose.R_WC.transpose() * (state.p_WT_W - pose.p_WC_W);
        const double r2 = state.target_radius_m * state.target_radius_m;
        const int u0 = std::max(0, static_cast<int>(std::floor(img.bbox_px(0))));
        const int v0 = std::max(0, static_cast<int>(std::floor(img.bbox_px(1))));
        const int u1 = std::min(K_.width_px - 1, static_cast<int>(std::ceil(img.bbox_px(2))));
        const int v1 = std::min(K_.height_px - 1, static_cast<int>(std::ceil(img.bbox_px(3))));
        const Eigen::Vector3d rgb = scene_.balloon.rgb * (0.5 * (1.0 + scene_.sky.ambient));
        const cv::Vec3b px(cv::saturate_cast<uchar>(255.0 * rgb.z()),
                           cv::saturate_cast<uchar>(255.0 * rgb.y()),
                           cv::saturate_cast<uchar>(255.0 * rgb.x()));
        for (int v = v0; v <= v1; ++v) {
          for (int u = u0; u <= u1; ++u) {
            const Eigen::Vector2d p = PixelToNormalised(K_, Eigen::Vector2d(u, v));
            const Eigen::Vector3d d(p.x(), p.y(), 1.0);
            if (c.cross(d).squaredNorm() <= r2 * d.squaredNorm()) bgr->at<cv::Vec3b>(v, u) = px;
          }
        }
      }
    }
  }
  std::string backend() const override { return "null"; }
  std::string description() const override { return "none (flat CPU drawing, no GL)"; }

 private:
  Intrinsics K_;
  SceneConfig scene_;
};

std::unique_ptr<Renderer> CreateByName(const std::string& name, const CameraConfig& camera,
                                       const SceneConfig& scene) {
  if (name == "osmesa") return Gl(name).CreateOsmesa(camera, scene);
  if (name == "egl") return Gl(name).CreateEgl(camera, scene);
  if (name == "null") return std::make_unique<NullRenderer>(camera, scene);
  throw InputError("render backend: expected auto, osmesa, egl or null, got '" + name + "'");
}

}  // namespace

bool BackendCompiledIn(const std::string& backend) {
#ifdef ISIM_RENDER_HAVE_OSMESA
  if (backend == "osmesa") return true;
#endif
#ifdef ISIM_RENDER_HAVE_EGL
  if (backend == "egl") return true;
#endif
  return backend == "null";
}

std::vector<std::string> AvailableGlBackends() {
  static std::once_flag once;
  static std::vector<std::string> available;
  std::call_once(once, [] {
    CameraConfig tiny;
    tiny.width_px = 64;
    tiny.height_px = 48;
    tiny.focal_px = 32;
    SceneConfig scene;
    scene.distractors.clear();
    for (const char* name : {"egl", "osmesa"}) {
      if (!BackendCompiledIn(name)) continue;
      try {
        CreateByName(name, tiny, scene);
        available.emplace_back(name);
      } catch (const std::exception&) {
        // Not usable here; CreateRenderer reports why when asked for it by name.
      }
    }
  });
  return available;
}

std::unique_ptr<Renderer> CreateRenderer(const RenderConfig& config, const CameraConfig& camera,
                                         const SceneConfig& scene) {
  ValidateCameraConfig(camera);
  ValidateSceneConfig(scene);
  std::string name = config.backend;
  if (name == "auto") {
    const char* env = std::getenv("ISIM_RENDER_BACKEND");
    if (env != nullptr && *env != '\0' && std::string(env) != "auto") {
      name = env;
      if (name != "osmesa" && name != "egl" && name != "null")
        throw InputError("ISIM_RENDER_BACKEND: expected auto, osmesa, egl or null, got '" +
                         name + "'");
    }
  }
  if (name != "auto") return CreateByName(name, camera, scene);
  std::string errors;
  for (const char* candidate : {"egl", "osmesa"}) {
    try {
      return CreateByName(candidate, camera, scene);
    } catch (const std::runtime_error& e) {
      errors += std::string("\n  ") + e.what();
    }
  }
  throw std::runtime_error("render backend 'auto': no OpenGL back-end could be created:" + errors);
}

}  // namespace isim::render
