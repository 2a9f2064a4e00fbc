// Private: the CPU side of sky.model "daylight": the Preetham, Shirley and Smits (1999) analytic
// sky (Perez distributions of luminance Y and chromaticity x, y for a turbidity), the sun's
// colour after the air mass it crosses, and the sky's ambient light. The fragment shader
// evaluates the same Perez function (gl_outdoor_shaders.cpp) with the coefficients computed here.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

namespace isim::render::gl {

struct DaylightSky {
  // Perez coefficients A..E for Y, x, y (rows), and each channel's zenith value divided by its
  // Perez function at the zenith, so that value(θ, γ) = scale * F(θ, γ).
  std::array<std::array<double, 5>, 3> perez{};
  Eigen::Vector3d scale = Eigen::Vector3d::Zero();  // Y, x, y
  Eigen::Vector3d sun_W = Eigen::Vector3d::Zero();  // towards the sun, NED, unit
  Eigen::Vector3d sun_rgb = Eigen::Vector3d::Ones();      // direct sun light on a facing surface
  Eigen::Vector3d ambient_rgb = Eigen::Vector3d::Ones();  // sky light on an upward surface
};

// The sky for `turbidity` (1.7..10) and the sun at `sun_W` (NED unit vector). A sun below
// 1° elevation is modelled at 1° (the model holds for a sun above the horizon). `ambient` is the
// fraction of the light that comes from the sky (scene.sky.ambient).
DaylightSky MakeDaylightSky(double turbidity, const Eigen::Vector3d& sun_W, double ambient);

// Display RGB in [0, 1] of the sky in the direction `dir_W` (NED, unit; a direction below the
// horizon is taken at the horizon), without the sun's disc: the formula of the shader, in double.
Eigen::Vector3d DaylightRgb(const DaylightSky& sky, const Eigen::Vector3d& dir_W);

// `n` horizon colours (RGB) at azimuths 0..180° from the sun's, for the haze and fog colour.
std::vector<Eigen::Vector3f> HorizonTable(const DaylightSky& sky, int n);

}  // namespace isim::render::gl
