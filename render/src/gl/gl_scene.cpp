// The GL scene drawer: owns the framebuffer object, the programs (gl_shaders) and the mesh
// buffer (gl_meshes), the outdoor textures (gl_noise, gl_daylight), and draws a frame: sky and
// ground bands, distractors and markers, the balloon, the MSAA resolve if any, the read-back.
#include "gl_scene.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "gl_noise.hpp"
#include "gl_projection.hpp"

namespace isim::render {

GlSceneDrawer::GlSceneDrawer(const gl::Api* api, const CameraConfig& camera,
                             const SceneConfig& scene)
    : gl_(api), camera_(camera), K_(IntrinsicsOf(camera)), scene_(DrawnScene(scene)) {
  ValidateSceneConfig(scene);
  // Framebuffer object: RGBA8 colour + 24-bit depth.
  gl_->GenFramebuffers(1, &fbo_);
  gl_->BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_->GenRenderbuffers(1, &colour_rb_);
  gl_->BindRenderbuffer(GL_RENDERBUFFER, colour_rb_);
  gl_->RenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, K_.width_px, K_.height_px);
  gl_->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_rb_);
  gl_->GenRenderbuffers(1, &depth_rb_);
  gl_->BindRenderbuffer(GL_RENDERBUFFER, depth_rb_);
  gl_->RenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, K_.width_px, K_.height_px);
  gl_->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_rb_);
  const GLenum status = gl_->CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: framebuffer incomplete (status " + std::to_string(status) +
                             ")");

  if (scene_.msaa_samples > 1) CreateMultisampleFramebuffer();
  if (scene_.shadows.enabled) CreateShadowMap();

  // Lighting: the daylight sky's sun and sky light, or white light split by `ambient`.
  const SkyConfig& sky = scene_.sky;
  const double el = sky.sun_elevation_deg * M_PI / 180.0, az = sky.sun_azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d sun_W(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              -std::sin(el));
  if (sky.model == "daylight") {
    daylight_ = gl::MakeDaylightSky(sky.turbidity, sun_W, sky.ambient);
    sun_rgb_ = daylight_.sun_rgb.cast<float>();
    ambient_rgb_ = daylight_.ambient_rgb.cast<float>();
  } else {
    sun_rgb_ = Eigen::Vector3f::Constant(float(1.0 - sky.ambient));
    ambient_rgb_ = Eigen::Vector3f::Constant(float(sky.ambient));
  }
  CreateTextures();

  // Programs: sky, ground (near and fog band), distractor meshes, balloon.
  prog_ = gl::BuildScenePrograms(gl_, scene_);

  // Static meshes, one object per distractor part.
  gl::SceneMeshes meshes = gl::BuildSceneMeshes(scene_.distractors);
  const std::vector<gl::Vertex>& all = meshes.vertices;
  objects_ = std::move(meshes.objects);
  cyl_first_ = meshes.cyl_first;
  cyl_count_ = meshes.cyl_count;
  sph_first_ = meshes.sph_first;
  sph_count_ = meshes.sph_count;
  // One vertex buffer for all meshes (attributes 0: position, 1: normal); no attributes for
  // the background and balloon passes, which make their vertices from gl_VertexID.
  gl_->GenVertexArrays(1, &vao_mesh_);
  gl_->BindVertexArray(vao_mesh_);
  gl_->GenBuffers(1, &vbo_mesh_);
  gl_->BindBuffer(GL_ARRAY_BUFFER, vbo_mesh_);
  gl_->BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(gl::Vertex)),
                  all.data(), GL_STATIC_DRAW);
  gl_->VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(gl::Vertex), nullptr);
  gl_->EnableVertexAttribArray(0);
  gl_->VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(gl::Vertex),
                           reinterpret_cast<const void*>(3 * sizeof(float)));
  gl_->EnableVertexAttribArray(1);
  gl_->GenVertexArrays(1, &vao_empty_);
  gl_->BindVertexArray(0);
  CheckGl("setup");
}

GlSceneDrawer::~GlSceneDrawer() {
  gl_->DeleteProgram(prog_.sky);
  gl_->DeleteProgram(prog_.ground);
  gl_->DeleteProgram(prog_.ground_fog);
  gl_->DeleteProgram(prog_.mesh);
  gl_->DeleteProgram(prog_.balloon);
  gl_->DeleteBuffers(1, &vbo_mesh_);
  gl_->DeleteVertexArrays(1, &vao_mesh_);
  gl_->DeleteVertexArrays(1, &vao_empty_);
  gl_->DeleteRenderbuffers(1, &colour_rb_);
  gl_->DeleteRenderbuffers(1, &depth_rb_);
  gl_->DeleteFramebuffers(1, &fbo_);
  if (ms_fbo_ != 0) {
    gl_->DeleteRenderbuffers(1, &ms_colour_rb_);
    gl_->DeleteRenderbuffers(1, &ms_depth_rb_);
    gl_->DeleteFramebuffers(1, &ms_fbo_);
  }
  if (noise_tex_ != 0) gl_->DeleteTextures(1, &noise_tex_);
  if (horizon_tex_ != 0) gl_->DeleteTextures(1, &horizon_tex_);
  if (shadow_fbo_ != 0) {
    gl_->DeleteProgram(prog_.shadow);
    gl_->DeleteTextures(1, &shadow_tex_);
    gl_->DeleteFramebuffers(1, &shadow_fbo_);
  }
}

void GlSceneDrawer::CreateShadowMap() {
  const int n = scene_.shadows.map_px;
  GLint max_size = 0;
  gl_->GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  if (n > max_size)
    throw std::runtime_error("render: scene.shadows.map_px " + std::to_string(n) +
                             " is more than this OpenGL's GL_MAX_TEXTURE_SIZE (" +
                             std::to_string(max_size) + ")");
  gl_->GenTextures(1, &shadow_tex_);
  gl_->ActiveTexture(GL_TEXTURE2);
  gl_->BindTexture(GL_TEXTURE_2D, shadow_tex_);
  gl_->TexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, n, n, 0, GL_DEPTH_COMPONENT,
                  GL_UNSIGNED_INT, nullptr);
  // Linear filtering of a comparison: the 2x2 texels' lit fraction (soft edges a texel wide).
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  gl_->ActiveTexture(GL_TEXTURE0);
  gl_->GenFramebuffers(1, &shadow_fbo_);
  gl_->BindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
  gl_->FramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_tex_, 0);
  gl_->DrawBuffer(GL_NONE);
  gl_->ReadBuffer(GL_NONE);
  const GLenum status = gl_->CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: shadow map framebuffer incomplete (status " +
                             std::to_string(status) + ")");
  gl_->BindFramebuffer(GL_FRAMEBUFFER, fbo_);
}

// The map looks down the sun's rays (orthographic) at a square of extent_m a side in the map's
// plane, centred on the ground 0.4 extent_m ahead of the camera (the horizontal part of its
// optical axis), that centre snapped to whole texels in world coordinates so that the shadows'
// edges do not crawl as the camera moves. Depth: +-600 m along the rays around that centre.
void GlSceneDrawer::DrawShadowMap(const CameraPose& pose, const SceneState& state) {
  const SkyConfig& sky = scene_.sky;
  shadow_on_ = sky.sun_elevation_deg > 1.0;
  if (!shadow_on_) return;
  const double el = sky.sun_elevation_deg * M_PI / 180.0, az = sky.sun_azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d to_sun(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
  const Eigen::Vector3d z = -to_sun;  // along the rays
  const Eigen::Vector3d x = Eigen::Vector3d::UnitZ().cross(z).normalized();  // el > 1 deg: defined
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Vector3d fwd = pose.R_WC.col(2);
  fwd.z() = 0.0;
  fwd = fwd.norm() > 1e-6 ? fwd.normalized() : Eigen::Vector3d::UnitX();
  const double extent = scene_.shadows.extent_m, half = 0.5 * extent, depth = 600.0;
  const double texel = extent / scene_.shadows.map_px;
  Eigen::Vector3d centre_W = pose.p_WC_W + 0.4 * extent * fwd;
  centre_W.z() = scene_.ground.ground_down_m;
  const double cx = texel * std::round(x.dot(centre_W) / texel);
  const double cy = texel * std::round(y.dot(centre_W) / texel);
  const double cz = z.dot(centre_W);
  // clip = (x . (p_WC + rel) - cx) / half, ... for a camera-centred point rel.
  Eigen::Matrix4d L = Eigen::Matrix4d::Identity();
  L.block<1, 3>(0, 0) = x.transpose() / half;
  L.block<1, 3>(1, 0) = y.transpose() / half;
  L.block<1, 3>(2, 0) = z.transpose() / depth;
  L(0, 3) = (x.dot(pose.p_WC_W) - cx) / half;
  L(1, 3) = (y.dot(pose.p_WC_W) - cy) / half;
  L(2, 3) = (z.dot(pose.p_WC_W) - cz) / depth;
  light_ = L.cast<float>();

  const int n = scene_.shadows.map_px;
  gl_->BindFramebuffer(GL_FRAMEBUFFER, shadow_fbo_);
  gl_->Viewport(0, 0, n, n);
  gl_->Disable(GL_SCISSOR_TEST);
  gl_->Enable(GL_DEPTH_TEST);
  gl_->DepthFunc(GL_LESS);
  gl_->DepthMask(GL_TRUE);
  gl_->ClearDepth(1.0);
  gl_->Clear(GL_DEPTH_BUFFER_BIT);
  gl_->Enable(GL_POLYGON_OFFSET_FILL);
  gl_->PolygonOffset(2.0f, 4.0f);
  const unsigned p = prog_.shadow;
  gl_->UseProgram(p);
  gl_->UniformMatrix4fv(gl_->GetUniformLocation(p, "u_vp"), 1, GL_FALSE, light_.data());
  const GLint l_scale = gl_->GetUniformLocation(p, "u_scale");
  const GLint l_offset = gl_->GetUniformLocation(p, "u_offset");
  gl_->BindVertexArray(vao_mesh_);
  // Every object: one out of view can shade the ground in view.
  for (const gl::MeshObject& o : objects_) DrawMeshObject(o, pose, l_scale, l_offset, -1);
  for (const SceneMarker& m : state.markers) DrawMeshObject(MarkerObject(m), pose, l_scale, l_offset, -1);
  gl_->Disable(GL_POLYGON_OFFSET_FILL);
  gl_->ActiveTexture(GL_TEXTURE2);
  gl_->BindTexture(GL_TEXTURE_2D, shadow_tex_);
  gl_->ActiveTexture(GL_TEXTURE0);
}

gl::MeshObject GlSceneDrawer::MarkerObject(const SceneMarker& m) const {
  gl::MeshObject o;
  const bool disc = m.shape == SceneMarker::Shape::kDisc;
  // The cylinder mesh stands on its base; the sphere mesh is centred.
  o.first_vertex = disc ? cyl_first_ : sph_first_;
  o.vertex_count = disc ? cyl_count_ : sph_count_;
  o.translation_W = disc ? m.centre_W_m + Eigen::Vector3d(0, 0, m.half_size_m.z()) : m.centre_W_m;
  o.scale = disc ? Eigen::Vector3d(m.half_size_m.x(), m.half_size_m.y(), 2 * m.half_size_m.z())
                 : m.half_size_m;
  o.rgb = gl::ToF(m.rgb);
  return o;
}

void GlSceneDrawer::DrawMeshObject(const gl::MeshObject& o, const CameraPose& pose, int l_scale,
                                   int l_offset, int l_rgb) const {
  const Eigen::Vector3f off = gl::ToF(o.translation_W - pose.p_WC_W);
  const Eigen::Vector3f sc = gl::ToF(o.scale);
  gl_->Uniform3f(l_scale, sc.x(), sc.y(), sc.z());
  gl_->Uniform3f(l_offset, off.x(), off.y(), off.z());
  if (l_rgb >= 0) gl_->Uniform3f(l_rgb, o.rgb.x(), o.rgb.y(), o.rgb.z());
  gl_->DrawArrays(GL_TRIANGLES, o.first_vertex, o.vertex_count);
}

void GlSceneDrawer::SetShadowUniforms(unsigned p) const {
  if (shadow_fbo_ == 0) return;
  auto loc = [this, p](const char* name) { return gl_->GetUniformLocation(p, name); };
  gl_->Uniform1i(loc("u_shadow"), 2);
  gl_->UniformMatrix4fv(loc("u_light"), 1, GL_FALSE, light_.data());
  gl_->Uniform1f(loc("u_shadow_on"), shadow_on_ ? 1.f : 0.f);
  // The flat field's colour is its lit colour: in shadow it keeps the sky light's share.
  const double sun_up = std::max(0.0, std::sin(scene_.sky.sun_elevation_deg * M_PI / 180.0));
  const double direct = sun_rgb_.cast<double>().mean() * sun_up, ambient = ambient_rgb_.cast<double>().mean();
  gl_->Uniform1f(loc("u_shadow_dark"), float(direct + ambient > 0.0 ? direct / (direct + ambient) : 0.0));
  gl_->Uniform1f(loc("u_grid_m"), float(scene_.ground.grid_spacing_m));
}

void GlSceneDrawer::CreateMultisampleFramebuffer() {
  GLint max_samples = 0;
  gl_->GetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (scene_.msaa_samples > max_samples)
    throw std::runtime_error("render: scene.msaa_samples " + std::to_string(scene_.msaa_samples) +
                             " is more than this OpenGL's GL_MAX_SAMPLES (" +
                             std::to_string(max_samples) + ")");
  gl_->GenFramebuffers(1, &ms_fbo_);
  gl_->BindFramebuffer(GL_FRAMEBUFFER, ms_fbo_);
  gl_->GenRenderbuffers(1, &ms_colour_rb_);
  gl_->BindRenderbuffer(GL_RENDERBUFFER, ms_colour_rb_);
  gl_->RenderbufferStorageMultisample(GL_RENDERBUFFER, scene_.msaa_samples, GL_RGBA8, K_.width_px,
                                      K_.height_px);
  gl_->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, ms_colour_rb_);
  gl_->GenRenderbuffers(1, &ms_depth_rb_);
  gl_->BindRenderbuffer(GL_RENDERBUFFER, ms_depth_rb_);
  gl_->RenderbufferStorageMultisample(GL_RENDERBUFFER, scene_.msaa_samples, GL_DEPTH_COMPONENT24,
                                      K_.width_px, K_.height_px);
  gl_->FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, ms_depth_rb_);
  const GLenum status = gl_->CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: multisample framebuffer incomplete (status " +
                             std::to_string(status) + ")");
}

void GlSceneDrawer::CreateTextures() {
  constexpr int kNoiseSize = 256, kHorizonSize = 256;
  const bool clouds = scene_.sky.cloud_cover > 0.0;
  if (scene_.ground.pattern == "terrain" || clouds) {
    const std::vector<std::uint8_t> noise = gl::NoiseTexture(scene_.ground.terrain.seed, kNoiseSize);
    if (clouds) cloud_threshold_ = gl::CloudThreshold(noise, kNoiseSize, scene_.sky.cloud_cover);
    gl_->GenTextures(1, &noise_tex_);
    gl_->ActiveTexture(GL_TEXTURE0);
    gl_->BindTexture(GL_TEXTURE_2D, noise_tex_);
    gl_->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kNoiseSize, kNoiseSize, 0, GL_RGBA,
                    GL_UNSIGNED_BYTE, noise.data());
    gl_->GenerateMipmap(GL_TEXTURE_2D);
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  }
  if (scene_.sky.model == "daylight") {
    const std::vector<Eigen::Vector3f> table = gl::HorizonTable(daylight_, kHorizonSize);
    std::vector<std::uint8_t> bytes(4 * kHorizonSize);
    for (int i = 0; i < kHorizonSize; ++i)
      for (int c = 0; c < 4; ++c)
        bytes[4 * i + c] = c == 3 ? 255 : static_cast<std::uint8_t>(std::lround(255.0f * table[i](c)));
    gl_->GenTextures(1, &horizon_tex_);
    gl_->ActiveTexture(GL_TEXTURE1);
    gl_->BindTexture(GL_TEXTURE_2D, horizon_tex_);
    gl_->TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kHorizonSize, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                    bytes.data());
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl_->TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl_->ActiveTexture(GL_TEXTURE0);
  }
}

void GlSceneDrawer::SetOutdoorUniforms(unsigned p) const {
  auto loc = [this, p](const char* name) { return gl_->GetUniformLocation(p, name); };
  gl_->Uniform3f(loc("u_sun_rgb"), sun_rgb_.x(), sun_rgb_.y(), sun_rgb_.z());
  gl_->Uniform3f(loc("u_amb_rgb"), ambient_rgb_.x(), ambient_rgb_.y(), ambient_rgb_.z());
  gl_->Uniform1f(loc("u_haze"), float(scene_.sky.haze_per_m));
  gl_->Uniform1i(loc("u_noise"), 0);
  gl_->Uniform1i(loc("u_horizon_lut"), 1);
  Eigen::Vector2d h = daylight_.sun_W.head<2>();
  h = h.norm() > 1e-9 ? h.normalized() : Eigen::Vector2d(1.0, 0.0);
  gl_->Uniform2f(loc("u_sun_h"), float(h.x()), float(h.y()));
}

std::string GlSceneDrawer::Description() const {
  auto str = [this](GLenum e) {
    const GLubyte* s = gl_->GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return str(GL_RENDERER) + " / OpenGL " + str(GL_VERSION);
}

void GlSceneDrawer::CheckGl(const char* where) const {
  const GLenum e = gl_->GetError();
  if (e != GL_NO_ERROR)
    throw std::runtime_error(std::string("render: OpenGL error ") + std::to_string(e) + " in " +
                             where);
}

void GlSceneDrawer::Draw(const SceneState& state, const CameraPose& pose, cv::Mat* image,
                         bool bgra) {
  const Eigen::Matrix3d R_CW = pose.R_WC.transpose();
  const double n = camera_.near_m, f = camera_.far_m;
  const Eigen::Matrix4d P = gl::ProjectionMatrix(K_, n, f);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();  // camera-centred NED -> camera frame
  V.topLeftCorner<3, 3>() = R_CW;
  const Eigen::Matrix4f VP = (P * V).cast<float>();
  const SkyConfig& sky = scene_.sky;
  const double el = sky.sun_elevation_deg * M_PI / 180.0, az = sky.sun_azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d sun_W(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              -std::sin(el));
  const Eigen::Vector3f horizon = gl::ToF(sky.horizon_rgb);
  auto loc = [this](unsigned prog, const char* name) { return gl_->GetUniformLocation(prog, name); };
  // The mesh and balloon programs take the outdoor lighting uniforms only when built with the
  // daylight sky or haze (the default scene's programs have none).
  const bool outdoor_light = sky.model == "daylight" || sky.haze_per_m > 0.0;
  if (shadow_fbo_ != 0) DrawShadowMap(pose, state);

  gl_->BindFramebuffer(GL_FRAMEBUFFER, ms_fbo_ != 0 ? ms_fbo_ : fbo_);
  gl_->Viewport(0, 0, K_.width_px, K_.height_px);
  if (noise_tex_ != 0) {
    gl_->ActiveTexture(GL_TEXTURE0);
    gl_->BindTexture(GL_TEXTURE_2D, noise_tex_);
  }
  if (horizon_tex_ != 0) {
    gl_->ActiveTexture(GL_TEXTURE1);
    gl_->BindTexture(GL_TEXTURE_2D, horizon_tex_);
    gl_->ActiveTexture(GL_TEXTURE0);
  }
  gl_->DepthMask(GL_TRUE);
  gl_->ClearDepth(1.0);
  // Colour needs no clear: sky and ground cover every pixel no object covers. Depth is needed
  // only where objects and the balloon can land: the union of their bounding spheres' images
  // (clearing all of it costs llvmpipe about 0.4 ms a frame at 1280x720). Objects whose sphere
  // is out of view are not drawn.
  gl::ObjectScreenBounds bounds(K_, pose, camera_.near_m);
  std::vector<char> object_visible(objects_.size(), 0);
  for (std::size_t i = 0; i < objects_.size(); ++i)
    object_visible[i] = bounds.Add(objects_[i].bound_centre_W, objects_[i].bound_radius_m);
  for (const SceneMarker& m : state.markers) bounds.Add(m.centre_W_m, m.half_size_m.norm());
  std::vector<SceneMarker> birds = BirdMarkers(scene_, state.t_s);
  // Only those whose sphere is in view: the rest are not drawn.
  birds.erase(std::remove_if(birds.begin(), birds.end(),
                             [&](const SceneMarker& m) { return !bounds.Add(m.centre_W_m, m.half_size_m.norm()); }),
              birds.end());
  TetherSpan tether;
  const bool has_tether = TetherOf(scene_, state, &tether);
  if (has_tether) {
    const double half = 0.5 * (tether.bottom_m - tether.top_m);
    bounds.Add(Eigen::Vector3d(tether.ne_m.x(), tether.ne_m.y(), tether.top_m + half), half + tether.radius_m);
  }
  PixelRect balloon_px;
  if (state.target_present && state.target_radius_m > 0.0) {
    balloon_px = SphereScreenBounds(K_, pose, state.p_WT_W, state.target_radius_m, camera_.near_m);
    bounds.Add(balloon_px);
  }
  const cv::Rect depth_rect = bounds.rect();

  // Sky and ground first, with no depth test (cheaper on llvmpipe than testing every pixel;
  // the few pixels objects cover are then shaded twice). The image rectangle is cut into bands
  // of the ray's down component d_z = r3 . (x̄, ȳ, 1), which is affine in the image:
  //   sky:    d_z <= -1/k (zenith colour), -1/k..0 (gradient), 0..eps (horizon colour);
  //   ground: eps..h/fog_start (fog band), >= h/fog_start (no fog: t <= fog_start).
  // Beyond eps = h/fog_end the ground is fully fogged, i.e. the horizon colour. The bands
  // share their cut points exactly, so they tile the image with no gap or overlap (the colour
  // buffer is never cleared).
  {
    const GroundConfig& g = scene_.ground;
    const double h = g.ground_down_m - pose.p_WC_W.z();
    constexpr double kSkyK = 1.1;  // the gradient reaches the zenith colour at d_z = -1/k
    const Eigen::Vector3d r3 = pose.R_WC.row(2).transpose();
    const double W = K_.width_px, H = K_.height_px;
    auto dz = [&](const Eigen::Vector2d& ndc) {
      const double u = 0.5 * (ndc.x() + 1.0) * W - 0.5, v = 0.5 * (ndc.y() + 1.0) * H - 0.5;
      return r3.dot(Eigen::Vector3d((u - K_.cx_px) / K_.focal_px, (v - K_.cy_px) / K_.focal_px, 1));
    };
    std::vector<double> cuts = {-1.0 / kSkyK, 0.0};
    if (h > 0.0) {
      cuts.push_back(h / sky.fog_end_m);
      cuts.push_back(h / sky.fog_start_m);
    }
    const std::vector<gl::BandPoint> boundary = gl::CutRectangle(dz, cuts);
    const double inf = std::numeric_limits<double>::infinity();
    gl_->Disable(GL_DEPTH_TEST);
    gl_->BindVertexArray(vao_empty_);
    const Eigen::Matrix3f R = pose.R_WC.cast<float>();
    auto common = [&](unsigned p, double scale_xy) {
      gl_->UseProgram(p);
      gl_->UniformMatrix3fv(loc(p, "u_R_WC"), 1, GL_FALSE, R.data());
      gl_->Uniform4f(loc(p, "u_intr"), float(K_.focal_px), float(K_.cx_px), float(K_.cy_px), 0.f);
      gl_->Uniform2f(loc(p, "u_size"), float(W), float(H));
      gl_->Uniform2f(loc(p, "u_scale_xy"), float(scale_xy), float(scale_xy));
    };
    auto fan = [&](unsigned p, double lo, double hi) {
      const std::vector<Eigen::Vector2d> poly = gl::Band(boundary, lo, hi);
      if (poly.size() < 3) return;
      float corners[16] = {0};
      for (std::size_t i = 0; i < poly.size(); ++i) {
        corners[2 * i] = float(poly[i].x());
        corners[2 * i + 1] = float(poly[i].y());
      }
      gl_->Uniform2fv(loc(p, "u_poly"), 8, corners);
      gl_->DrawArrays(GL_TRIANGLE_FAN, 0, static_cast<GLsizei>(poly.size()));
    };
    auto bgr3 = [&](unsigned p, const char* name, const Eigen::Vector3d& rgb) {
      gl_->Uniform3f(loc(p, name), float(rgb.z()), float(rgb.y()), float(rgb.x()));
    };
    const bool daylight = sky.model == "daylight";
    {
      const unsigned p = prog_.sky;
      common(p, 1.0);
      if (daylight) {
        const gl::DaylightSky& d = daylight_;
        const char* names[5] = {"u_pA", "u_pB", "u_pC", "u_pD", "u_pE"};
        for (int k = 0; k < 5; ++k)
          gl_->Uniform3f(loc(p, names[k]), float(d.perez[0][k]), float(d.perez[1][k]),
                         float(d.perez[2][k]));
        gl_->Uniform3f(loc(p, "u_pscale"), float(d.scale(0)), float(d.scale(1)), float(d.scale(2)));
        gl_->Uniform3f(loc(p, "u_sun"), float(d.sun_W.x()), float(d.sun_W.y()), float(d.sun_W.z()));
        // The sun's disc: solid to 0.25 deg from its centre (the true radius is 0.267 deg), a
        // soft rim out to 0.32 deg.
        gl_->Uniform3f(loc(p, "u_disc"), float(std::cos(0.32 * M_PI / 180.0)),
                       float(std::cos(0.25 * M_PI / 180.0)), 0.f);
        const Eigen::Vector3d disc = d.sun_rgb / d.sun_rgb.maxCoeff();
        gl_->Uniform3f(loc(p, "u_disc_rgb"), float(disc.x()), float(disc.y()), float(disc.z()));
        gl_->Uniform4f(loc(p, "u_cam"), float(pose.p_WC_W.x()), float(pose.p_WC_W.y()), 0.f, 0.f);
        // Cloud layer 1500 m above the ground; noise tiles of 3.1 km and 0.7 km.
        gl_->Uniform4f(loc(p, "u_cloud"), float(1500.0 + h), float(1.0 / 3100.0),
                       float(1.0 / 700.0), float(cloud_threshold_));
        SetOutdoorUniforms(p);
      }
      bgr3(p, "u_horizon", sky.horizon_rgb);
      bgr3(p, "u_delta", sky.zenith_rgb - sky.horizon_rgb);
      gl_->Uniform1f(loc(p, "u_k"), float(kSkyK));
      const double sky_end = h > 0.0 ? cuts[2] : inf;
      fan(p, -inf, cuts[0]);
      fan(p, cuts[0], cuts[1]);
      fan(p, cuts[1], sky_end);
    }
    if (h > 0.0) {
      const double inv_grid = 1.0 / g.grid_spacing_m;
      const double line_w = g.line_width_m * inv_grid;
      // Camera offsets reduced modulo the pattern periods in double, so the float maths in the
      // shader stays precise far from the origin.
      const double stripes_per_grid = g.grid_spacing_m / (2.0 * g.stripe_width_m);
      const double ne_n = pose.p_WC_W.x() * inv_grid, ne_e = pose.p_WC_W.y() * inv_grid;
      const double ns = pose.p_WC_W.x() / (2.0 * g.stripe_width_m);
      const double span = sky.fog_end_m - sky.fog_start_m;
      const bool terrain = g.pattern == "terrain";
      for (const unsigned p : {prog_.ground_fog, prog_.ground}) {
        common(p, terrain ? 1.0 : inv_grid);
        if (terrain || daylight || sky.haze_per_m > 0.0) SetOutdoorUniforms(p);
        SetShadowUniforms(p);
        if (terrain) {
          const TerrainConfig& tc = g.terrain;
          // Noise tiles of 97, 13.3 and 1.9 m; relief amplitudes 0.35 m and 0.04 m (at bump 1)
          // over the 8-cell octave of the medium and fine tiles.
          const double tiles[3] = {97.0, 13.3, 1.9};
          gl_->Uniform4f(loc(p, "u_cam"), float(pose.p_WC_W.x()), float(pose.p_WC_W.y()), float(h), 0.f);
          gl_->Uniform3f(loc(p, "u_tile"), float(1.0 / tiles[0]), float(1.0 / tiles[1]),
                         float(1.0 / tiles[2]));
          gl_->Uniform2f(loc(p, "u_bump"), float(tc.bump * 8.0 * 0.35 / (tiles[1] / 8.0)),
                         float(tc.bump * 8.0 * 0.04 / (tiles[2] / 8.0)));
          const double phase = 0.001 * (tc.seed % 6283);  // the path's shape follows the seed
          gl_->Uniform3f(loc(p, "u_path"), float(0.5 * tc.path_width_m), float(-14.0), float(phase));
          const Eigen::Vector3f sun = gl::ToF(sun_W);
          gl_->Uniform3f(loc(p, "u_sun"), sun.x(), sun.y(), sun.z());
          auto rgb3 = [&](const char* name, const Eigen::Vector3d& c) {
            gl_->Uniform3f(loc(p, name), float(c.x()), float(c.y()), float(c.z()));
          };
          rgb3("u_grass", g.grass_rgb);
          rgb3("u_grass_alt", g.grass_alt_rgb);
          rgb3("u_soil", tc.soil_rgb);
          rgb3("u_gravel", tc.gravel_rgb);
          rgb3("u_path_rgb", tc.path_rgb);
          rgb3("u_horizon", sky.horizon_rgb);
          gl_->Uniform2f(loc(p, "u_fog"), float(1.0 / (sky.fog_end_m - sky.fog_start_m)),
                         float(sky.fog_start_m / (sky.fog_end_m - sky.fog_start_m)));
          if (p == prog_.ground_fog)
            fan(p, cuts[2], cuts[3]);
          else
            fan(p, cuts[3], inf);
          continue;
        }
        if (daylight || sky.haze_per_m > 0.0) gl_->Uniform1f(loc(p, "u_grid_m"), float(g.grid_spacing_m));
        gl_->Uniform4f(loc(p, "u_g"), float(h), float(inv_grid / (K_.focal_px * h)),
                       float(0.5 * line_w), float(line_w));
        gl_->Uniform3f(loc(p, "u_ne"), float(ne_n - std::floor(ne_n)),
                       float(ne_e - std::floor(ne_e)), float(ns - std::floor(ns)));
        gl_->Uniform1f(loc(p, "u_stripe"), float(stripes_per_grid));
        gl_->Uniform2f(loc(p, "u_fog"), float(1.0 / span), float(sky.fog_start_m / span));
        bgr3(p, "u_grass", g.grass_rgb);
        bgr3(p, "u_dstripe", g.grass_alt_rgb - g.grass_rgb);
        bgr3(p, "u_dline", g.line_rgb - g.grass_rgb);
        bgr3(p, "u_horizon", sky.horizon_rgb);
        if (p == prog_.ground_fog)
          fan(p, cuts[2], cuts[3]);
        else
          fan(p, cuts[3], inf);
      }
    }
  }

  // Distractors and balloon, depth-tested against each other, inside depth_rect.
  if (depth_rect.area() > 0) {
    const bool scissor = depth_rect.area() < K_.width_px * K_.height_px;
    if (scissor) {
      gl_->Enable(GL_SCISSOR_TEST);
      gl_->Scissor(depth_rect.x, depth_rect.y, depth_rect.width, depth_rect.height);
    }
    gl_->Clear(GL_DEPTH_BUFFER_BIT);
    gl_->Enable(GL_DEPTH_TEST);
    gl_->DepthFunc(GL_LESS);
    if (!objects_.empty() || !state.markers.empty() || has_tether || !birds.empty()) {
      gl_->UseProgram(prog_.mesh);
      gl_->UniformMatrix4fv(loc(prog_.mesh, "u_vp"), 1, GL_FALSE, VP.data());
      const Eigen::Vector3f sun = gl::ToF(sun_W);
      gl_->Uniform3f(loc(prog_.mesh, "u_sun"), sun.x(), sun.y(), sun.z());
      gl_->Uniform1f(loc(prog_.mesh, "u_ambient"), static_cast<float>(sky.ambient));
      gl_->Uniform2f(loc(prog_.mesh, "u_fog"), float(sky.fog_start_m), float(sky.fog_end_m));
      gl_->Uniform3f(loc(prog_.mesh, "u_horizon"), horizon.x(), horizon.y(), horizon.z());
      if (outdoor_light) SetOutdoorUniforms(prog_.mesh);
      SetShadowUniforms(prog_.mesh);
      const GLint l_scale = loc(prog_.mesh, "u_scale"), l_offset = loc(prog_.mesh, "u_offset"),
                  l_rgb = loc(prog_.mesh, "u_rgb");
      gl_->BindVertexArray(vao_mesh_);
      for (std::size_t i = 0; i < objects_.size(); ++i)
        if (object_visible[i]) DrawMeshObject(objects_[i], pose, l_scale, l_offset, l_rgb);
      for (const SceneMarker& m : state.markers)
        DrawMeshObject(MarkerObject(m), pose, l_scale, l_offset, l_rgb);
      for (const SceneMarker& m : birds) DrawMeshObject(MarkerObject(m), pose, l_scale, l_offset, l_rgb);
      if (has_tether) {
        // The unit cylinder standing on the ground under the balloon, up to its lowest point.
        gl::MeshObject o;
        o.first_vertex = cyl_first_;
        o.vertex_count = cyl_count_;
        o.translation_W = Eigen::Vector3d(tether.ne_m.x(), tether.ne_m.y(), tether.bottom_m);
        o.scale = Eigen::Vector3d(tether.radius_m, tether.radius_m, tether.bottom_m - tether.top_m);
        o.rgb = gl::ToF(scene_.balloon.tether.rgb);
        DrawMeshObject(o, pose, l_scale, l_offset, l_rgb);
      }
    }

    // Balloon: ray-cast inside balloon_px (the whole image if it reaches the camera plane);
    // nothing to draw with the camera inside it.
    if (!balloon_px.empty()) {
      const Eigen::Vector3d c = R_CW * (state.p_WT_W - pose.p_WC_W);
      const double r = state.target_radius_m;
      if (c.norm() > r) {
        const double W = K_.width_px, H = K_.height_px;
        const double x0 = 2.0 * balloon_px.u0 / W - 1.0, y0 = 2.0 * balloon_px.v0 / H - 1.0;
        const double x1 = 2.0 * balloon_px.u1 / W - 1.0, y1 = 2.0 * balloon_px.v1 / H - 1.0;
        const unsigned p = prog_.balloon;
        gl_->UseProgram(p);
        gl_->Uniform4f(loc(p, "u_rect"), float(x0), float(y0), float(x1), float(y1));
        gl_->Uniform3f(loc(p, "u_intr"), float(K_.focal_px), float(K_.cx_px), float(K_.cy_px));
        gl_->Uniform3f(loc(p, "u_centre"), float(c.x()), float(c.y()), float(c.z()));
        gl_->Uniform1f(loc(p, "u_radius"), float(r));
        gl_->Uniform3f(loc(p, "u_depth"), float(n), float(P(2, 2)), float(P(2, 3)));
        const Eigen::Vector3f sun_C = gl::ToF(R_CW * sun_W);
        gl_->Uniform3f(loc(p, "u_sun"), sun_C.x(), sun_C.y(), sun_C.z());
        const Eigen::Vector3f rgb = gl::ToF(scene_.balloon.rgb);
        gl_->Uniform3f(loc(p, "u_rgb"), rgb.x(), rgb.y(), rgb.z());
        gl_->Uniform1f(loc(p, "u_ambient"), float(sky.ambient));
        gl_->Uniform1f(loc(p, "u_specular"), float(scene_.balloon.specular));
        gl_->Uniform2f(loc(p, "u_fog"), float(sky.fog_start_m), float(sky.fog_end_m));
        gl_->Uniform3f(loc(p, "u_horizon"), horizon.x(), horizon.y(), horizon.z());
        if (outdoor_light) {
          SetOutdoorUniforms(p);
          const Eigen::Matrix3f R_WC = pose.R_WC.cast<float>();
          gl_->UniformMatrix3fv(loc(p, "u_R_WC"), 1, GL_FALSE, R_WC.data());
        }
        gl_->BindVertexArray(vao_empty_);
        gl_->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      }
    }
    if (scissor) gl_->Disable(GL_SCISSOR_TEST);
  }

  // With MSAA, resolve the samples into the single-sample framebuffer first.
  if (ms_fbo_ != 0) {
    gl_->BindFramebuffer(GL_READ_FRAMEBUFFER, ms_fbo_);
    gl_->BindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_);
    gl_->BlitFramebuffer(0, 0, K_.width_px, K_.height_px, 0, 0, K_.width_px, K_.height_px,
                         GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl_->BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  }
  // Read back: the shaders wrote BGRA bytes; rows come top first (see ProjectionMatrix).
  cv::Mat* target = bgra ? image : &bgra_;
  if (!target->isContinuous()) target->release();  // a view into a bigger image
  target->create(K_.height_px, K_.width_px, CV_8UC4);
  gl_->PixelStorei(GL_PACK_ALIGNMENT, 4);
  gl_->ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_->ReadPixels(0, 0, K_.width_px, K_.height_px, GL_RGBA, GL_UNSIGNED_BYTE, target->data);
  if (!bgra) cv::cvtColor(bgra_, *image, cv::COLOR_BGRA2BGR);
  CheckGl("draw");
}

}  // namespace isim::render
