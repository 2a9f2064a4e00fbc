#include "isim/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "isim/base/errors.hpp"
#include "isim/base/units.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::render {

namespace {
}  // namespace

void ValidateCameraConfig(const CameraConfig& c) {
  auto fail = [](const std::string& key, const std::string& msg) { throw FieldError("camera." + key, msg); };
  if (c.width_px < 16) fail("width_px", "must be at least 16");
  if (c.height_px < 16) fail("height_px", "must be at least 16");
  if (!(c.focal_px > 0.0)) fail("focal_px", "must be > 0");
  if (!(c.rate_hz > 0.0)) fail("rate_hz", "must be > 0");
  if (!(c.latency_s >= 0.0)) fail("latency_s", "must be >= 0");
  if (!(c.near_m > 0.0)) fail("near_m", "must be > 0");
  if (!(c.far_m > c.near_m)) fail("far_m", "must be greater than near_m");
  if (!c.mount_rpy_deg.allFinite()) fail("mount_rpy_deg", "must be finite");
  if (!c.mount_offset_B_m.allFinite()) fail("mount_offset_B_m", "must be finite");
  if (!c.principal_point_centred && !(std::isfinite(c.cx_px) && std::isfinite(c.cy_px)))
    fail("cx_px", "principal point must be finite");
}

Intrinsics IntrinsicsOf(const CameraConfig& c) {
  ValidateCameraConfig(c);
  Intrinsics K;
  K.width_px = c.width_px;
  K.height_px = c.height_px;
  K.focal_px = c.focal_px;
  if (c.principal_point_centred) {
    K.cx_px = 0.5 * (c.width_px - 1);
    K.cy_px = 0.5 * (c.height_px - 1);
  } else {
    K.cx_px = c.cx_px;
    K.cy_px = c.cy_px;
  }
  return K;
}

Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Eigen::Matrix3d FrdFromCamera() {
  Eigen::Matrix3d A;
  // Columns: camera x (right), y (down), z (forward) expressed in FRD.
  A << 0, 0, 1,
       1, 0, 0,
       0, 1, 0;
  return A;
}

Eigen::Matrix3d MountRotation_BS(const CameraConfig& c) {
  const Eigen::Matrix3d R_BM = RotationFromRpy(c.mount_rpy_deg.x() * kDegToRad,
                                               c.mount_rpy_deg.y() * kDegToRad,
                                               c.mount_rpy_deg.z() * kDegToRad);
  return R_BM * FrdFromCamera();
}

CameraPose StrapdownPose(const CameraConfig& c, const Eigen::Quaterniond& q_WB,
                         const Eigen::Vector3d& p_WB_W) {
  const Eigen::Matrix3d R_WB = q_WB.normalized().toRotationMatrix();
  CameraPose pose;
  pose.R_WC = R_WB * MountRotation_BS(c);
  pose.p_WC_W = p_WB_W + R_WB * c.mount_offset_B_m;
  return pose;
}

double YawOf(const Eigen::Matrix3d& R_WB) { return std::atan2(R_WB(1, 0), R_WB(0, 0)); }

CameraPose GimbalPose(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& p_WB_W) {
  const double yaw = YawOf(q_WB.normalized().toRotationMatrix());
  CameraPose pose;
  pose.R_WC = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * FrdFromCamera();
  pose.p_WC_W = p_WB_W;
  return pose;
}

Eigen::Vector2d PixelToNormalised(const Intrinsics& K, const Eigen::Vector2d& px) {
  return {(px.x() - K.cx_px) / K.focal_px, (px.y() - K.cy_px) / K.focal_px};
}

Eigen::Vector2d NormalisedToPixel(const Intrinsics& K, const Eigen::Vector2d& p) {
  return {K.cx_px + K.focal_px * p.x(), K.cy_px + K.focal_px * p.y()};
}

bool RotatedPixel(const Intrinsics& K, const Eigen::Matrix3d& R_21, const Eigen::Vector2d& px,
                  Eigen::Vector2d* out) {
  const Eigen::Vector3d ray = R_21 * PixelToNormalised(K, px).homogeneous();
  if (!(ray.z() > std::sin(5.0 * M_PI / 180.0) * ray.norm())) return false;
  *out = NormalisedToPixel(K, ray.head<2>() / ray.z());
  return true;
}

bool InsideImage(const Intrinsics& K, const Eigen::Vector2d& px) {
  return px.x() >= -0.5 && px.x() < K.width_px - 0.5 && px.y() >= -0.5 &&
         px.y() < K.height_px - 0.5;
}

PointProjection ProjectPoint(const Intrinsics& K, const CameraPose& pose,
                             const Eigen::Vector3d& p_W) {
  PointProjection out;
  out.p_C_m = pose.R_WC.transpose() * (p_W - pose.p_WC_W);
  out.depth_m = out.p_C_m.z();
  out.in_front = out.depth_m > 0.0;
  if (!out.in_front) return out;
  out.p_bar = NormalisedImagePoint(out.p_C_m);
  out.pixel_px = NormalisedToPixel(K, out.p_bar);
  out.in_image = InsideImage(K, out.pixel_px);
  return out;
}

SphereImage ProjectSphere(const Intrinsics& K, const CameraPose& pose,
                          const Eigen::Vector3d& centre_W, double radius_m) {
  SphereImage out;
  const Eigen::Vector3d c = pose.R_WC.transpose() * (centre_W - pose.p_WC_W);
  out.depth_m = c.z();
  out.range_m = c.norm();
  if (!(c.z() > radius_m) || !(radius_m > 0.0)) return out;
  out.centre_projection_px = NormalisedToPixel(K, c.head<2>() / c.z());
  // Tangent cone d^T Q d = 0 with Q = (|c|^2 - r^2) I - c c^T; on the plane z = 1 the 2x2 block
  // M is positive definite (eigenvalues |c|^2 - r^2 and c_z^2 - r^2).
  const double k = c.squaredNorm() - radius_m * radius_m;
  const Eigen::Matrix3d Q = k * Eigen::Matrix3d::Identity() - c * c.transpose();
  const Eigen::Matrix2d M = Q.topLeftCorner<2, 2>();
  const Eigen::Vector2d b = Q.topRightCorner<2, 1>();
  const Eigen::Vector2d x0 = -M.ldlt().solve(b);
  const double s = -(Q(2, 2) + b.dot(x0));  // (x - x0)^T M (x - x0) = s
  if (!(s > 0.0)) return out;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(M);
  const Eigen::Vector2d lambda = eig.eigenvalues();  // ascending
  const double f = K.focal_px;
  const double a = std::sqrt(s / lambda(0)) * f;    // major (smallest eigenvalue)
  const double bb = std::sqrt(s / lambda(1)) * f;
  const Eigen::Vector2d major_dir = eig.eigenvectors().col(0);
  const Eigen::Matrix2d Minv = M.inverse();
  const double hw = std::sqrt(s * Minv(0, 0)) * f;
  const double hh = std::sqrt(s * Minv(1, 1)) * f;
  out.valid = true;
  out.centre_px = NormalisedToPixel(K, x0);
  out.semi_axes_px = {a, bb};
  out.angle_rad = std::atan2(major_dir.y(), major_dir.x());
  out.area_px2 = M_PI * a * bb;
  out.bbox_px = {out.centre_px.x() - hw, out.centre_px.y() - hh, out.centre_px.x() + hw,
                 out.centre_px.y() + hh};
  out.in_image = InsideImage(K, out.centre_px);
  return out;
}

PixelRect SphereScreenBounds(const Intrinsics& K, const CameraPose& pose,
                             const Eigen::Vector3d& centre_W, double radius_m, double near_m) {
  const Eigen::Vector3d c = pose.R_WC.transpose() * (centre_W - pose.p_WC_W);
  if (!(c.z() + radius_m >= near_m)) return {};
  const PixelRect image{0, 0, K.width_px, K.height_px};
  const SphereImage img = ProjectSphere(K, pose, centre_W, radius_m);
  if (!img.valid) return image;  // reaches the camera plane
  // Pixel centres in the box, plus 2 px either side.
  const double lo = -1e6, hi = 1e6;  // keep the casts in range
  PixelRect r;
  r.u0 = std::max(0, static_cast<int>(std::floor(std::clamp(img.bbox_px(0), lo, hi))) - 2);
  r.v0 = std::max(0, static_cast<int>(std::floor(std::clamp(img.bbox_px(1), lo, hi))) - 2);
  r.u1 = std::min(K.width_px, static_cast<int>(std::ceil(std::clamp(img.bbox_px(2), lo, hi))) + 3);
  r.v1 = std::min(K.height_px, static_cast<int>(std::ceil(std::clamp(img.bbox_px(3), lo, hi))) + 3);
  if (r.empty()) return {};
  return r;
}

}  // namespace isim::render
