#include "gl_shaders.hpp"

#include <initializer_list>
#include <stdexcept>
#include <string>

#include "gl_outdoor_shaders.hpp"

namespace isim::render::gl {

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
#if defined(ISIM_DAYLIGHT) || defined(ISIM_HAZE) || defined(ISIM_SHADOWS)
uniform float u_haze;     // 1/m
uniform float u_grid_m;   // grid spacing, m
#endif
#ifdef ISIM_SHADOWS
uniform float u_shadow_dark;  // the share of the ground's light that is the sun's
#endif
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
#ifdef ISIM_SHADOWS
  // The ray's north/east are in grid periods; u_g.x is the ground's depth below the camera.
  c *= 1.0 - u_shadow_dark * (1.0 - SunVisible(vec3(t * v_d.xy * u_grid_m, u_g.x)));
#endif
#if defined(ISIM_DAYLIGHT) || defined(ISIM_HAZE)
  // Fog and haze towards the sky's horizon colour in the ray's azimuth (daylight) or
  // horizon_rgb; the ray's north/east are in grid periods, u_grid_m converts back to metres.
#ifdef ISIM_DAYLIGHT
  vec3 fogc = HorizonRgb(v_d).bgr;
#else
  vec3 fogc = u_horizon;
#endif
#ifdef ISIM_HAZE
  c = mix(c, fogc, 1.0 - exp(-u_haze * t * length(vec3(v_d.xy * u_grid_m, v_d.z))));
#endif
#ifdef ISIM_GROUND_FOG
  c = mix(c, fogc, clamp(t * u_fog.x - u_fog.y, 0.0, 1.0));
#endif
#elif defined(ISIM_GROUND_FOG)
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
// Looked up a few centimetres off the surface (with the shadow pass's polygon offset: no acne).
#ifdef ISIM_SHADOWS
float MeshSunVisible(vec3 n) { return SunVisible(v_rel + 0.04 * n); }
#else
float MeshSunVisible(vec3 n) { return 1.0; }
#endif
#if defined(ISIM_DAYLIGHT) || defined(ISIM_HAZE)
uniform vec3 u_sun_rgb;  // direct light
uniform vec3 u_amb_rgb;  // sky light
uniform float u_haze;    // 1/m
void main() {
  vec3 n = normalize(v_normal);
  vec3 c = u_rgb * (u_amb_rgb + u_sun_rgb * (max(dot(n, u_sun), 0.0) * MeshSunVisible(n)));
#ifdef ISIM_DAYLIGHT
  vec3 fogc = HorizonRgb(v_rel);
#else
  vec3 fogc = u_horizon;
#endif
  float dist = length(v_rel);
  c = mix(c, fogc, 1.0 - exp(-u_haze * dist));
  o_colour = vec4(mix(c, fogc, smoothstep(u_fog.x, u_fog.y, dist)).bgr, 1.0);
}
#else
void main() {
  vec3 n = normalize(v_normal);
  float diffuse = max(dot(n, u_sun), 0.0) * MeshSunVisible(n);
  vec3 c = u_rgb * (u_ambient + (1.0 - u_ambient) * diffuse);
  o_colour = vec4(mix(c, u_horizon, smoothstep(u_fog.x, u_fog.y, length(v_rel))).bgr, 1.0);
}
#endif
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
#if defined(ISIM_DAYLIGHT) || defined(ISIM_HAZE)
uniform vec3 u_sun_rgb;  // direct light
uniform vec3 u_amb_rgb;  // sky light
uniform float u_haze;    // 1/m
uniform mat3 u_R_WC;     // camera -> NED (the haze colour's azimuth)
#endif
void main() {
#ifdef ISIM_MSAA
  // One ray per sample (the sample-rate shading gl_SamplePosition asks for): the edge pixels
  // get the covered fraction of the balloon.
  vec2 uv = floor(gl_FragCoord.xy) + gl_SamplePosition - 0.5;
#else
  vec2 uv = gl_FragCoord.xy - 0.5;
#endif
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
#if defined(ISIM_DAYLIGHT) || defined(ISIM_HAZE)
  // Blinn-Phong highlight of the sun's colour.
  float spec = pow(max(dot(normalize(u_sun + view), n), 0.0), 60.0);
  vec3 c = u_rgb * (u_amb_rgb + u_sun_rgb * diffuse) + u_specular * spec * u_sun_rgb / max(u_sun_rgb.r, 1e-3);
#ifdef ISIM_DAYLIGHT
  vec3 fogc = HorizonRgb(u_R_WC * p);
#else
  vec3 fogc = u_horizon;
#endif
  c = mix(min(c, vec3(1.0)), fogc, 1.0 - exp(-u_haze * length(p)));
  c = mix(c, fogc, smoothstep(u_fog.x, u_fog.y, length(p)));
#else
  float spec = pow(max(dot(reflect(-u_sun, n), view), 0.0), 24.0);
  vec3 c = u_rgb * (u_ambient + (1.0 - u_ambient) * diffuse) + vec3(u_specular * spec);
  c = mix(min(c, vec3(1.0)), u_horizon, smoothstep(u_fog.x, u_fog.y, length(p)));
#endif
  o_colour = vec4(c.bgr, 1.0);
  gl_FragDepth = 0.5 * (u_depth.y + u_depth.z / t) + 0.5;
}
)";

}  // namespace

unsigned BuildProgram(const Api* api, const char* vs, const char* fs, const char* name) {
  auto compile = [&](GLenum type, const char* src) {
    const GLuint s = api->CreateShader(type);
    api->ShaderSource(s, 1, &src, nullptr);
    api->CompileShader(s);
    GLint ok = 0;
    api->GetShaderiv(s, GL_COMPILE_STATUS, &ok);
    if (!ok) {
      char log[4096] = {0};
      api->GetShaderInfoLog(s, sizeof(log), nullptr, log);
      api->DeleteShader(s);
      throw std::runtime_error(std::string("render: ") + name + " shader: " + log);
    }
    return s;
  };
  const GLuint v = compile(GL_VERTEX_SHADER, vs);
  const GLuint f = compile(GL_FRAGMENT_SHADER, fs);
  const GLuint p = api->CreateProgram();
  api->AttachShader(p, v);
  api->AttachShader(p, f);
  api->LinkProgram(p);
  api->DeleteShader(v);
  api->DeleteShader(f);
  GLint ok = 0;
  api->GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096] = {0};
    api->GetProgramInfoLog(p, sizeof(log), nullptr, log);
    throw std::runtime_error(std::string("render: ") + name + " program: " + log);
  }
  return p;
}

ScenePrograms BuildScenePrograms(const Api* api, const SceneConfig& scene) {
  ScenePrograms programs;
  const GroundConfig& ground = scene.ground;
  const bool daylight = scene.sky.model == "daylight";
  const bool haze = scene.sky.haze_per_m > 0.0;
  // `src` with a "#define NAME 1" line for each of `defines` (and, with ISIM_DAYLIGHT or
  // ISIM_SHADOWS among them, the daylight or shadow snippet after them); `body` sources have no
  // #version line of their own.
  auto with = [](const char* src, std::initializer_list<const char*> defines) {
    std::string out = src;
    std::string head;
    bool day = false, shadows = false;
    for (const char* d : defines) {
      if (*d == '\0') continue;
      head += std::string("#define ") + d + " 1\n";
      day = day || std::string(d) == "ISIM_DAYLIGHT";
      shadows = shadows || std::string(d) == "ISIM_SHADOWS";
    }
    if (day) head += kDaylightCommon;
    if (shadows) head += kShadowCommon;
    out.insert(out.find('\n') + 1, head);  // after the #version line
    return out;
  };
  auto body = [](const char* src) { return std::string("#version 330 core\n") + src; };
  const char* kDay = daylight ? "ISIM_DAYLIGHT" : "";
  const char* kHaze = haze ? "ISIM_HAZE" : "";
  const char* kShadows = scene.shadows.enabled ? "ISIM_SHADOWS" : "";
  if (daylight) {
    const std::string fs = with(body(kDaylightSkyFs).c_str(),
                                {"ISIM_DAYLIGHT", scene.sky.cloud_cover > 0.0 ? "ISIM_CLOUDS" : ""});
    programs.sky = BuildProgram(api, kBackgroundVs, fs.c_str(), "sky (daylight)");
  } else {
    programs.sky = BuildProgram(api, with(kBackgroundVs, {"ISIM_SKY"}).c_str(), kSkyFs, "sky");
  }
  if (ground.pattern == "terrain") {
    const std::string near = with(body(kTerrainFs).c_str(), {kDay, kHaze, kShadows});
    const std::string far = with(body(kTerrainFs).c_str(), {kDay, kHaze, kShadows, "ISIM_GROUND_FOG"});
    programs.ground = BuildProgram(api, kBackgroundVs, near.c_str(), "ground (terrain)");
    programs.ground_fog = BuildProgram(api, kBackgroundVs, far.c_str(), "ground (terrain, fog)");
  } else {
    const bool plain = ground.pattern == "plain";
    const char* pattern = plain ? "ISIM_PLAIN_GROUND"
                          : ground.grid_spacing_m == 2.0 * ground.stripe_width_m
                              ? "ISIM_STRIPE_ON_GRID"
                              : "ISIM_FIELD_GROUND";
    const std::string ground_near = with(kGroundFs, {pattern, kDay, kHaze, kShadows});
    const std::string ground_far = with(kGroundFs, {pattern, "ISIM_GROUND_FOG", kDay, kHaze, kShadows});
    programs.ground = BuildProgram(api, kBackgroundVs, ground_near.c_str(), "ground");
    programs.ground_fog = BuildProgram(api, kBackgroundVs, ground_far.c_str(), "ground (fog)");
  }
  programs.mesh = BuildProgram(api, kMeshVs, with(kMeshFs, {kDay, kHaze, kShadows}).c_str(), "mesh");
  // The shadow pass: the meshes' depth from the sun, no colour.
  if (scene.shadows.enabled)
    programs.shadow = BuildProgram(api, kMeshVs, "#version 330 core\nvoid main() {}\n", "shadow depth");
  std::string balloon_fs = with(kBalloonFs, {kDay, kHaze, scene.msaa_samples > 1 ? "ISIM_MSAA" : ""});
  if (scene.msaa_samples > 1)  // gl_SamplePosition: ARB_sample_shading (core in GL 4.0)
    balloon_fs.insert(balloon_fs.find('\n') + 1, "#extension GL_ARB_sample_shading : require\n");
  programs.balloon = BuildProgram(api, kBalloonVs, balloon_fs.c_str(), "balloon");
  return programs;
}

}  // namespace isim::render::gl
