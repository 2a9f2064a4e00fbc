// The PX4-like multicopter control cascade as a pure library (no I/O, no clock):
// offboard velocity setpoint (NED) + yaw-rate setpoint -> velocity PID -> thrust vector and
// attitude setpoint -> quaternion attitude P -> rate PID -> quad-X allocation -> rotor
// commands in [0, 1]. See shared/specs/px4-control.md; frames: world NED, body FRD,
// quaternion q_WB rotates body vectors into NED (Hamilton, [w, x, y, z]).
//
// The caller (sim::Runner) decides when each loop runs and passes its dt; each loop reads the
// latest output of the loop above it.
#pragma once

#include <array>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "isim/control/px4_params.hpp"

namespace isim::control {

// What the flight controller knows of the vehicle (the simulator feeds truth).
struct VehicleEstimate {
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Zero();    // velocity in NED
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // attitude body -> NED
  Eigen::Vector3d w_B_radps = Eigen::Vector3d::Zero();  // body rates (FRD)
  bool landed = false;                                  // on the ground: freeze integrators
};

// Offboard setpoint. A NaN component means "not set" (PX4 convention).
struct OffboardSetpoint {
  Eigen::Vector3d v_W_mps = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double yaw_rate_radps = std::numeric_limits<double>::quiet_NaN();  // NaN: 0 feed-forward
  double yaw_rad = std::numeric_limits<double>::quiet_NaN();         // NaN: hold/latch
};

// Output of the velocity loop.
struct AttitudeSetpoint {
  Eigen::Quaterniond q_d = Eigen::Quaterniond::Identity();   // desired attitude body -> NED
  Eigen::Vector3d thrust_W = Eigen::Vector3d::Zero();        // normalised thrust vector, NED
  double thrust_norm = 0.0;                                  // |thrust_W| in [0, 1]
  double yaw_rate_ff_radps = 0.0;                            // yaw-rate feed-forward
};

// Output of the allocator for one rate tick.
struct MixerOutput {
  std::array<double, 4> u{};              // rotor commands in [0, 1], PX4 quad-X order
  std::array<bool, 3> saturated_pos{};    // torque axis saturated in + direction
  std::array<bool, 3> saturated_neg{};    // torque axis saturated in - direction
};

// The loops' nominal periods. As in PX4, the filters' coefficients are set once from them (PX4
// sets them from the sample rate when parameters change), not from each call's dt.
struct LoopPeriods {
  double velocity_s = 0.01;       // velocity loop (s)
  double rate_s = 1.0 / 800.0;    // rate loop + allocation (s)
};

class Px4Cascade {
 public:
  // Throws isim::InputError if params are non-finite or inconsistent (e.g. THR_MIN >= THR_MAX).
  explicit Px4Cascade(const Px4Params& params, const LoopPeriods& nominal = {});

  // Clears integrators, filters and latched yaw, and the outputs (setpoint kept).
  void Reset();

  // Offboard setpoint; sanitised inside (horizontal speed clip, vertical clamp, NaN handling).
  void SetOffboardSetpoint(const OffboardSetpoint& sp);

  // Velocity loop (PX4 PositionControl + thrustToAttitude). dt is clamped to [0.002, 0.04]
  // (NaN dt -> 0.002). NaN velocity components give no error on that axis; the velocity
  // integral is frozen while est.landed. Yaw: the setpoint's yaw if finite, else the current
  // yaw at every run (PX4: `_yaw_sp = PX4_ISFINITE(_yaw_sp) ? _yaw_sp : _yaw`), with the
  // yaw-rate setpoint as feed-forward (0 if unset). The D term's velocity derivative is the
  // difference quotient low-passed at MPC_VELD_LP with the coefficient of the nominal period;
  // the previous velocity starts at 0 (PX4's AlphaFilter state), and a NaN sample resets it.
  void UpdateVelocity(const VehicleEstimate& est, double dt_s);
  // Attitude loop (AttitudeControl). Uses the latest attitude setpoint. A non-finite or zero
  // attitude estimate gives a zero rate setpoint.
  void UpdateAttitude(const VehicleEstimate& est);
  // Rate loop + allocation. Returns rotor commands. dt is clamped to [1.25e-4, 0.02] (PX4
  // mc_rate_control; NaN dt -> 1.25e-4). Gyro (IMU_GYRO_CUTOFF), gyro derivative
  // (IMU_DGYRO_CUTOFF) and yaw torque (MC_YAW_TQ_CUTOFF) low-passes are first order. The rate
  // integral uses the previous tick's saturation flags and is frozen while est.landed. The
  // filters' coefficients are those of the nominal rate period.
  const MixerOutput& UpdateRate(const VehicleEstimate& est, double dt_s);

  // Latest internals, for logging and tests.
  const AttitudeSetpoint& attitude_setpoint() const { return att_sp_; }
  const Eigen::Vector3d& rate_setpoint() const { return rate_sp_; }
  const Eigen::Vector3d& torque_setpoint() const { return torque_sp_; }  // normalised
  const Eigen::Vector3d& velocity_integral() const { return vel_int_; }
  const Eigen::Vector3d& rate_integral() const { return rate_int_; }
  const Eigen::Vector3d& acceleration_setpoint() const { return acc_sp_; }
  const OffboardSetpoint& offboard_setpoint() const { return sp_; }  // after sanitising
  const MixerOutput& mixer_output() const { return mix_; }
  const Px4Params& params() const { return p_; }
  // Filtered velocity derivative used by the velocity D term (m/s^2, NED).
  const Eigen::Vector3d& velocity_derivative() const { return vel_dot_f_; }
  // Gyro after the IMU_GYRO_CUTOFF low-pass (rad/s, FRD).
  const Eigen::Vector3d& filtered_rates() const { return gyro_f_; }
  // Filtered angular acceleration used by the rate D term (rad/s^2, FRD).
  const Eigen::Vector3d& angular_acceleration() const { return ang_acc_f_; }
  // Yaw used for the attitude setpoint on the latest velocity tick (rad, NED).
  double yaw_setpoint_used() const { return yaw_sp_used_; }

 private:
  Px4Params p_;
  OffboardSetpoint sp_;
  AttitudeSetpoint att_sp_;
  Eigen::Vector3d vel_int_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_sp_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_int_ = Eigen::Vector3d::Zero();
  MixerOutput mix_;

  // Gains and limits derived once from p_ (SI units: rad, rad/s).
  Eigen::Vector3d kv_, ki_, kd_;            // velocity PID gains (xy, xy, z)
  double thr_hover_ = 0.5;                  // hover thrust, clamped to [0.05, 0.9]
  double thr_min_ = 0.12, thr_max_ = 1.0;   // collective thrust limits (normalised)
  double tilt_max_rad_ = 0.0;               // MPC_TILTMAX_AIR (rad)
  Eigen::Vector3d att_k_;                   // attitude P gain, yaw divided by the weight (1/s)
  double yaw_w_ = 0.4;                      // MC_YAW_WEIGHT clamped to [0, 1]
  Eigen::Vector3d rate_max_;                // rate setpoint limits (rad/s)
  Eigen::Vector3d rate_p_, rate_i_, rate_d_, rate_ff_;  // rate PID gains incl. MC_*RATE_K
  Eigen::Vector3d rate_int_lim_;            // rate integral limits (normalised torque)

  // Velocity-loop filter state.
  Eigen::Vector3d vel_prev_ = Eigen::Vector3d::Zero();   // last finite velocity (m/s)
  Eigen::Vector3d vel_dot_f_ = Eigen::Vector3d::Zero();  // filtered dv/dt (m/s^2)
  double yaw_sp_used_ = 0.0;          // rad

  // Filter coefficients of the nominal periods (LowPassAlpha).
  double a_veld_ = 1.0, a_gyro_ = 1.0, a_dgyro_ = 1.0, a_yaw_tq_ = 1.0;

  // Rate-loop filter state.
  Eigen::Vector3d gyro_f_ = Eigen::Vector3d::Zero();     // filtered gyro (rad/s)
  std::array<bool, 3> gyro_valid_{};                      // gyro_f_ initialised per axis
  Eigen::Vector3d ang_acc_f_ = Eigen::Vector3d::Zero();  // filtered d(gyro_f)/dt (rad/s^2)
  double yaw_torque_f_ = 0.0;                             // low-passed yaw torque (normalised)
};

// Building blocks, exposed for unit tests (each is pure).
namespace detail {
// PX4 ControlMath::limitTilt: limit the angle between unit vectors body_unit and world_unit to
// max_tilt_rad, keeping the tilt direction. The velocity loop passes the desired body z axis
// (FRD, pointing down: normalize(-a_x, -a_y, g)) and world_unit = (0, 0, 1).
Eigen::Vector3d LimitTilt(const Eigen::Vector3d& body_unit, const Eigen::Vector3d& world_unit,
                          double max_tilt_rad);
// PX4 ControlMath::bodyzToAttitude / thrustToAttitude: attitude whose body z is
// -thrust_W/|thrust_W| (level if |thrust_W| ~ 0) with heading yaw_sp_rad (NaN -> 0), canonical.
Eigen::Quaterniond ThrustToAttitude(const Eigen::Vector3d& thrust_W, double yaw_sp_rad);
// Quad-X sequential desaturation (MC_AIRMODE 0). Non-finite inputs are treated as 0.
// Saturation flags as PX4's control allocator and mc_rate_control derive them: the unallocated
// torque (requested - QuadXAchieved(u)); when its squared norm is at least 1e-6 (the torque
// setpoint is not achieved), axis a is saturated positively if its unallocated torque exceeds
// FLT_EPSILON and negatively if it is below -FLT_EPSILON.
MixerOutput MixQuadX(double thrust_norm, const Eigen::Vector3d& torque_norm);

// Mix matrix of spec section 5: u = QuadXMixMatrix() * (T, tau_x, tau_y, tau_z).
Eigen::Matrix4d QuadXMixMatrix();
// Inverse of the mix: (T, tau_x, tau_y, tau_z) produced by rotor commands u.
Eigen::Vector4d QuadXAchieved(const std::array<double, 4>& u);
// Canonical quaternion: first component with |c| > 1e-12 made positive.
Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q);
// Shortest-arc rotation taking unit vector src onto unit vector dst (PX4 Quaternion(v1, v2)).
Eigen::Quaterniond ShortestArc(const Eigen::Vector3d& src, const Eigen::Vector3d& dst);
// Yaw (ZYX Euler, rad in (-pi, pi]) of a body -> NED attitude.
double YawOf(const Eigen::Quaterniond& q_WB);
// First-order low-pass coefficient: y += alpha * (x - y), alpha = dt / (dt + 1 / (2 pi fc)).
double LowPassAlpha(double dt_s, double cutoff_hz);
}  // namespace detail

}  // namespace isim::control
