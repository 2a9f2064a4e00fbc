#include "gl_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace isim::render {

namespace gl {

void LoadApi(ProcLoader loader, const std::string& backend, Api* api) {
#define ISIM_GL_LOAD(ret, name, params)                                                       \
  api->name = reinterpret_cast<ret(APIENTRY*) params>(loader("gl" #name));                     \
  if (api->name == nullptr)                                                                   \
    throw std::runtime_error(backend + ": OpenGL entry point gl" #name " not found");
  ISIM_GL_FUNCTIONS(ISIM_GL_LOAD)
#undef ISIM_GL_LOAD
}

}  // namespace gl

namespace {

// ---- Shaders (GLSL 3.30 core). gl_FragCoord.xy - 0.5 is the pixel (u, v) of camera.hpp: the
// projection maps image row v to framebuffer row v, so glReadPixels returns rows top first.

// Sky and ground in one full-screen pass, drawn last at depth 1 so only uncovered pixels run it.
// The ground is ray-cast: camera ray → plane hit → procedural field texture, box-filtered
// with fwidth() so distant lines fade to their mean instead of aliasing.
constexpr const char* kBackgroundVs = R"(#version 330 core
void main() {
  vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

constexpr const char* kBackgroundFs = R"(#version 330 core
uniform mat3 u_R_WC;      // camera -> NED
uniform vec3 u_intr;      // f, cx, cy (pixels)
uniform float u_height;   // camera height above the ground, m
uniform vec2 u_ne_grid;   // camera north/east modulo the grid spacing, m
uniform vec2 u_ne_stripe; // camera north/east modulo two stripe widths, m
uniform vec3 u_grid;      // grid spacing, line width, stripe width (m)
uniform vec3 u_grass;
uniform vec3 u_grass_alt;
uniform vec3 u_line;
uniform vec3 u_zenith;
uniform vec3 u_horizon;
uniform vec2 u_fog;       // start, end (m)
layout(location = 0) out vec4 o_colour;

float Lines(float x, float spacing, float width) {
  float fw = max(fwidth(x), 1e-5);
  float dist = abs(fract(x / spacing + 0.5) - 0.5) * spacing;
  float cov = clamp((0.5 * width - dist) / fw + 0.5, 0.0, 1.0);
  return mix(cov, width / spacing, smoothstep(0.25 * spacing, spacing, fw));
}

// Integral of the square wave that is 1 on the second half of each period 2w.
float SquareIntegral(float x, float w) {
  float p = 2.0 * w;
  return floor(x / p) * w + max(fract(x / p) - 0.5, 0.0) * p;
}

float Stripes(float x, float w) {
  float h = 0.5 * max(fwidth(x), 1e-4);
  return (SquareIntegral(x + h, w) - SquareIntegral(x - h, w)) / (2.0 * h);
}

void main() {
  vec2 uv = gl_FragCoord.xy - 0.5;
  vec3 dW = u_R_WC * vec3((uv.x - u_intr.y) / u_intr.x, (uv.y - u_intr.z) / u_intr.x, 1.0);
  float len = length(dW);
  float elev = -dW.z / len;
  vec3 sky = mix(u_horizon, u_zenith, sqrt(clamp(elev, 0.0, 1.0)));
  // Ground terms are computed everywhere (derivatives need uniform control flow).
  float t = u_height / max(dW.z, 1e-6);
  vec2 g_grid = u_ne_grid + t * dW.xy;
  vec2 g_stripe = u_ne_stripe + t * dW.xy;
  float lines = max(Lines(g_grid.x, u_grid.x, u_grid.y), Lines(g_grid.y, u_grid.x, u_grid.y));
  vec3 grass = mix(u_grass, u_grass_alt, Stripes(g_stripe.x, u_grid.z));
  grass *= 0.94 + 0.12 * Stripes(g_stripe.y, 4.0 * u_grid.z);
  vec3 ground = mix(grass, u_line, lines);
  ground = mix(ground, u_horizon, smoothstep(u_fog.x, u_fog.y, t * len));
  o_colour = vec4((dW.z > 0.0 && u_height > 0.0) ? ground : sky, 1.0);
}
)";

// Distractor meshes: Lambert + ambient, fog with distance.
constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_vp;       // camera-centred NED -> clip
uniform vec3 u_scale;    // object scale per axis
uniform vec3 u_offset;   // object origin minus camera position, NED, m
out vec3 v_normal;
out vec3 v_rel;
void main() {
  v_rel = u_scale * a_pos + u_offset;
  v_normal = a_normal / u_scale;
  gl_Position = u_vp * vec4(v_rel, 1.0);
}
)";

constexpr const char* kMeshFs = R"(#version 330 core
uniform vec3 u_rgb;
uniform vec3 u_sun;      // towards the sun, NED, unit
uniform float u_ambient;
uniform vec2 u_fog;
uniform vec3 u_horizon;
in vec3 v_normal;
in vec3 v_rel;
layout(location = 0) out vec4 o_colour;
void main() {
  vec3 n = normalize(v_normal);
  float diffuse = max(dot(n, u_sun), 0.0);
  vec3 c = u_rgb * (u_ambient + (1.0 - u_ambient) * diffuse);
  o_colour = vec4(mix(c, u_horizon, smoothstep(u_fog.x, u_fog.y, length(v_rel))), 1.0);
}
)";

// The balloon: a screen rectangle around its image, ray-cast against the exact sphere, so the
// silhouette is the analytic ellipse (a pixel is balloon iff its centre ray hits the sphere).
constexpr const char* kBalloonVs = R"(#version 330 core
uniform vec4 u_rect;     // x0, y0, x1, y1 in NDC
void main() {
  float x = (gl_VertexID == 1 || gl_VertexID == 3) ? u_rect.z : u_rect.x;
  float y = (gl_VertexID >= 2) ? u_rect.w : u_rect.y;
  gl_Position = vec4(x, y, 0.0, 1.0);
}
)";

constexpr const char* kBalloonFs = R"(#version 330 core
uniform vec3 u_intr;     // f, cx, cy
uniform vec3 u_centre;   // sphere centre, camera frame, m
uniform float u_radius;  // m
uniform vec3 u_depth;    // near, A, B: ndc z = A + B / z
uniform vec3 u_sun;      // towards the sun, camera frame, unit
uniform vec3 u_rgb;
uniform float u_ambient;
uniform float u_specular;
uniform vec2 u_fog;
uniform vec3 u_horizon;
layout(location = 0) out vec4 o_colour;
void main() {
  vec2 uv = gl_FragCoord.xy - 0.5;
  vec3 d = vec3((uv.x - u_intr.y) / u_intr.x, (uv.y - u_intr.z) / u_intr.x, 1.0);
  float dd = dot(d, d);
  vec3 cr = cross(u_centre, d);
  float h2 = dot(cr, cr) / dd;              // squared distance of the centre from the ray
  float r2 = u_radius * u_radius;
  if (h2 > r2) discard;
  float t = dot(u_centre, d) / dd - sqrt((r2 - h2) / dd);
  if (t < u_depth.x) discard;
  vec3 p = t * d;                           // hit point; its z is t since d.z = 1
  vec3 n = (p - u_centre) / u_radius;
  float diffuse = max(dot(n, u_sun), 0.0);
  vec3 view = -normalize(p);
  float spec = pow(max(dot(reflect(-u_sun, n), view), 0.0), 24.0);
  vec3 c = u_rgb * (u_ambient + (1.0 - u_ambient) * diffuse) + vec3(u_specular * spec);
  c = mix(min(c, vec3(1.0)), u_horizon, smoothstep(u_fog.x, u_fog.y, length(p)));
  o_colour = vec4(c, 1.0);
  gl_FragDepth = 0.5 * (u_depth.y + u_depth.z / t) + 0.5;
}
)";

// ---- Meshes: position + normal, non-indexed triangles. Up is -z (NED).
using Vertex = std::array<float, 6>;

void AddTri(std::vector<Vertex>* v, const Eigen::Vector3f& a, const Eigen::Vector3f& na,
            const Eigen::Vector3f& b, const Eigen::Vector3f& nb, const Eigen::Vector3f& c,
            const Eigen::Vector3f& nc) {
  v->push_back({a.x(), a.y(), a.z(), na.x(), na.y(), na.z()});
  v->push_back({b.x(), b.y(), b.z(), nb.x(), nb.y(), nb.z()});
  v->push_back({c.x(), c.y(), c.z(), nc.x(), nc.y(), nc.z()});
}

// Unit cylinder: radius 1, from z = 0 up to z = -1, with a top cap.
void Cylinder(std::vector<Vertex>* v, int n) {
  const Eigen::Vector3f up(0, 0, -1);
  for (int i = 0; i < n; ++i) {
    const float a0 = 2.0f * float(M_PI) * i / n, a1 = 2.0f * float(M_PI) * (i + 1) / n;
    const Eigen::Vector3f n0(std::cos(a0), std::sin(a0), 0), n1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f b0 = n0, b1 = n1, t0 = n0 + up, t1 = n1 + up;
    AddTri(v, b0, n0, b1, n1, t1, n1);
    AddTri(v, b0, n0, t1, n1, t0, n0);
    AddTri(v, up, up, t0, up, t1, up);
  }
}

// Unit cone: base radius 1 at z = 0, apex at z = -1.
void Cone(std::vector<Vertex>* v, int n) {
  const Eigen::Vector3f apex(0, 0, -1);
  for (int i = 0; i < n; ++i) {
    const float a0 = 2.0f * float(M_PI) * i / n, a1 = 2.0f * float(M_PI) * (i + 1) / n;
    const float am = 0.5f * (a0 + a1);
    const Eigen::Vector3f b0(std::cos(a0), std::sin(a0), 0), b1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3f n0 = Eigen::Vector3f(b0.x(), b0.y(), -1).normalized();
    const Eigen::Vector3f n1 = Eigen::Vector3f(b1.x(), b1.y(), -1).normalized();
    const Eigen::Vector3f nm = Eigen::Vector3f(std::cos(am), std::sin(am), -1).normalized();
    AddTri(v, b0, n0, b1, n1, apex, nm);
    const Eigen::Vector3f down(0, 0, 1), centre(0, 0, 0);
    AddTri(v, centre, down, b1, down, b0, down);
  }
}

// Unit sphere centred at the origin.
void Sphere(std::vector<Vertex>* v, int n_lon, int n_lat) {
  auto at = [](float lon, float lat) {
    return Eigen::Vector3f(std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon),
                           std::sin(lat));
  };
  for (int i = 0; i < n_lon; ++i) {
    for (int j = 0; j < n_lat; ++j) {
      const float lo0 = 2.0f * float(M_PI) * i / n_lon, lo1 = 2.0f * float(M_PI) * (i + 1) / n_lon;
      const float la0 = float(M_PI) * (j / float(n_lat) - 0.5f);
      const float la1 = float(M_PI) * ((j + 1) / float(n_lat) - 0.5f);
      const Eigen::Vector3f a = at(lo0, la0), b = at(lo1, la0), c = at(lo1, la1), d = at(lo0, la1);
      AddTri(v, a, a, b, b, c, c);
      AddTri(v, a, a, c, c, d, d);
    }
  }
}

Eigen::Vector3f ToF(const Eigen::Vector3d& v) { return v.cast<float>(); }

// Clip-space matrix for camera-frame points (x right, y down, z forward): pixel centres as in
// camera.hpp, window row = image row.
Eigen::Matrix4d ProjectionMatrix(const Intrinsics& K, double n, double f) {
  const double W = K.width_px, H = K.height_px;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = 2.0 * K.focal_px / W;
  P(0, 2) = 2.0 * (K.cx_px + 0.5) / W - 1.0;
  P(1, 1) = 2.0 * K.focal_px / H;
  P(1, 2) = 2.0 * (K.cy_px + 0.5) / H - 1.0;
  P(2, 2) = (f + n) / (f - n);
  P(2, 3) = -2.0 * f * n / (f - n);
  P(3, 2) = 1.0;
  return P;
}

}  // namespace

GlSceneDrawer::GlSceneDrawer(const gl::Api* api, const CameraConfig& camera,
                             const SceneConfig& scene)
    : gl_(api), camera_(camera), K_(IntrinsicsOf(camera)), scene_(scene) {
  ValidateSceneConfig(scene_);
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

  prog_background_ = BuildProgram(kBackgroundVs, kBackgroundFs, "background");
  prog_mesh_ = BuildProgram(kMeshVs, kMeshFs, "mesh");
  prog_balloon_ = BuildProgram(kBalloonVs, kBalloonFs, "balloon");

  // Static meshes, one object per distractor part.
  std::vector<Vertex> cyl, cone, sph;
  Cylinder(&cyl, 20);
  Cone(&cone, 20);
  Sphere(&sph, 24, 12);
  std::vector<Vertex> all;
  const int cyl_first = 0;
  all.insert(all.end(), cyl.begin(), cyl.end());
  const int cone_first = static_cast<int>(all.size());
  all.insert(all.end(), cone.begin(), cone.end());
  const int sph_first = static_cast<int>(all.size());
  all.insert(all.end(), sph.begin(), sph.end());
  for (const DistractorConfig& d : scene_.distractors) {
    Object o;
    if (d.kind == "pole" || d.kind == "tree") {
      o.first_vertex = cyl_first;
      o.vertex_count = static_cast<int>(cyl.size());
      o.translation_W = d.base_W_m;
      o.scale = {d.radius_m, d.radius_m, d.height_m};
      o.rgb = ToF(d.kind == "tree" ? d.trunk_rgb : d.rgb);
      objects_.push_back(o);
    }
    if (d.kind == "tree") {
      o.first_vertex = cone_first;
      o.vertex_count = static_cast<int>(cone.size());
      o.translation_W = d.base_W_m - Eigen::Vector3d(0, 0, 0.3 * d.height_m);
      o.scale = {d.canopy_radius_m, d.canopy_radius_m, 0.7 * d.height_m};
      o.rgb = ToF(d.rgb);
      objects_.push_back(o);
    }
    if (d.kind == "sphere") {
      o.first_vertex = sph_first;
      o.vertex_count = static_cast<int>(sph.size());
      o.translation_W = d.base_W_m - Eigen::Vector3d(0, 0, d.height_m - d.radius_m);
      o.scale = Eigen::Vector3d::Constant(d.radius_m);
      o.rgb = ToF(d.rgb);
      objects_.push_back(o);
    }
  }
  gl_->GenVertexArrays(1, &vao_mesh_);
  gl_->BindVertexArray(vao_mesh_);
  gl_->GenBuffers(1, &vbo_mesh_);
  gl_->BindBuffer(GL_ARRAY_BUFFER, vbo_mesh_);
  gl_->BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(all.size() * sizeof(Vertex)),
                  all.data(), GL_STATIC_DRAW);
  gl_->VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  gl_->EnableVertexAttribArray(0);
  gl_->VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                           reinterpret_cast<const void*>(3 * sizeof(float)));
  gl_->EnableVertexAttribArray(1);
  gl_->GenVertexArrays(1, &vao_empty_);
  gl_->BindVertexArray(0);
  CheckGl("setup");
}

GlSceneDrawer::~GlSceneDrawer() {
  gl_->DeleteProgram(prog_background_);
  gl_->DeleteProgram(prog_mesh_);
  gl_->DeleteProgram(prog_balloon_);
  gl_->DeleteBuffers(1, &vbo_mesh_);
  gl_->DeleteVertexArrays(1, &vao_mesh_);
  gl_->DeleteVertexArrays(1, &vao_empty_);
  gl_->DeleteRenderbuffers(1, &colour_rb_);
  gl_->DeleteRenderbuffers(1, &depth_rb_);
  gl_->DeleteFramebuffers(1, &fbo_);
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

unsigned GlSceneDrawer::BuildProgram(const char* vs, const char* fs, const char* name) {
  auto compile = [&](GLenum type, const char* src) {
    const GLuint s = gl_->CreateShader(type);
    gl_->ShaderSource(s, 1, &src, nullptr);
    gl_->CompileShader(s);
    GLint ok = 0;
    gl_->GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096] = {0};
      gl_->GetShaderInfoLog(s, sizeof(log), nullptr, log);
      gl_->DeleteShader(s);
      throw std::runtime_error(std::string("render: ") + name + " shader: " + log);
    }
    return s;
  };
  const GLuint v = compile(GL_VERTEX_SHADER, vs);
  const GLuint f = compile(GL_FRAGMENT_SHADER, fs);
  const GLuint p = gl_->CreateProgram();
  gl_->AttachShader(p, v);
  gl_->AttachShader(p, f);
  gl_->LinkProgram(p);
  gl_->DeleteShader(v);
  gl_->DeleteShader(f);
  GLint ok = 0;
  gl_->GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    gl_->GetProgramInfoLog(p, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("render: ") + name + " program: " + log);
  }
  return p;
}

void GlSceneDrawer::Draw(const SceneState& state, const CameraPose& pose, cv::Mat* bgr) {
  const Eigen::Matrix3d R_CW = pose.R_WC.transpose();
  const double n = camera_.near_m, f = camera_.far_m;
  const Eigen::Matrix4d P = ProjectionMatrix(K_, n, f);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();  // camera-centred NED -> camera frame
  V.topLeftCorner<3, 3>() = R_CW;
  const Eigen::Matrix4f VP = (P * V).cast<float>();
  const SkyConfig& sky = scene_.sky;
  const double el = sky.sun_elevation_deg * M_PI / 180.0, az = sky.sun_azimuth_deg * M_PI / 180.0;
  const Eigen::Vector3d sun_W(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              -std::sin(el));
  const Eigen::Vector3f horizon = ToF(sky.horizon_rgb);
  auto loc = [this](unsigned prog, const char* name) { return gl_->GetUniformLocation(prog, name); };

  gl_->BindFramebuffer(GL_FRAMEBUFFER, fbo_);
  gl_->Viewport(0, 0, K_.width_px, K_.height_px);
  gl_->Enable(GL_DEPTH_TEST);
  gl_->DepthMask(GL_TRUE);
  gl_->DepthFunc(GL_LESS);
  gl_->ClearDepth(1.0);
  gl_->ClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  gl_->Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  // Distractors.
  if (!objects_.empty()) {
    gl_->UseProgram(prog_mesh_);
    gl_->UniformMatrix4fv(loc(prog_mesh_, "u_vp"), 1, GL_FALSE, VP.data());
    const Eigen::Vector3f sun = ToF(sun_W);
    gl_->Uniform3f(loc(prog_mesh_, "u_sun"), sun.x(), sun.y(), sun.z());
    gl_->Uniform1f(loc(prog_mesh_, "u_ambient"), static_cast<float>(sky.ambient));
    gl_->Uniform2f(loc(prog_mesh_, "u_fog"), float(sky.fog_start_m), float(sky.fog_end_m));
    gl_->Uniform3f(loc(prog_mesh_, "u_horizon"), horizon.x(), horizon.y(), horizon.z());
    const GLint l_scale = loc(prog_mesh_, "u_scale"), l_offset = loc(prog_mesh_, "u_offset"),
                l_rgb = loc(prog_mesh_, "u_rgb");
    gl_->BindVertexArray(vao_mesh_);
    for (const Object& o : objects_) {
      const Eigen::Vector3f off = ToF(o.translation_W - pose.p_WC_W);
      const Eigen::Vector3f sc = ToF(o.scale);
      gl_->Uniform3f(l_scale, sc.x(), sc.y(), sc.z());
      gl_->Uniform3f(l_offset, off.x(), off.y(), off.z());
      gl_->Uniform3f(l_rgb, o.rgb.x(), o.rgb.y(), o.rgb.z());
      gl_->DrawArrays(GL_TRIANGLES, o.first_vertex, o.vertex_count);
    }
  }

  // Balloon: ray-cast inside a rectangle around its image (whole screen if it crosses the
  // camera plane).
  if (state.target_present && state.target_radius_m > 0.0) {
    const Eigen::Vector3d c = R_CW * (state.p_WT_W - pose.p_WC_W);
    const double r = state.target_radius_m;
    if (c.z() > -r && c.norm() > r) {
      double x0 = -1, y0 = -1, x1 = 1, y1 = 1;
      const SphereImage img = ProjectSphere(K_, pose, state.p_WT_W, r);
      if (img.valid) {
        const double W = K_.width_px, H = K_.height_px;
        x0 = std::max(-1.0, 2.0 * (img.bbox_px(0) - 1.5) / W - 1.0);
        y0 = std::max(-1.0, 2.0 * (img.bbox_px(1) - 1.5) / H - 1.0);
        x1 = std::min(1.0, 2.0 * (img.bbox_px(2) + 2.5) / W - 1.0);
        y1 = std::min(1.0, 2.0 * (img.bbox_px(3) + 2.5) / H - 1.0);
      }
      if (x1 > x0 && y1 > y0) {
        const unsigned p = prog_balloon_;
        gl_->UseProgram(p);
        gl_->Uniform4f(loc(p, "u_rect"), float(x0), float(y0), float(x1), float(y1));
        gl_->Uniform3f(loc(p, "u_intr"), float(K_.focal_px), float(K_.cx_px), float(K_.cy_px));
        gl_->Uniform3f(loc(p, "u_centre"), float(c.x()), float(c.y()), float(c.z()));
        gl_->Uniform1f(loc(p, "u_radius"), float(r));
        gl_->Uniform3f(loc(p, "u_depth"), float(n), float(P(2, 2)), float(P(2, 3)));
        const Eigen::Vector3f sun_C = ToF(R_CW * sun_W);
        gl_->Uniform3f(loc(p, "u_sun"), sun_C.x(), sun_C.y(), sun_C.z());
        const Eigen::Vector3f rgb = ToF(scene_.balloon.rgb);
        gl_->Uniform3f(loc(p, "u_rgb"), rgb.x(), rgb.y(), rgb.z());
        gl_->Uniform1f(loc(p, "u_ambient"), float(sky.ambient));
        gl_->Uniform1f(loc(p, "u_specular"), float(scene_.balloon.specular));
        gl_->Uniform2f(loc(p, "u_fog"), float(sky.fog_start_m), float(sky.fog_end_m));
        gl_->Uniform3f(loc(p, "u_horizon"), horizon.x(), horizon.y(), horizon.z());
        gl_->BindVertexArray(vao_empty_);
        gl_->DrawArrays(GL_TRIANGLE_STRIP, 0, 4);
      }
    }
  }

  // Sky and ground where nothing was drawn.
  {
    const unsigned p = prog_background_;
    gl_->UseProgram(p);
    gl_->DepthFunc(GL_LEQUAL);
    gl_->DepthMask(GL_FALSE);
    const Eigen::Matrix3f R = pose.R_WC.cast<float>();
    gl_->UniformMatrix3fv(loc(p, "u_R_WC"), 1, GL_FALSE, R.data());
    gl_->Uniform3f(loc(p, "u_intr"), float(K_.focal_px), float(K_.cx_px), float(K_.cy_px));
    const GroundConfig& g = scene_.ground;
    gl_->Uniform1f(loc(p, "u_height"), float(g.ground_down_m - pose.p_WC_W.z()));
    const double sg = g.grid_spacing_m;
    gl_->Uniform2f(loc(p, "u_ne_grid"), float(std::fmod(pose.p_WC_W.x(), sg)),
                   float(std::fmod(pose.p_WC_W.y(), sg)));
    // The stripe offset feeds two patterns, of periods 2w and 8w: reduce it modulo 8w.
    const double s8 = 8.0 * g.stripe_width_m;
    gl_->Uniform2f(loc(p, "u_ne_stripe"), float(std::fmod(pose.p_WC_W.x(), s8)),
                   float(std::fmod(pose.p_WC_W.y(), s8)));
    gl_->Uniform3f(loc(p, "u_grid"), float(sg), float(g.line_width_m), float(g.stripe_width_m));
    auto set3 = [&](const char* name, const Eigen::Vector3d& v) {
      gl_->Uniform3f(loc(p, name), float(v.x()), float(v.y()), float(v.z()));
    };
    set3("u_grass", g.grass_rgb);
    set3("u_grass_alt", g.grass_alt_rgb);
    set3("u_line", g.line_rgb);
    set3("u_zenith", sky.zenith_rgb);
    set3("u_horizon", sky.horizon_rgb);
    gl_->Uniform2f(loc(p, "u_fog"), float(sky.fog_start_m), float(sky.fog_end_m));
    gl_->BindVertexArray(vao_empty_);
    gl_->DrawArrays(GL_TRIANGLES, 0, 3);
  }

  // Read back: BGR, rows top first (see ProjectionMatrix), tightly packed.
  if (bgr->rows != K_.height_px || bgr->cols != K_.width_px || bgr->type() != CV_8UC3 ||
      !bgr->isContinuous())
    bgr->create(K_.height_px, K_.width_px, CV_8UC3);
  gl_->PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_->ReadBuffer(GL_COLOR_ATTACHMENT0);
  gl_->ReadPixels(0, 0, K_.width_px, K_.height_px, GL_BGR, GL_UNSIGNED_BYTE, bgr->data);
  CheckGl("draw");
}

}  // namespace isim::render
