// Private: the GLSL 3.30 sources of the outdoor features (gl_outdoor_shaders.cpp): the
// "terrain" ground, the "daylight" sky (Perez function, sun disc, clouds) and the snippet the
// other programs include for the daylight fog/haze colour. gl_shaders.cpp assembles them.
#pragma once

namespace isim::render::gl {

// Fragment shader of the terrain ground, for kBackgroundVs's ground variant with u_scale_xy = 1.
// Defines: ISIM_GROUND_FOG (the band beyond fog_start), ISIM_HAZE, ISIM_DAYLIGHT.
extern const char* const kTerrainFs;

// Fragment shader of the daylight sky, for kBackgroundVs's ground variant with u_scale_xy = 1
// (it needs the ray, not a colour). Defines: ISIM_CLOUDS.
extern const char* const kDaylightSkyFs;

// Inserted after the defines of a program built with ISIM_DAYLIGHT: u_horizon_lut, u_sun_h and
// vec3 HorizonRgb(vec3 dir_W), the sky's horizon colour (RGB) in the azimuth of dir_W.
extern const char* const kDaylightCommon;

extern const char* const kShadowCommon;

}  // namespace isim::render::gl
