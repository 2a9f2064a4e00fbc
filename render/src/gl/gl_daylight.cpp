#include "gl_daylight.hpp"

#include <algorithm>
#include <cmath>

namespace isim::render::gl {

namespace {

double Perez(const std::array<double, 5>& c, double cos_theta, double gamma) {
  const double cg = std::cos(gamma);
  return (1.0 + c[0] * std::exp(c[1] / cos_theta)) *
         (1.0 + c[2] * std::exp(c[3] * gamma) + c[4] * cg * cg);
}

// Luminance (relative to the zenith's) to display: 1 - exp(-k Y), k putting the zenith at 0.42.
constexpr double kExposure = 0.55;

}  // namespace

DaylightSky MakeDaylightSky(double T, const Eigen::Vector3d& sun_W, double ambient) {
  DaylightSky s;
  const double min_el = 1.0 * M_PI / 180.0;
  double el = std::asin(std::clamp(-sun_W.z(), -1.0, 1.0));
  Eigen::Vector3d sun = sun_W;
  if (el < min_el) {
    Eigen::Vector2d h = sun_W.head<2>();
    if (h.norm() < 1e-9) h = Eigen::Vector2d(1.0, 0.0);
    h.normalize();
    el = min_el;
    sun = Eigen::Vector3d(std::cos(el) * h.x(), std::cos(el) * h.y(), -std::sin(el));
  }
  s.sun_W = sun;
  const double ts = M_PI / 2 - el;  // sun's zenith angle
  s.perez[0] = {0.1787 * T - 1.4630, -0.3554 * T + 0.4275, -0.0227 * T + 5.3251,
                0.1206 * T - 2.5771, -0.0670 * T + 0.3703};
  s.perez[1] = {-0.0193 * T - 0.2592, -0.0665 * T + 0.0008, -0.0004 * T + 0.2125,
                -0.0641 * T - 0.8989, -0.0033 * T + 0.0452};
  s.perez[2] = {-0.0167 * T - 0.2608, -0.0950 * T + 0.0092, -0.0079 * T + 0.2102,
                -0.0441 * T - 1.6537, -0.0109 * T + 0.0529};
  const double t2 = ts * ts, t3 = t2 * ts;
  const double xz = T * T * (0.00166 * t3 - 0.00375 * t2 + 0.00209 * ts) +
                    T * (-0.02903 * t3 + 0.06377 * t2 - 0.03202 * ts + 0.00394) +
                    (0.11693 * t3 - 0.21196 * t2 + 0.06052 * ts + 0.25886);
  const double yz = T * T * (0.00275 * t3 - 0.00610 * t2 + 0.00317 * ts) +
                    T * (-0.04214 * t3 + 0.08970 * t2 - 0.04153 * ts + 0.00516) +
                    (0.15346 * t3 - 0.26756 * t2 + 0.06670 * ts + 0.26688);
  // Luminance is kept relative to the zenith's (the display mapping fixes the exposure).
  const double zenith[3] = {1.0, xz, yz};
  for (int i = 0; i < 3; ++i) s.scale(i) = zenith[i] / Perez(s.perez[i], 1.0, ts);

  // Sun colour: Rayleigh-like extinction over the Kasten-Young air mass, scaled by turbidity.
  const double el_deg = el * 180.0 / M_PI;
  const double air_mass = 1.0 / (std::sin(el) + 0.50572 * std::pow(el_deg + 6.07995, -1.6364));
  const Eigen::Vector3d beta = Eigen::Vector3d(0.020, 0.040, 0.085) * (0.6 + 0.15 * T);
  for (int i = 0; i < 3; ++i) s.sun_rgb(i) = std::exp(-beta(i) * air_mass);
  s.sun_rgb *= (1.0 - ambient) / s.sun_rgb.maxCoeff();
  // Sky light: the zenith colour's hue at the ambient fraction, with the sun's warmth mixed in.
  const Eigen::Vector3d zen = DaylightRgb(s, Eigen::Vector3d(0, 0, -1));
  const Eigen::Vector3d tint = 0.5 * zen / zen.maxCoeff() + 0.5 * s.sun_rgb / s.sun_rgb.maxCoeff();
  s.ambient_rgb = ambient * tint / tint.maxCoeff();
  return s;
}

Eigen::Vector3d DaylightRgb(const DaylightSky& s, const Eigen::Vector3d& dir_W) {
  const double cos_theta = std::max(-dir_W.z(), 1e-3);
  const double gamma = std::acos(std::clamp(dir_W.dot(s.sun_W), -1.0, 1.0));
  double v[3];
  for (int i = 0; i < 3; ++i) v[i] = s.scale(i) * Perez(s.perez[i], cos_theta, gamma);
  const double Y = 1.0 - std::exp(-kExposure * v[0]);
  const double x = v[1], y = v[2];
  const double X = x / y * Y, Z = (1.0 - x - y) / y * Y;
  Eigen::Vector3d rgb(3.2406 * X - 1.5372 * Y - 0.4986 * Z, -0.9689 * X + 1.8758 * Y + 0.0415 * Z,
                      0.0557 * X - 0.2040 * Y + 1.0570 * Z);
  rgb = rgb.cwiseMax(0.0).cwiseMin(1.0);
  for (int i = 0; i < 3; ++i) rgb(i) = std::pow(rgb(i), 1.0 / 2.2);  // linear -> display
  return rgb;
}

std::vector<Eigen::Vector3f> HorizonTable(const DaylightSky& s, int n) {
  std::vector<Eigen::Vector3f> table(n);
  Eigen::Vector2d h = s.sun_W.head<2>();
  h = h.norm() > 1e-9 ? h.normalized() : Eigen::Vector2d(1.0, 0.0);  // sun at the zenith
  for (int i = 0; i < n; ++i) {
    const double a = M_PI * i / (n - 1);
    const Eigen::Vector2d d(std::cos(a) * h.x() - std::sin(a) * h.y(),
                            std::sin(a) * h.x() + std::cos(a) * h.y());
    table[i] = DaylightRgb(s, Eigen::Vector3d(d.x(), d.y(), 0.0)).cast<float>();
  }
  return table;
}

}  // namespace isim::render::gl
