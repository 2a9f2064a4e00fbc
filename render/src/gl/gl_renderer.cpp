#include "gl_renderer.hpp"

namespace isim::render {

void GlRenderer::Render(const SceneState& state, const CameraPose& pose, cv::Mat* bgr) {
  MakeCurrent();
  drawer_->Draw(state, pose, bgr);
}

void GlRenderer::RenderBgra(const SceneState& state, const CameraPose& pose, cv::Mat* bgra) {
  MakeCurrent();
  drawer_->Draw(state, pose, bgra, /*bgra=*/true);
}

std::string GlRenderer::description() const {
  const_cast<GlRenderer*>(this)->MakeCurrent();
  return drawer_->Description() + DescriptionSuffix();
}

void GlRenderer::CreateDrawer(gl::ProcLoader loader, const std::string& backend,
                              const CameraConfig& camera, const SceneConfig& scene) {
  MakeCurrent();
  gl::LoadApi(loader, backend, &api_);
  drawer_ = std::make_unique<GlSceneDrawer>(&api_, camera, scene);
}

void GlRenderer::DestroyDrawer() {
  if (drawer_) {
    MakeCurrent();
    drawer_.reset();
  }
}

}  // namespace isim::render
