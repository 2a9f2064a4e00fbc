#include "gl_outdoor_shaders.hpp"

namespace isim::render::gl {

// Sun shadows (scene.shadows): the depth the sun sees, as a 2x2-filtered comparison.
// SunVisible: 1 where the sun reaches the camera-centred NED point, 0 in shadow, between at
// the edges; 1 outside the map and with the sun too low (u_shadow_on 0).
const char* const kShadowCommon = R"(
uniform sampler2DShadow u_shadow;
uniform mat4 u_light;        // camera-centred NED -> the map's clip space (affine)
uniform float u_shadow_on;
float SunVisible(vec3 rel) {
  vec3 s = (u_light * vec4(rel, 1.0)).xyz * 0.5 + 0.5;
  if (u_shadow_on == 0.0 || s.x <= 0.0 || s.x >= 1.0 || s.y <= 0.0 || s.y >= 1.0 || s.z >= 1.0) return 1.0;
  return texture(u_shadow, s);
}
)";

const char* const kDaylightCommon = R"(
uniform sampler2D u_horizon_lut;  // horizon RGB at azimuths 0..180 deg from the sun (texture x)
uniform vec2 u_sun_h;             // towards the sun's azimuth, (north, east), unit
vec3 HorizonRgb(vec3 dir) {
  float l = length(dir.xy);
  float c = l > 1e-6 ? dot(dir.xy, u_sun_h) / l : 1.0;
  return texture(u_horizon_lut, vec2(acos(clamp(c, -1.0, 1.0)) * 0.3183099, 0.5)).rgb;
}
)";

// Terrain: ray/plane hit in world metres, three samples of the tiling noise texture at
// unrelated scales (mip-mapped: detail fades to its mean with the pixel footprint, so nothing
// aliases far away) blend grass shades, soil and gravel patches and a winding path; the noise
// gradients bump the normal for the sun's diffuse light; then fog and haze. RGB inside, BGR out.
const char* const kTerrainFs = R"(
uniform vec4 u_cam;        // camera north, east (m); h = ground down - camera down (m); unused
uniform vec3 u_tile;       // texture tiles per metre: large, medium, fine
uniform vec2 u_bump;       // normal slope per gradient unit: medium, fine
uniform vec3 u_path;       // path half width (m), east offset (m), phase (rad)
uniform sampler2D u_noise;
uniform vec3 u_grass;      // rgb
uniform vec3 u_grass_alt;
uniform vec3 u_soil;
uniform vec3 u_gravel;
uniform vec3 u_path_rgb;
uniform vec3 u_sun;        // towards the sun, NED, unit
uniform vec3 u_sun_rgb;    // direct light
uniform vec3 u_amb_rgb;    // sky light
uniform vec2 u_fog;        // fog = clamp(t * x - y), t in ray units
uniform float u_haze;      // 1/m
uniform vec3 u_horizon;    // rgb (gradient sky)
noperspective in vec3 v_d;
layout(location = 0) out vec4 o_colour;
void main() {
  float t = u_cam.z / max(v_d.z, 1e-7);
  vec2 p = u_cam.xy + t * v_d.xy;
  vec4 n0 = texture(u_noise, p * u_tile.x);
  vec4 n1 = texture(u_noise, p * u_tile.y);
  vec4 n2 = texture(u_noise, p * u_tile.z);
  vec3 c = mix(u_grass, u_grass_alt, clamp(1.6 * (0.6 * n1.r + 0.4 * n2.a) - 0.3, 0.0, 1.0));
  float soil = smoothstep(0.56, 0.66, 0.7 * n0.r + 0.3 * n1.a);
  c = mix(c, u_soil * (0.8 + 0.4 * n2.r), soil);
  float gravel = smoothstep(0.60, 0.68, 0.6 * n0.a + 0.4 * n1.r);
  c = mix(c, u_gravel * (0.7 + 0.6 * n2.a), gravel);
  float e = p.y - u_path.y - 5.0 * sin(0.021 * p.x + u_path.z) - 2.5 * sin(0.063 * p.x + 2.0 * u_path.z);
  float de = abs(e) + 0.8 * (n1.a - 0.5);
  float aa = max(0.25, fwidth(de));
  float path = 1.0 - smoothstep(u_path.x - aa, u_path.x + aa, de);
  c = mix(c, u_path_rgb * (0.8 + 0.4 * n2.r), path);
  vec2 g = u_bump.x * (n1.gb - 0.5) + u_bump.y * (n2.gb - 0.5);
  vec3 nrm = normalize(vec3(-g, -1.0));
  float sun_vis = 1.0;
#ifdef ISIM_SHADOWS
  sun_vis = SunVisible(vec3(t * v_d.xy, u_cam.z));
#endif
  c *= u_amb_rgb + u_sun_rgb * (max(dot(nrm, u_sun), 0.0) * sun_vis);
#ifdef ISIM_DAYLIGHT
  vec3 fogc = HorizonRgb(v_d);
#else
  vec3 fogc = u_horizon;
#endif
#ifdef ISIM_HAZE
  c = mix(c, fogc, 1.0 - exp(-u_haze * t * length(v_d)));
#endif
#ifdef ISIM_GROUND_FOG
  c = mix(c, fogc, clamp(t * u_fog.x - u_fog.y, 0.0, 1.0));
#endif
  o_colour = vec4(min(c, vec3(1.0)).bgr, 1.0);
}
)";

// Daylight sky: Preetham's model, F(θ, γ) = (1 + A e^(B / cos θ)) (1 + C e^(D γ) + E cos² γ) for
// Y, x, y with the coefficients of gl_daylight.cpp; Y mapped to display as 1 - e^(-0.55 Y)
// (Y relative to the zenith's), xyY -> XYZ -> linear sRGB -> display (gamma 1/2.2). Below the horizon (the fully fogged
// far ground): the horizon colour. Clouds: the noise texture on a layer at u_cloud.x metres,
// thresholded for the cover fraction, lit by the sun and sky, fading out towards the horizon.
const char* const kDaylightSkyFs = R"(
uniform vec3 u_pA;         // Perez A..E for (Y, x, y)
uniform vec3 u_pB;
uniform vec3 u_pC;
uniform vec3 u_pD;
uniform vec3 u_pE;
uniform vec3 u_pscale;     // zenith value / F(0, θs) for (Y, x, y)
uniform vec3 u_sun;        // towards the sun, NED, unit
uniform vec3 u_disc;       // cos of the disc's outer and inner radius; unused
uniform vec3 u_disc_rgb;
uniform vec4 u_cam;        // camera north, east (m); unused
uniform vec4 u_cloud;      // layer height above the camera (m), tiles per metre (large, small), threshold
uniform vec3 u_sun_rgb;
uniform vec3 u_amb_rgb;
uniform sampler2D u_noise;
noperspective in vec3 v_d;
layout(location = 0) out vec4 o_colour;
void main() {
  vec3 d = normalize(v_d);
  float up = -d.z;
  vec3 c = HorizonRgb(d);
  if (up > 0.0) {
    float ct = max(up, 1e-3);
    float cg = clamp(dot(d, u_sun), -1.0, 1.0);
    float g = acos(cg);
    vec3 v = u_pscale * (1.0 + u_pA * exp(u_pB / ct)) * (1.0 + u_pC * exp(u_pD * g) + u_pE * cg * cg);
    float Y = 1.0 - exp(-0.55 * v.x);
    vec3 xyz = vec3(v.y / v.z * Y, Y, (1.0 - v.y - v.z) / v.z * Y);
    c = pow(clamp(mat3(3.2406, -0.9689, 0.0557, -1.5372, 1.8758, -0.2040, -0.4986, 0.0415, 1.0570) * xyz,
                  0.0, 1.0), vec3(1.0 / 2.2));
    float clear = 1.0;
#ifdef ISIM_CLOUDS
    vec2 q = u_cam.xy + d.xy * (u_cloud.x / ct);
    float n = 0.65 * texture(u_noise, q * u_cloud.y).a + 0.35 * texture(u_noise, q * u_cloud.z).r;
    float dens = smoothstep(u_cloud.w - 0.04, u_cloud.w + 0.04, n) * smoothstep(0.03, 0.2, ct);
    vec3 cloud = min((u_amb_rgb + u_sun_rgb) * (0.72 + 0.5 * (n - u_cloud.w)), vec3(1.0));
    c = mix(c, cloud, dens);
    clear = 1.0 - dens;
#endif
    c = mix(c, u_disc_rgb, clear * smoothstep(u_disc.x, u_disc.y, cg));
  }
  o_colour = vec4(c.bgr, 1.0);
}
)";

}  // namespace isim::render::gl
