#include "gl_scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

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

// Sky and ground, drawn first without a depth test (objects are drawn over them). The image is
// cut on the CPU along lines where the ray's down component d_z = r3 . (x̄, ȳ, 1), which is affine
// in the image, takes fixed values, so every pixel runs just one lean shader: llvmpipe pays
// about 0.1 ms per shader instruction per 1280x720 frame, and an interpolated value costs about
// as little as a constant. Corners come in NDC through u_poly; the ray direction is affine in the
// image, so it is computed per vertex and interpolated without perspective.
// All fragment shaders write (b, g, r, 1): reading the RGBA8 buffer as GL_RGBA then gives BGRA
// bytes, the cheapest read-back on llvmpipe.
constexpr const char* kBackgroundVs = R"(#version 330 core
uniform vec2 u_poly[8];   // polygon corners, NDC (triangle fan)
uniform mat3 u_R_WC;      // camera -> NED
uniform vec4 u_intr;      // f, cx, cy (pixels), unused
uniform vec2 u_size;      // width, height (pixels)
uniform vec2 u_scale_xy;  // scale of the ray's north/east components (1 / grid spacing)
uniform vec3 u_horizon;   // sky: bgr at d_z >= 0
uniform vec3 u_delta;     // sky: (zenith - horizon) bgr
uniform float u_k;        // sky: the zenith colour is reached at d_z = -1 / u_k
noperspective out vec3 v_d;
void main() {
  vec2 p = u_poly[gl_VertexID];
  vec2 uv = (0.5 * p + 0.5) * u_size - 0.5;
  vec3 d = u_R_WC * vec3((uv.x - u_intr.y) / u_intr.x, (uv.y - u_intr.z) / u_intr.x, 1.0);
#ifdef ISIM_SKY
  // The sky polygons are cut at d_z = 0 and d_z = -1 / u_k, so the colour is affine inside each
  // and interpolating it is exact.
  v_d = u_horizon + u_delta * clamp(-u_k * d.z, 0.0, 1.0);
#else
  v_d = vec3(d.xy * u_scale_xy, d.z);
#endif
  gl_Position = vec4(p, 1.0, 1.0);
}
)";

// Sky: horizon colour blending to the zenith colour with the ray's (unnormalised) down
// component; the vertex shader computes it.
constexpr const char* kSkyFs = R"(#version 330 core
noperspective in vec3 v_d;
layout(location = 0) out vec4 o_colour;
void main() {
  o_colour = vec4(v_d, 1.0);
}
)";

// Ground: ray/plane hit → position in grid periods → grid lines (box-filtered pulse of the
// line width, fading to its mean as the pixel footprint grows) and mown stripes along north
// (centred box filter, fading to the 50 % mean), then distance fog. The footprint is the
// radial one, t² / (f h) metres at hit distance t: no aliasing, some blur of far radial lines.
// ISIM_GROUND_FOG is defined only for the band beyond fog_start; nearer, the fog is zero.
// ISIM_STRIPE_ON_GRID: the stripe period is the grid period (grid spacing = 2 stripe widths, the
// default), so the stripe phase is the grid's north phase and reuses its fract().
constexpr const char* kGroundFs = R"(#version 330 core
uniform vec4 u_g;         // h (m), footprint coefficient (periods / t^2), half line width, line width (periods)
uniform vec3 u_ne;        // camera north, east mod grid (periods); camera north mod 2 stripes (stripe periods)
uniform float u_stripe;   // stripe periods per grid period
uniform vec2 u_fog;       // fog = clamp(t * x - y)
uniform vec3 u_grass;     // bgr
uniform vec3 u_dstripe;   // (alternate - grass) bgr
uniform vec3 u_dline;     // (line - grass) bgr
uniform vec3 u_horizon;   // bgr
noperspective in vec3 v_d;
layout(location = 0) out vec4 o_colour;
void main() {
  float t = u_g.x / max(v_d.z, 1e-7);
#ifdef ISIM_PLAIN_GROUND
  vec3 c = u_grass + 0.5 * u_dstripe;
#else
  vec2 gp = u_ne.xy + t * v_d.xy;
  float fw = max(t * t * u_g.y, 1e-4);
  vec2 a = abs(fract(gp) - 0.5);
  float dl = 0.5 - max(a.x, a.y);
  float lines = clamp((u_g.z + 0.5 * fw - dl) / fw, 0.0, min(1.0, u_g.w / fw));
#ifdef ISIM_STRIPE_ON_GRID
  float stripe = clamp((a.x - 0.25) / fw + 0.5, 0.0, 1.0);
#else
  float sp = u_ne.z + t * v_d.x * u_stripe;
  float stripe = clamp((abs(fract(sp) - 0.5) - 0.25) / (fw * u_stripe) + 0.5, 0.0, 1.0);
#endif
  // mix(grass + dstripe * stripe, line, lines), with two multiply-adds per channel
  vec3 c = u_grass + u_dstripe * (stripe - stripe * lines) + u_dline * lines;
#endif
#ifdef ISIM_GROUND_FOG
  c += (u_horizon - c) * clamp(t * u_fog.x - u_fog.y, 0.0, 1.0);
#endif
  o_colour = vec4(c, 1.0);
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
  o_colour = vec4(mix(c, u_horizon, smoothstep(u_fog.x, u_fog.y, length(v_rel))).bgr, 1.0);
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
  o_colour = vec4(c.bgr, 1.0);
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

// Union of the pixel rectangles that bounding spheres can cover (window rows = image rows).
class ObjectScreenBounds {
 public:
  ObjectScreenBounds(const Intrinsics& K, const CameraPose& pose, double near_m)
      : K_(K), pose_(pose), near_m_(near_m) {}

  // Adds a sphere (SphereScreenBounds); false if no part of it can be drawn.
  bool Add(const Eigen::Vector3d& centre_W, double radius_m) {
    return Add(SphereScreenBounds(K_, pose_, centre_W, radius_m, near_m_));
  }
  bool Add(const PixelRect& p) {
    if (p.empty()) return false;
    const cv::Rect r(p.u0, p.v0, p.u1 - p.u0, p.v1 - p.v0);
    rect_ = rect_.area() > 0 ? (rect_ | r) : r;
    return true;
  }
  cv::Rect rect() const { return rect_; }

 private:
  const Intrinsics& K_;
  const CameraPose& pose_;
  double near_m_;
  cv::Rect rect_;
};

// A point of the image rectangle's boundary (NDC) with its value of the cut function.
struct BandPoint {
  Eigen::Vector2d ndc;
  double value;
};

// The boundary of the NDC rectangle, counter-clockwise from (-1, -1), with the crossings of
// value(ndc) = c inserted for every cut c; value must be affine. A crossing carries c itself,
// so neighbouring bands select exactly the same crossing points.
std::vector<BandPoint> CutRectangle(const std::function<double(const Eigen::Vector2d&)>& value,
                                    const std::vector<double>& cuts) {
  const Eigen::Vector2d rect[4] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  std::vector<BandPoint> out;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d& a = rect[i];
    const Eigen::Vector2d& b = rect[(i + 1) % 4];
    const double fa = value(a), fb = value(b);
    out.push_back({a, fa});
    std::vector<std::pair<double, double>> crossings;  // (edge parameter, cut)
    for (const double c : cuts)
      if ((fa < c && c < fb) || (fb < c && c < fa)) crossings.emplace_back((c - fa) / (fb - fa), c);
    std::sort(crossings.begin(), crossings.end());
    for (const auto& [s, c] : crossings) out.push_back({a + s * (b - a), c});
  }
  return out;
}

// The convex polygon of the rectangle where lo <= value <= hi, in boundary order.
std::vector<Eigen::Vector2d> Band(const std::vector<BandPoint>& boundary, double lo, double hi) {
  std::vector<Eigen::Vector2d> poly;
  for (const BandPoint& p : boundary)
    if (lo <= p.value && p.value <= hi) poly.push_back(p.ndc);
  return poly;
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

  auto with = [](const char* src, std::initializer_list<const char*> defines) {
    std::string out = src;
    for (const char* d : defines)  // after the #version line
      out.insert(out.find('\n') + 1, std::string("#define ") + d + " 1\n");
    return out;
  };
  prog_sky_ = BuildProgram(with(kBackgroundVs, {"ISIM_SKY"}).c_str(), kSkyFs, "sky");
  const bool plain = scene_.ground.pattern == "plain";
  const char* pattern = plain ? "ISIM_PLAIN_GROUND"
                        : scene_.ground.grid_spacing_m == 2.0 * scene_.ground.stripe_width_m
                            ? "ISIM_STRIPE_ON_GRID"
                            : "ISIM_FIELD_GROUND";
  const std::string ground_near = with(kGroundFs, {pattern});
  const std::string ground_far = with(kGroundFs, {pattern, "ISIM_GROUND_FOG"});
  prog_ground_ = BuildProgram(kBackgroundVs, ground_near.c_str(), "ground");
  prog_ground_fog_ = BuildProgram(kBackgroundVs, ground_far.c_str(), "ground (fog)");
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
  cyl_first_ = cyl_first;
  cyl_count_ = static_cast<int>(cyl.size());
  sph_first_ = sph_first;
  sph_count_ = static_cast<int>(sph.size());
  for (const DistractorConfig& d : scene_.distractors) {
    Object o;
    if (d.kind == "pole" || d.kind == "tree") {
      o.first_vertex = cyl_first;
      o.vertex_count = static_cast<int>(cyl.size());
      o.translation_W = d.base_W_m;
      o.scale = {d.radius_m, d.radius_m, d.height_m};
      o.rgb = ToF(d.kind == "tree" ? d.trunk_rgb : d.rgb);
      o.bound_centre_W = o.translation_W - Eigen::Vector3d(0, 0, 0.5 * o.scale.z());
      o.bound_radius_m = std::hypot(o.scale.x(), 0.5 * o.scale.z());
      objects_.push_back(o);
    }
    if (d.kind == "tree") {
      o.first_vertex = cone_first;
      o.vertex_count = static_cast<int>(cone.size());
      o.translation_W = d.base_W_m - Eigen::Vector3d(0, 0, 0.3 * d.height_m);
      o.scale = {d.canopy_radius_m, d.canopy_radius_m, 0.7 * d.height_m};
      o.rgb = ToF(d.rgb);
      o.bound_centre_W = o.translation_W - Eigen::Vector3d(0, 0, 0.5 * o.scale.z());
      o.bound_radius_m = std::hypot(o.scale.x(), 0.5 * o.scale.z());
      objects_.push_back(o);
    }
    if (d.kind == "sphere") {
      o.first_vertex = sph_first;
      o.vertex_count = static_cast<int>(sph.size());
      o.translation_W = d.base_W_m - Eigen::Vector3d(0, 0, d.height_m - d.radius_m);
      o.scale = Eigen::Vector3d::Constant(d.radius_m);
      o.rgb = ToF(d.rgb);
      o.bound_centre_W = o.translation_W;
      o.bound_radius_m = d.radius_m;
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
  gl_->DeleteProgram(prog_sky_);
  gl_->DeleteProgram(prog_ground_);
  gl_->DeleteProgram(prog_ground_fog_);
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

void GlSceneDrawer::Draw(const SceneState& state, const CameraPose& pose, cv::Mat* image,
                         bool bgra) {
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
  gl_->DepthMask(GL_TRUE);
  gl_->ClearDepth(1.0);
  // Colour needs no clear: sky and ground cover every pixel no object covers. Depth is needed
  // only where objects and the balloon can land: the union of their bounding spheres' images
  // (clearing all of it costs llvmpipe about 0.4 ms a frame at 1280x720). Objects whose sphere
  // is out of view are not drawn.
  ObjectScreenBounds bounds(K_, pose, camera_.near_m);
  std::vector<char> object_visible(objects_.size(), 0);
  for (std::size_t i = 0; i < objects_.size(); ++i)
    object_visible[i] = bounds.Add(objects_[i].bound_centre_W, objects_[i].bound_radius_m);
  for (const SceneMarker& m : state.markers) bounds.Add(m.centre_W_m, m.half_size_m.norm());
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
    const std::vector<BandPoint> boundary = CutRectangle(dz, cuts);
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
      const std::vector<Eigen::Vector2d> poly = Band(boundary, lo, hi);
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
    {
      const unsigned p = prog_sky_;
      common(p, 1.0);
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
      for (const unsigned p : {prog_ground_fog_, prog_ground_}) {
        common(p, inv_grid);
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
        if (p == prog_ground_fog_)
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
    if (!objects_.empty() || !state.markers.empty()) {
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
      for (std::size_t i = 0; i < objects_.size(); ++i) {
        if (!object_visible[i]) continue;
        const Object& o = objects_[i];
        const Eigen::Vector3f off = ToF(o.translation_W - pose.p_WC_W);
        const Eigen::Vector3f sc = ToF(o.scale);
        gl_->Uniform3f(l_scale, sc.x(), sc.y(), sc.z());
        gl_->Uniform3f(l_offset, off.x(), off.y(), off.z());
        gl_->Uniform3f(l_rgb, o.rgb.x(), o.rgb.y(), o.rgb.z());
        gl_->DrawArrays(GL_TRIANGLES, o.first_vertex, o.vertex_count);
      }
      for (const SceneMarker& m : state.markers) {
        const bool disc = m.shape == SceneMarker::Shape::kDisc;
        // The cylinder mesh stands on its base; the sphere mesh is centred.
        const Eigen::Vector3d base = disc ? m.centre_W_m + Eigen::Vector3d(0, 0, m.half_size_m.z()) : m.centre_W_m;
        const Eigen::Vector3f off = ToF(base - pose.p_WC_W);
        const Eigen::Vector3f sc = ToF(disc ? Eigen::Vector3d(m.half_size_m.x(), m.half_size_m.y(), 2 * m.half_size_m.z())
                                            : m.half_size_m);
        const Eigen::Vector3f rgb = ToF(m.rgb);
        gl_->Uniform3f(l_scale, sc.x(), sc.y(), sc.z());
        gl_->Uniform3f(l_offset, off.x(), off.y(), off.z());
        gl_->Uniform3f(l_rgb, rgb.x(), rgb.y(), rgb.z());
        gl_->DrawArrays(GL_TRIANGLES, disc ? cyl_first_ : sph_first_, disc ? cyl_count_ : sph_count_);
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
    if (scissor) gl_->Disable(GL_SCISSOR_TEST);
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
