#include "gl_projection.hpp"

#include <algorithm>
#include <utility>

namespace isim::render::gl {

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

bool ObjectScreenBounds::Add(const Eigen::Vector3d& centre_W, double radius_m) {
  return Add(SphereScreenBounds(K_, pose_, centre_W, radius_m, near_m_));
}

bool ObjectScreenBounds::Add(const PixelRect& p) {
  if (p.empty()) return false;
  const cv::Rect r(p.u0, p.v0, p.u1 - p.u0, p.v1 - p.v0);
  rect_ = rect_.area() > 0 ? (rect_ | r) : r;
  return true;
}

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

std::vector<Eigen::Vector2d> Band(const std::vector<BandPoint>& boundary, double lo, double hi) {
  std::vector<Eigen::Vector2d> poly;
  for (const BandPoint& p : boundary)
    if (lo <= p.value && p.value <= hi) poly.push_back(p.ndc);
  return poly;
}

}  // namespace isim::render::gl
