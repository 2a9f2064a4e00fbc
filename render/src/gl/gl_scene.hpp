// Private: the GL drawing code shared by the OSMesa and EGL back-ends (through GlRenderer,
// gl_renderer.hpp). Everything here needs a current OpenGL 3.3 core context whose entry points
// are in `api`. Its pieces: gl_shaders (programs), gl_meshes (static meshes), gl_projection
// (screen geometry).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "gl_api.hpp"
#include "gl_daylight.hpp"
#include "gl_meshes.hpp"
#include "gl_shaders.hpp"
#include "isim/render/camera.hpp"
#include "isim/render/renderer.hpp"
#include "isim/render/scene.hpp"

namespace isim::render {

class GlSceneDrawer {
 public:
  // Compiles the shaders, uploads the meshes and creates the framebuffer object.
  // Throws std::runtime_error with the GL log on failure.
  GlSceneDrawer(const gl::Api* api, const CameraConfig& camera, const SceneConfig& scene);
  // The context must be current.
  ~GlSceneDrawer();
  GlSceneDrawer(const GlSceneDrawer&) = delete;
  GlSceneDrawer& operator=(const GlSceneDrawer&) = delete;

  // Draws and reads back into *image: BGR (CV_8UC3), or with `bgra` BGRA (CV_8UC4).
  void Draw(const SceneState& state, const CameraPose& pose, cv::Mat* image, bool bgra = false);
  std::string Description() const;

 private:
  void CheckGl(const char* where) const;
  // With MSAA: the multisampled framebuffer the frame is drawn into (fbo_ gets its resolve).
  void CreateMultisampleFramebuffer();
  // The noise texture (terrain, clouds) and the daylight horizon table, when the scene uses them.
  void CreateTextures();
  // Sets the lighting, haze and daylight uniforms program `p` declares (others are ignored).
  void SetOutdoorUniforms(unsigned p) const;
  // scene.shadows: the depth texture and its framebuffer; the pass that fills it for a frame
  // (light_ and shadow_on_ for the frame), and the uniforms that read it.
  void CreateShadowMap();
  void DrawShadowMap(const CameraPose& pose, const SceneState& state);
  void SetShadowUniforms(unsigned p) const;
  // A marker as a placed unit mesh (a disc: the cylinder, standing on its base; an ellipsoid: the
  // centred sphere), and the draw of a placed mesh with the current program's scale, offset and
  // (l_rgb >= 0) colour uniforms.
  gl::MeshObject MarkerObject(const SceneMarker& m) const;
  void DrawMeshObject(const gl::MeshObject& o, const CameraPose& pose, int l_scale, int l_offset,
                      int l_rgb) const;

  const gl::Api* gl_;
  CameraConfig camera_;
  Intrinsics K_;
  SceneConfig scene_;
  std::vector<gl::MeshObject> objects_;
  int cyl_first_ = 0, cyl_count_ = 0, sph_first_ = 0, sph_count_ = 0;  // unit meshes for markers
  unsigned fbo_ = 0, colour_rb_ = 0, depth_rb_ = 0;
  unsigned ms_fbo_ = 0, ms_colour_rb_ = 0, ms_depth_rb_ = 0;  // msaa_samples > 1
  unsigned noise_tex_ = 0, horizon_tex_ = 0;                  // 0: not used by the scene
  unsigned shadow_fbo_ = 0, shadow_tex_ = 0;                  // scene.shadows
  Eigen::Matrix4f light_ = Eigen::Matrix4f::Identity();       // camera-centred NED -> map clip
  bool shadow_on_ = false;                                    // this frame has shadows
  double cloud_threshold_ = 1.0;
  gl::DaylightSky daylight_;  // sky.model daylight
  Eigen::Vector3f sun_rgb_, ambient_rgb_;  // direct and sky light (gradient: white, by ambient)
  unsigned vao_mesh_ = 0, vbo_mesh_ = 0, vao_empty_ = 0;
  gl::ScenePrograms prog_;
  cv::Mat bgra_;  // read-back buffer
};

}  // namespace isim::render
