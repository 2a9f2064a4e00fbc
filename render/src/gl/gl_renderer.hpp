// Private: what the OSMesa and EGL renderers share. A back-end creates its context and supplies
// MakeCurrent; the frame calls (Render, RenderBgra, description) make the context current and go
// to one GlSceneDrawer, whose Draw reads the frame back.
#pragma once

#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "gl_api.hpp"
#include "gl_scene.hpp"
#include "isim/render/renderer.hpp"

namespace isim::render {

class GlRenderer : public Renderer {
 public:
  void Render(const SceneState& state, const CameraPose& pose, cv::Mat* bgr) final;
  void RenderBgra(const SceneState& state, const CameraPose& pose, cv::Mat* bgra) final;
  // The drawer's GL_RENDERER / GL_VERSION, then DescriptionSuffix().
  std::string description() const final;

 protected:
  // Makes the back-end's context current on this thread (skipped if it already is); throws
  // std::runtime_error on failure.
  virtual void MakeCurrent() = 0;
  // Appended to description(), e.g. the EGL platform.
  virtual std::string DescriptionSuffix() const { return std::string(); }

  // With the context made current: loads the entry points through `loader` (errors name
  // `backend`) and builds the drawer.
  void CreateDrawer(gl::ProcLoader loader, const std::string& backend, const CameraConfig& camera,
                    const SceneConfig& scene);
  // Destroys the drawer, if any, with the context made current. Call it from the back-end's
  // destructor, before the context goes.
  void DestroyDrawer();

 private:
  gl::Api api_;
  std::unique_ptr<GlSceneDrawer> drawer_;
};

}  // namespace isim::render
