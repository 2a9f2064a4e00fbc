// Strapdown → virtual gimbal image conversion (paper Eqs. convert1, convert2) and an exact mode.
//
// Roll and pitch of a camera frame. A camera frame has z along the optical axis, so "roll" and
// "pitch" are those of its FRD twin K (K_x = optical axis, K_y = camera x, K_z = camera y):
// R_WK = R_WC * FrdFromCamera()^T = Rz(ψ_s) Ry(θ_s) Rx(φ_s) (aerospace Z-Y-X). θ_s > 0 is the
// optical axis above the horizon, φ_s > 0 a clockwise image roll seen from behind the camera.
// With zero body roll/pitch and the default mount, (φ_s, θ_s) = (0, α).
//
// Paper mode: p̄1 = Rot(φ_s) p̄_s (convert1), p̄_x,g = p̄_x,1, p̄_y,g = tan(atan p̄_y,1 − θ_s)
// (convert2). It assumes the camera's heading ψ_s equals the vehicle yaw (true when body roll or
// mount pitch is zero) and drops the 1/(cos θ_s + p̄_y,1 sin θ_s) factor on x.
// Exact mode: d_G = R_GS (p̄_s, 1), p̄_g = (d_x/d_z, d_y/d_z), R_GS = R_WG^T R_WS.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "isim/render/camera.hpp"

namespace isim::render {

enum class ConversionMode { kPaper, kExact };

// "paper" or "exact"; throws InputError otherwise.
ConversionMode ParseConversionMode(const std::string& name);
const char* ConversionModeName(ConversionMode mode);

// Roll, pitch, yaw of a camera frame relative to NED, radians (definition above).
struct CameraAngles {
  double roll_rad = 0.0;   // φ_s
  double pitch_rad = 0.0;  // θ_s
  double yaw_rad = 0.0;    // ψ_s
};
CameraAngles CameraAnglesOf(const Eigen::Matrix3d& R_WC);

// Eqs. convert1-2.
Eigen::Vector2d StrapdownToGimbalPaper(const Eigen::Vector2d& p_bar_s, double roll_s_rad,
                                       double pitch_s_rad);

// Exact re-projection. Returns false (and leaves *p_bar_g unchanged) when the ray points
// behind the gimbal image plane (d_z <= 0).
bool StrapdownToGimbalExact(const Eigen::Vector2d& p_bar_s, const Eigen::Matrix3d& R_GS,
                            Eigen::Vector2d* p_bar_g);

// Everything a conversion used, for logging.
struct GimbalConversion {
  bool ok = false;                                   // false: behind the gimbal image plane
  Eigen::Vector2d p_bar_g = Eigen::Vector2d::Zero(); // normalised gimbal image coordinates
  CameraAngles strapdown_angles;                     // φ_s, θ_s, ψ_s used
  double vehicle_yaw_rad = 0.0;                      // heading of the gimbal frame
};

// Converts normalised strapdown coordinates to gimbal coordinates for body attitude q_WB and the
// mount in `camera`.
GimbalConversion ConvertToGimbal(const CameraConfig& camera, const Eigen::Quaterniond& q_WB,
                                 const Eigen::Vector2d& p_bar_s, ConversionMode mode);

}  // namespace isim::render
