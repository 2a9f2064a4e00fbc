// The PX4-like cascade: velocity PID (PositionControl), thrustToAttitude, attitude P
// (AttitudeControl), rate PID (RateControl + mc_rate_control filters) and quad-X allocation.
// Spec: shared/specs/px4-control.md, sections 2-5.
#include "isim/control/px4_cascade.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "isim/base/errors.hpp"
#include "isim/base/units.hpp"

namespace isim::control {
namespace {

constexpr double kG = 9.80665;                 // standard gravity (m/s^2)
constexpr double kVelDtMin = 0.002, kVelDtMax = 0.04;      // velocity-loop dt clamp (s)
constexpr double kRateDtMin = 1.25e-4, kRateDtMax = 0.02;  // rate-loop dt clamp (s)
constexpr double kRateIntErrRef = 400.0 * kDegToRad;       // I-gain attenuation scale (rad/s)

bool IsFinite(double x) { return std::isfinite(x); }

// dt clamp that also maps NaN to the lower bound (std::clamp would pass NaN through).
double ClampDt(double dt, double lo, double hi) {
  if (!(dt >= lo)) return lo;
  return std::min(dt, hi);
}

double WrapPi(double a) {
  return std::remainder(a, 2.0 * kPi);
}

// Every parameter must be finite; the thrust range must be non-empty.
void ValidateParams(const Px4Params& p) {
  struct Check {
    const char* name;
    double value;
  };
  const Check all[] = {
      {"MPC_XY_VEL_P_ACC", p.MPC_XY_VEL_P_ACC}, {"MPC_XY_VEL_I_ACC", p.MPC_XY_VEL_I_ACC},
      {"MPC_XY_VEL_D_ACC", p.MPC_XY_VEL_D_ACC}, {"MPC_Z_VEL_P_ACC", p.MPC_Z_VEL_P_ACC},
      {"MPC_Z_VEL_I_ACC", p.MPC_Z_VEL_I_ACC},   {"MPC_Z_VEL_D_ACC", p.MPC_Z_VEL_D_ACC},
      {"MPC_THR_HOVER", p.MPC_THR_HOVER},       {"MPC_THR_MIN", p.MPC_THR_MIN},
      {"MPC_THR_MAX", p.MPC_THR_MAX},           {"MPC_THR_XY_MARG", p.MPC_THR_XY_MARG},
      {"MPC_TILTMAX_AIR", p.MPC_TILTMAX_AIR},   {"MPC_XY_VEL_MAX", p.MPC_XY_VEL_MAX},
      {"MPC_Z_VEL_MAX_UP", p.MPC_Z_VEL_MAX_UP}, {"MPC_Z_VEL_MAX_DN", p.MPC_Z_VEL_MAX_DN},
      {"MPC_VELD_LP", p.MPC_VELD_LP},           {"MC_ROLL_P", p.MC_ROLL_P},
      {"MC_PITCH_P", p.MC_PITCH_P},             {"MC_YAW_P", p.MC_YAW_P},
      {"MC_YAW_WEIGHT", p.MC_YAW_WEIGHT},       {"MC_ROLLRATE_MAX", p.MC_ROLLRATE_MAX},
      {"MC_PITCHRATE_MAX", p.MC_PITCHRATE_MAX}, {"MC_YAWRATE_MAX", p.MC_YAWRATE_MAX},
      {"MC_ROLLRATE_P", p.MC_ROLLRATE_P},       {"MC_ROLLRATE_I", p.MC_ROLLRATE_I},
      {"MC_ROLLRATE_D", p.MC_ROLLRATE_D},       {"MC_ROLLRATE_FF", p.MC_ROLLRATE_FF},
      {"MC_ROLLRATE_K", p.MC_ROLLRATE_K},       {"MC_RR_INT_LIM", p.MC_RR_INT_LIM},
      {"MC_PITCHRATE_P", p.MC_PITCHRATE_P},     {"MC_PITCHRATE_I", p.MC_PITCHRATE_I},
      {"MC_PITCHRATE_D", p.MC_PITCHRATE_D},     {"MC_PITCHRATE_FF", p.MC_PITCHRATE_FF},
      {"MC_PITCHRATE_K", p.MC_PITCHRATE_K},     {"MC_PR_INT_LIM", p.MC_PR_INT_LIM},
      {"MC_YAWRATE_P", p.MC_YAWRATE_P},         {"MC_YAWRATE_I", p.MC_YAWRATE_I},
      {"MC_YAWRATE_D", p.MC_YAWRATE_D},         {"MC_YAWRATE_FF", p.MC_YAWRATE_FF},
      {"MC_YAWRATE_K", p.MC_YAWRATE_K},         {"MC_YR_INT_LIM", p.MC_YR_INT_LIM},
      {"MC_YAW_TQ_CUTOFF", p.MC_YAW_TQ_CUTOFF}, {"IMU_GYRO_CUTOFF", p.IMU_GYRO_CUTOFF},
      {"IMU_DGYRO_CUTOFF", p.IMU_DGYRO_CUTOFF},
  };
  for (const Check& c : all) {
    if (!std::isfinite(c.value)) {
      throw InputError(std::string("Px4Params: ") + c.name + " is not finite");
    }
  }
  if (!(p.MPC_XY_VEL_P_ACC > 0.0)) throw InputError("Px4Params: MPC_XY_VEL_P_ACC must be > 0");
  if (!(p.MPC_THR_MAX > 0.0 && p.MPC_THR_MAX <= 1.0)) {
    throw InputError("Px4Params: MPC_THR_MAX must be in (0, 1]");
  }
  if (!(std::max(p.MPC_THR_MIN, 1e-3) < p.MPC_THR_MAX)) {
    throw InputError("Px4Params: MPC_THR_MIN must be below MPC_THR_MAX");
  }
  if (!(p.MPC_TILTMAX_AIR >= 0.0 && p.MPC_TILTMAX_AIR < 90.0)) {
    throw InputError("Px4Params: MPC_TILTMAX_AIR must be in [0, 90) deg");
  }
  if (!(p.MPC_XY_VEL_MAX > 0.0 && p.MPC_Z_VEL_MAX_UP > 0.0 && p.MPC_Z_VEL_MAX_DN > 0.0)) {
    throw InputError("Px4Params: MPC_XY_VEL_MAX, MPC_Z_VEL_MAX_UP/DN must be > 0");
  }
}

}  // namespace

Px4Cascade::Px4Cascade(const Px4Params& params, const LoopPeriods& nominal) : p_(params) {
  ValidateParams(p_);
  if (!(nominal.velocity_s > 0 && nominal.rate_s > 0))
    throw InputError("Px4Cascade: the nominal loop periods must be > 0");
  a_veld_ = detail::LowPassAlpha(ClampDt(nominal.velocity_s, kVelDtMin, kVelDtMax), p_.MPC_VELD_LP);
  const double dt_rate = ClampDt(nominal.rate_s, kRateDtMin, kRateDtMax);
  a_gyro_ = detail::LowPassAlpha(dt_rate, p_.IMU_GYRO_CUTOFF);
  a_dgyro_ = detail::LowPassAlpha(dt_rate, p_.IMU_DGYRO_CUTOFF);
  a_yaw_tq_ = detail::LowPassAlpha(dt_rate, p_.MC_YAW_TQ_CUTOFF);
  // Velocity PID: the same gain on x and y.
  kv_ = Eigen::Vector3d(p_.MPC_XY_VEL_P_ACC, p_.MPC_XY_VEL_P_ACC, p_.MPC_Z_VEL_P_ACC);
  ki_ = Eigen::Vector3d(p_.MPC_XY_VEL_I_ACC, p_.MPC_XY_VEL_I_ACC, p_.MPC_Z_VEL_I_ACC);
  kd_ = Eigen::Vector3d(p_.MPC_XY_VEL_D_ACC, p_.MPC_XY_VEL_D_ACC, p_.MPC_Z_VEL_D_ACC);
  thr_hover_ = std::clamp(p_.MPC_THR_HOVER, 0.05, 0.9);
  thr_min_ = std::max(p_.MPC_THR_MIN, 1e-3);
  thr_max_ = p_.MPC_THR_MAX;
  tilt_max_rad_ = p_.MPC_TILTMAX_AIR * kDegToRad;
  // Attitude P: the yaw gain is divided by the weight to undo the weight's output scaling
  // (PX4 AttitudeControl::setProportionalGain; skipped for a vanishing weight).
  yaw_w_ = std::clamp(p_.MC_YAW_WEIGHT, 0.0, 1.0);
  att_k_ = Eigen::Vector3d(p_.MC_ROLL_P, p_.MC_PITCH_P, p_.MC_YAW_P);
  if (yaw_w_ > 1e-4) att_k_.z() /= yaw_w_;
  rate_max_ = kDegToRad *
              Eigen::Vector3d(p_.MC_ROLLRATE_MAX, p_.MC_PITCHRATE_MAX, p_.MC_YAWRATE_MAX);
  // Rate PID: P, I, D scaled by MC_*RATE_K; FF not scaled (PX4 mc_rate_control).
  const Eigen::Vector3d k(p_.MC_ROLLRATE_K, p_.MC_PITCHRATE_K, p_.MC_YAWRATE_K);
  rate_p_ = k.cwiseProduct(Eigen::Vector3d(p_.MC_ROLLRATE_P, p_.MC_PITCHRATE_P, p_.MC_YAWRATE_P));
  rate_i_ = k.cwiseProduct(Eigen::Vector3d(p_.MC_ROLLRATE_I, p_.MC_PITCHRATE_I, p_.MC_YAWRATE_I));
  rate_d_ = k.cwiseProduct(Eigen::Vector3d(p_.MC_ROLLRATE_D, p_.MC_PITCHRATE_D, p_.MC_YAWRATE_D));
  rate_ff_ = Eigen::Vector3d(p_.MC_ROLLRATE_FF, p_.MC_PITCHRATE_FF, p_.MC_YAWRATE_FF);
  rate_int_lim_ = Eigen::Vector3d(p_.MC_RR_INT_LIM, p_.MC_PR_INT_LIM, p_.MC_YR_INT_LIM);
  Reset();
}

void Px4Cascade::Reset() {
  att_sp_ = AttitudeSetpoint{};
  vel_int_.setZero();
  acc_sp_.setZero();
  rate_sp_.setZero();
  torque_sp_.setZero();
  rate_int_.setZero();
  mix_ = MixerOutput{};
  vel_prev_.setZero();
  vel_dot_f_.setZero();
  yaw_sp_used_ = 0.0;
  gyro_f_.setZero();
  gyro_valid_ = {false, false, false};
  ang_acc_f_.setZero();
  yaw_torque_f_ = 0.0;
}

void Px4Cascade::SetOffboardSetpoint(const OffboardSetpoint& sp) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  OffboardSetpoint s;
  // Horizontal: clip the speed to MPC_XY_VEL_MAX keeping the direction; an infinite
  // component dominates the direction (finite ones become 0), then the same clip applies.
  const double vmax = p_.MPC_XY_VEL_MAX;
  double vx = sp.v_W_mps.x();
  double vy = sp.v_W_mps.y();
  if (std::isinf(vx) || std::isinf(vy)) {
    const auto dir = [](double c) { return std::isinf(c) ? std::copysign(1.0, c) : 0.0; };
    vx = std::isnan(vx) ? kNaN : dir(vx) * vmax;
    vy = std::isnan(vy) ? kNaN : dir(vy) * vmax;
  }
  const double vxy = std::hypot(IsFinite(vx) ? vx : 0.0, IsFinite(vy) ? vy : 0.0);
  if (vxy > vmax) {
    const double scale = vmax / vxy;
    if (IsFinite(vx)) vx *= scale;
    if (IsFinite(vy)) vy *= scale;
  }
  // Vertical (NED, down positive): climb limited by MAX_UP, descent by MAX_DN.
  const double vz = std::isnan(sp.v_W_mps.z())
                        ? kNaN
                        : std::clamp(sp.v_W_mps.z(), -p_.MPC_Z_VEL_MAX_UP, p_.MPC_Z_VEL_MAX_DN);
  s.v_W_mps = Eigen::Vector3d(vx, vy, vz);
  // Yaw and yaw rate: anything non-finite means "not set".
  s.yaw_rad = IsFinite(sp.yaw_rad) ? WrapPi(sp.yaw_rad) : kNaN;
  s.yaw_rate_radps = IsFinite(sp.yaw_rate_radps) ? sp.yaw_rate_radps : kNaN;
  sp_ = s;
}

void Px4Cascade::UpdateVelocity(const VehicleEstimate& est, double dt_s) {
  const double dt = ClampDt(dt_s, kVelDtMin, kVelDtMax);

  // Measured velocity derivative for the D term (PX4 MulticopterPositionControl): difference
  // quotient of successive estimates, low-passed at MPC_VELD_LP with the nominal-period
  // coefficient. The previous velocity starts at 0; a NaN sample zeroes that axis' derivative
  // and resets its previous velocity to 0.
  for (int i = 0; i < 3; ++i) {
    const double v = est.v_W_mps[i];
    if (!IsFinite(v)) {
      vel_prev_[i] = 0.0;
      vel_dot_f_[i] = 0.0;
      continue;
    }
    vel_dot_f_[i] += a_veld_ * ((v - vel_prev_[i]) / dt - vel_dot_f_[i]);
    vel_prev_[i] = v;
  }

  // Yaw for the attitude setpoint: the setpoint if given, else the current yaw (every run).
  const bool yaw_rate_set = IsFinite(sp_.yaw_rate_radps);
  double yaw_sp;
  if (IsFinite(sp_.yaw_rad)) {
    yaw_sp = sp_.yaw_rad;
  } else {
    const Eigen::Quaterniond& q = est.q_WB;
    const double yaw_now = (q.coeffs().allFinite() && q.norm() > 1e-6) ? detail::YawOf(q.normalized()) : yaw_sp_used_;
    yaw_sp = IsFinite(yaw_now) ? yaw_now : 0.0;
  }
  yaw_sp_used_ = yaw_sp;

  Eigen::Vector3d thr;
  const bool any_vel_set = sp_.v_W_mps.array().isFinite().any();
  if (!any_vel_set) {
    // No velocity setpoint at all: level attitude at hover thrust, integrators untouched.
    thr = Eigen::Vector3d(0.0, 0.0, -thr_hover_);
    acc_sp_.setZero();
  } else {
    // 1. Vertical integral bounded to +-g.
    vel_int_.z() = std::clamp(vel_int_.z(), -kG, kG);

    // 2. PID on the velocity error; an unset setpoint or unknown velocity gives no error.
    Eigen::Vector3d e = sp_.v_W_mps - est.v_W_mps;
    for (int i = 0; i < 3; ++i) {
      if (!IsFinite(e[i])) e[i] = 0.0;
    }
    const Eigen::Vector3d a_sp = kv_.cwiseProduct(e) + vel_int_ - kd_.cwiseProduct(vel_dot_f_);

    // 3. Acceleration -> desired body z (FRD, down) with tilt limit -> collective thrust.
    double fz = -kG;
    if (p_.MPC_ACC_DECOUPLE == 0) fz += a_sp.z();
    Eigen::Vector3d b(-a_sp.x(), -a_sp.y(), -fz);
    b = b.squaredNorm() > 1e-24 ? b.normalized() : Eigen::Vector3d::UnitZ();
    b = detail::LimitTilt(b, Eigen::Vector3d::UnitZ(), tilt_max_rad_);
    const double thr_ned_z = a_sp.z() * thr_hover_ / kG - thr_hover_;
    const double collective = std::min(thr_ned_z / b.z(), -thr_min_);
    thr = b * collective;

    // 4. Vertical anti-windup: no integration further into a thrust limit.
    if ((thr.z() >= -thr_min_ && e.z() >= 0.0) || (thr.z() <= -thr_max_ && e.z() <= 0.0)) {
      e.z() = 0.0;
    }

    // 5. Vertical priority, keeping a horizontal margin of MPC_THR_XY_MARG.
    const double thr_max_sq = thr_max_ * thr_max_;
    const double xy_norm = thr.head<2>().norm();
    const double h = std::min(xy_norm, p_.MPC_THR_XY_MARG);
    thr.z() = std::max(thr.z(), -std::sqrt(std::max(0.0, thr_max_sq - h * h)));
    const double r = std::sqrt(std::max(0.0, thr_max_sq - thr.z() * thr.z()));
    if (xy_norm > r) thr.head<2>() *= r / xy_norm;

    // 6. Horizontal tracking anti-windup (Rundqwist 1990) when the produced horizontal
    // acceleration falls short of the demand.
    const Eigen::Vector2d a_prod = thr.head<2>() * (kG / thr_hover_);
    const Eigen::Vector2d a_xy = a_sp.head<2>();
    if (a_xy.squaredNorm() > a_prod.squaredNorm()) {
      e.head<2>() -= (2.0 / kv_.x()) * (a_xy - a_prod);
    }

    // 7. Integrate (frozen on the ground; a non-finite result is never stored).
    for (int i = 0; i < 3; ++i) {
      if (!IsFinite(e[i])) e[i] = 0.0;
    }
    if (!est.landed) {
      const Eigen::Vector3d next = vel_int_ + ki_.cwiseProduct(e) * dt;
      if (next.allFinite()) vel_int_ = next;
    }
    acc_sp_ = a_sp;
  }

  // Attitude setpoint from the thrust vector and yaw.
  att_sp_.thrust_W = thr;
  att_sp_.thrust_norm = std::min(thr.norm(), 1.0);
  att_sp_.q_d = detail::ThrustToAttitude(thr, yaw_sp);
  att_sp_.yaw_rate_ff_radps = yaw_rate_set ? sp_.yaw_rate_radps : 0.0;
}

void Px4Cascade::UpdateAttitude(const VehicleEstimate& est) {
  // Without a usable attitude there is nothing to control against: command zero rates.
  if (!est.q_WB.coeffs().allFinite() || est.q_WB.norm() < 1e-6) {
    rate_sp_.setZero();
    return;
  }
  const Eigen::Quaterniond q = est.q_WB.normalized();
  const Eigen::Quaterniond qd = att_sp_.q_d.normalized();

  // Reduced setpoint: rotate the current thrust axis onto the desired one (roll/pitch only);
  // when the axes are opposite the full setpoint is used instead.
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = qd * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond q_red = detail::ShortestArc(e_z, e_z_d);
  if (std::abs(q_red.x()) > 1.0 - 1e-5 || std::abs(q_red.y()) > 1.0 - 1e-5) {
    q_red = qd;
  } else {
    q_red = q_red * q;
  }

  // Blend in only the fraction MC_YAW_WEIGHT of the remaining yaw rotation.
  Eigen::Quaterniond q_mix = detail::Canonical(q_red.inverse() * qd);
  const double mw = std::clamp(q_mix.w(), -1.0, 1.0);
  const double mz = std::clamp(q_mix.z(), -1.0, 1.0);
  const Eigen::Quaterniond q_yaw(std::cos(yaw_w_ * std::acos(mw)), 0.0, 0.0,
                                 std::sin(yaw_w_ * std::asin(mz)));
  const Eigen::Quaterniond qd_mixed = q_red * q_yaw;

  // Error = 2 sin(angle/2) * axis of the rotation from q to the blended setpoint, body frame.
  const Eigen::Quaterniond qe = detail::Canonical(q.inverse() * qd_mixed);
  const Eigen::Vector3d e = 2.0 * qe.vec();

  // P law + world-z yaw-rate feed-forward expressed in body, clamped per axis.
  Eigen::Vector3d rate = att_k_.cwiseProduct(e);
  const double ff = att_sp_.yaw_rate_ff_radps;
  if (IsFinite(ff)) rate += (q.inverse() * Eigen::Vector3d::UnitZ()) * ff;
  for (int i = 0; i < 3; ++i) {
    rate[i] = IsFinite(rate[i]) ? std::clamp(rate[i], -rate_max_[i], rate_max_[i]) : 0.0;
  }
  rate_sp_ = rate;
}

const MixerOutput& Px4Cascade::UpdateRate(const VehicleEstimate& est, double dt_s) {
  const double dt = ClampDt(dt_s, kRateDtMin, kRateDtMax);

  // Gyro low-pass (IMU_GYRO_CUTOFF) and the low-passed derivative of the filtered gyro
  // (IMU_DGYRO_CUTOFF). First sample initialises the filter with zero derivative; a NaN
  // sample holds the filter and zeroes that axis' derivative.
  const double a_gyro = a_gyro_, a_dgyro = a_dgyro_;
  std::array<bool, 3> fresh{};
  for (int i = 0; i < 3; ++i) {
    const double w = est.w_B_radps[i];
    if (!IsFinite(w)) {
      ang_acc_f_[i] = 0.0;
      continue;
    }
    fresh[i] = true;
    if (!gyro_valid_[i]) {
      gyro_f_[i] = w;
      ang_acc_f_[i] = 0.0;
      gyro_valid_[i] = true;
      continue;
    }
    const double prev = gyro_f_[i];
    gyro_f_[i] += a_gyro * (w - gyro_f_[i]);
    ang_acc_f_[i] += a_dgyro * ((gyro_f_[i] - prev) / dt - ang_acc_f_[i]);
  }

  // PID with feed-forward; an axis without a fresh gyro sample gets no P/I error.
  Eigen::Vector3d err = rate_sp_ - gyro_f_;
  for (int i = 0; i < 3; ++i) {
    if (!fresh[i] || !IsFinite(err[i])) err[i] = 0.0;
  }
  Eigen::Vector3d torque = rate_p_.cwiseProduct(err) + rate_int_ -
                           rate_d_.cwiseProduct(ang_acc_f_) + rate_ff_.cwiseProduct(rate_sp_);

  // Integrator (not on the ground): no integration further into last tick's allocator
  // saturation; I gain faded out for errors approaching 400 deg/s; clamped to INT_LIM.
  if (!est.landed) {
    for (int i = 0; i < 3; ++i) {
      double ei = err[i];
      if (mix_.saturated_pos[i]) ei = std::min(ei, 0.0);
      if (mix_.saturated_neg[i]) ei = std::max(ei, 0.0);
      const double f_ratio = ei / kRateIntErrRef;
      const double f = std::max(0.0, 1.0 - f_ratio * f_ratio);
      const double next = rate_int_[i] + f * rate_i_[i] * ei * dt;
      if (IsFinite(next)) rate_int_[i] = std::clamp(next, -rate_int_lim_[i], rate_int_lim_[i]);
    }
  }

  // Yaw torque low-pass (MC_YAW_TQ_CUTOFF) against rotor-acceleration noise.
  for (int i = 0; i < 3; ++i) {
    if (!IsFinite(torque[i])) torque[i] = 0.0;
  }
  yaw_torque_f_ += a_yaw_tq_ * (torque.z() - yaw_torque_f_);
  torque.z() = yaw_torque_f_;
  torque_sp_ = torque;

  // Allocation with the velocity loop's collective thrust.
  mix_ = detail::MixQuadX(att_sp_.thrust_norm, torque_sp_);
  return mix_;
}

}  // namespace isim::control
