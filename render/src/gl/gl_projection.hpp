// Private: the scene drawer's screen geometry on the CPU: the GL projection matrix, the pixel
// rectangle that objects can cover (to clear and test depth only there), and the cutting of the
// image rectangle into bands of an affine function (the sky and ground polygons).
#pragma once

#include <functional>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "isim/render/camera.hpp"

namespace isim::render::gl {

// Clip-space matrix for camera-frame points (x right, y down, z forward): pixel centres as in
// camera.hpp, window row = image row.
Eigen::Matrix4d ProjectionMatrix(const Intrinsics& K, double n, double f);

// Union of the pixel rectangles that bounding spheres can cover (window rows = image rows).
class ObjectScreenBounds {
 public:
  ObjectScreenBounds(const Intrinsics& K, const CameraPose& pose, double near_m)
      : K_(K), pose_(pose), near_m_(near_m) {}

  // Adds a sphere (SphereScreenBounds); false if no part of it can be drawn.
  bool Add(const Eigen::Vector3d& centre_W, double radius_m);
  bool Add(const PixelRect& p);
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
                                    const std::vector<double>& cuts);

// The convex polygon of the rectangle where lo <= value <= hi, in boundary order.
std::vector<Eigen::Vector2d> Band(const std::vector<BandPoint>& boundary, double lo, double hi);

}  // namespace isim::render::gl
