// The policy interface: what an interception policy sees and what it commands, as plain
// structs, and the abstract Policy every built-in and plug-in policy implements.
//
// Frames (the paper's): the gimbal camera frame G is virtual — origin at the vehicle, level
// (zero roll and pitch in NED), heading = vehicle yaw; x right, y down, z forward. Image
// coordinates are normalised p̄ = pixels / f_oc, origin at the image centre, x right, y down.
// The runner rotates the action's gimbal-frame velocity into NED with the current yaw.
#pragma once

#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace isim::policy {

// Where a distance estimate c_z comes from.
enum class DistanceSource : int { kNone = 0, kTrue = 1, kFixed = 2, kBoxSize = 3 };

struct Observation {
  double t_s = 0.0;                 // time of this policy tick, s
  // Latest detection, converted into gimbal image coordinates.
  bool target_valid = false;        // a detection is available (not lost)
  double target_age_s = std::numeric_limits<double>::infinity();  // now - capture time, s
  Eigen::Vector2d p_bar = Eigen::Vector2d::Zero();     // normalised gimbal coordinates (-)
  Eigen::Vector2d p_px = Eigen::Vector2d::Zero();      // gimbal coordinates, pixels from centre
  Eigen::Vector2d box_size_px = Eigen::Vector2d::Zero();  // bounding box width, height, px
  double focal_px = 640.0;          // f_oc of the camera, px
  // Vehicle state, as the flight controller estimates it.
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // attitude body -> NED
  double yaw_rad = 0.0;
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();   // velocity, NED
  Eigen::Vector3d v_G_mps = Eigen::Vector3d::Zero();   // velocity in the gimbal frame (x r, y d, z f)
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero(); // body rates, FRD
  double forward_speed_cmd_mps = 0.0;  // the commanded speed along the gimbal z axis (ramp)
  // Distance to the target along the gimbal z axis, if an estimate is configured.
  double c_z_m = std::numeric_limits<double>::quiet_NaN();
  DistanceSource c_z_source = DistanceSource::kNone;
};

struct Action {
  Eigen::Vector3d v_G_mps = Eigen::Vector3d::Zero();  // velocity command in the gimbal frame
  double yaw_rate_radps = 0.0;                        // ω_y: about the gimbal y (down) axis
};

class Policy {
 public:
  virtual ~Policy() = default;
  // Called once before a run; `seed` drives anything random in the policy.
  virtual void Reset(std::uint64_t seed) = 0;
  // One policy tick. May throw; the runner ends the run with reason `policy_error`.
  virtual Action Act(const Observation& obs) = 0;
  virtual std::string name() const = 0;
};

// Rotations between the gimbal frame and NED for heading `yaw_rad`.
Eigen::Matrix3d R_WG(double yaw_rad);
inline Eigen::Vector3d GimbalToNed(double yaw_rad, const Eigen::Vector3d& v_G) { return R_WG(yaw_rad) * v_G; }
inline Eigen::Vector3d NedToGimbal(double yaw_rad, const Eigen::Vector3d& v_W) {
  return R_WG(yaw_rad).transpose() * v_W;
}

}  // namespace isim::policy
