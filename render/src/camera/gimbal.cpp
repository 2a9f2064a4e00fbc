#include "isim/render/gimbal.hpp"

#include <cmath>

#include "isim/base/errors.hpp"

namespace isim::render {

ConversionMode ParseConversionMode(const std::string& name) {
  if (name == "paper") return ConversionMode::kPaper;
  if (name == "exact") return ConversionMode::kExact;
  throw InputError("conversion: expected 'paper' or 'exact', got '" + name + "'");
}

const char* ConversionModeName(ConversionMode mode) {
  return mode == ConversionMode::kPaper ? "paper" : "exact";
}

CameraAngles CameraAnglesOf(const Eigen::Matrix3d& R_WC) {
  const Eigen::Vector3d rpy = RpyFromRotation(R_WC * FrdFromCamera().transpose());
  return {rpy.x(), rpy.y(), rpy.z()};
}

Eigen::Vector2d StrapdownToGimbalPaper(const Eigen::Vector2d& p_bar_s, double roll_s,
                                       double pitch_s) {
  // Eq. convert1: undo the camera roll about the optical axis.
  const double c = std::cos(roll_s), s = std::sin(roll_s);
  const double x1 = p_bar_s.x() * c - p_bar_s.y() * s;
  const double y1 = p_bar_s.x() * s + p_bar_s.y() * c;
  // Eq. convert2: undo the camera pitch.
  return {x1, std::tan(std::atan(y1) - pitch_s)};
}

bool StrapdownToGimbalExact(const Eigen::Vector2d& p_bar_s, const Eigen::Matrix3d& R_GS,
                            Eigen::Vector2d* p_bar_g) {
  const Eigen::Vector3d d = R_GS * Eigen::Vector3d(p_bar_s.x(), p_bar_s.y(), 1.0);
  if (!(d.z() > 0.0)) return false;
  *p_bar_g = d.head<2>() / d.z();
  return true;
}

GimbalConversion ConvertToGimbal(const CameraConfig& camera, const Eigen::Quaterniond& q_WB,
                                 const Eigen::Vector2d& p_bar_s, ConversionMode mode) {
  GimbalConversion out;
  const CameraPose S = StrapdownPose(camera, q_WB, Eigen::Vector3d::Zero());
  const CameraPose G = GimbalPose(q_WB, Eigen::Vector3d::Zero());
  out.strapdown_angles = CameraAnglesOf(S.R_WC);
  out.vehicle_yaw_rad = YawOf(q_WB.normalized().toRotationMatrix());
  if (mode == ConversionMode::kPaper) {
    const double y1_angle = std::atan(p_bar_s.x() * std::sin(out.strapdown_angles.roll_rad) +
                                      p_bar_s.y() * std::cos(out.strapdown_angles.roll_rad));
    // tan() blows up when the converted ray is at or past ±90° from the gimbal axis.
    if (std::abs(y1_angle - out.strapdown_angles.pitch_rad) >= M_PI / 2) return out;
    out.p_bar_g = StrapdownToGimbalPaper(p_bar_s, out.strapdown_angles.roll_rad,
                                         out.strapdown_angles.pitch_rad);
    out.ok = true;
  } else {
    out.ok = StrapdownToGimbalExact(p_bar_s, G.R_WC.transpose() * S.R_WC, &out.p_bar_g);
  }
  return out;
}

}  // namespace isim::render
