// Unit tests of the PX4-like cascade (sim/control), in the spirit of PX4's PositionControlTest:
// each test pins one behaviour of spec shared/specs/px4-control.md sections 2-5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "isim/control/px4_cascade.hpp"
#include "isim/base/errors.hpp"

namespace isim::control {
namespace {

constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kVelDt = 0.01;   // 100 Hz velocity loop
constexpr double kRateDt = 1.0 / 800.0;

VehicleEstimate Est(const Eigen::Vector3d& v = Eigen::Vector3d::Zero(),
                    const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity(),
                    const Eigen::Vector3d& w = Eigen::Vector3d::Zero()) {
  VehicleEstimate e;
  e.v_W_mps = v;
  e.q_WB = q;
  e.w_B_radps = w;
  return e;
}

OffboardSetpoint Sp(const Eigen::Vector3d& v, double yaw = kNaN, double yaw_rate = kNaN) {
  OffboardSetpoint s;
  s.v_W_mps = v;
  s.yaw_rad = yaw;
  s.yaw_rate_radps = yaw_rate;
  return s;
}

Eigen::Quaterniond Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized()));
}

double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// Tilt of a normalised NED thrust vector away from straight up (rad).
double TiltOf(const Eigen::Vector3d& thr) { return std::acos(-thr.z() / thr.norm()); }

// ---------------------------------------------------------------- velocity loop

// Zero velocity error at rest: thrust is exactly the hover thrust straight up, attitude level
// with the commanded yaw (0), no acceleration, no integration.
TEST(Px4VelocityControl, HoverSetpointGivesHoverThrustLevelAttitude) {
  for (double hover : {0.5, 0.2345}) {
    Px4Params p;
    p.MPC_THR_HOVER = hover;
    Px4Cascade c(p);
    c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), 0.0));
    for (int k = 0; k < 10; ++k) c.UpdateVelocity(Est(), kVelDt);
    const AttitudeSetpoint& a = c.attitude_setpoint();
    EXPECT_NEAR((a.thrust_W - Eigen::Vector3d(0, 0, -hover)).norm(), 0.0, 1e-12);
    EXPECT_NEAR(a.thrust_norm, hover, 1e-12);
    EXPECT_NEAR(AngleBetween(a.q_d, Eigen::Quaterniond::Identity()), 0.0, 1e-12);
    EXPECT_NEAR(c.acceleration_setpoint().norm(), 0.0, 1e-12);
    EXPECT_NEAR(c.velocity_integral().norm(), 0.0, 1e-12);
  }
}

// A huge horizontal velocity error in any direction saturates the thrust tilt exactly at
// MPC_TILTMAX_AIR, pointing the thrust toward the error.
TEST(Px4VelocityControl, TiltLimitOnHugeHorizontalError) {
  for (double tilt_deg : {45.0, 30.0, 60.0}) {
    Px4Params p;
    p.MPC_TILTMAX_AIR = tilt_deg;
    for (int h = 0; h < 8; ++h) {
      const double dir = h * kPi / 4.0 + 0.1;
      Px4Cascade c(p);
      const Eigen::Vector3d v_sp(12.0 * std::cos(dir), 12.0 * std::sin(dir), 0.0);
      c.SetOffboardSetpoint(Sp(v_sp, 0.0));
      c.UpdateVelocity(Est(-5.0 * v_sp), kVelDt);
      const Eigen::Vector3d thr = c.attitude_setpoint().thrust_W;
      EXPECT_NEAR(TiltOf(thr), tilt_deg * kDeg, 1e-9) << "tilt " << tilt_deg << " dir " << dir;
      EXPECT_GT(thr.head<2>().normalized().dot(v_sp.head<2>().normalized()), 1.0 - 1e-12);
      // The attitude setpoint's body z axis is tilted by the same angle.
      const Eigen::Vector3d z_b = c.attitude_setpoint().q_d * Eigen::Vector3d::UnitZ();
      EXPECT_NEAR(std::acos(z_b.z()), tilt_deg * kDeg, 1e-9);
    }
  }
}

// Horizontal speed is clipped to MPC_XY_VEL_MAX keeping its direction; vertical speed is
// clamped to [-MPC_Z_VEL_MAX_UP, MPC_Z_VEL_MAX_DN]; infinities clamp too.
TEST(Px4VelocityControl, VelocitySetpointLimits) {
  Px4Params p;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(30.0, 0.0, 0.0)));
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.x(), p.MPC_XY_VEL_MAX);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(18.0, -24.0, 0.0)));
  EXPECT_NEAR(c.offboard_setpoint().v_W_mps.x(), 0.6 * p.MPC_XY_VEL_MAX, 1e-12);
  EXPECT_NEAR(c.offboard_setpoint().v_W_mps.y(), -0.8 * p.MPC_XY_VEL_MAX, 1e-12);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(3.0, 4.0, 0.0)));
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.x(), 3.0);  // below the limit: untouched
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.y(), 4.0);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, -10.0)));
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.z(), -p.MPC_Z_VEL_MAX_UP);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, 10.0)));
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.z(), p.MPC_Z_VEL_MAX_DN);
  const double inf = std::numeric_limits<double>::infinity();
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(inf, 0.0, -inf)));
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.x(), p.MPC_XY_VEL_MAX);
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.z(), -p.MPC_Z_VEL_MAX_UP);
  // A raised limit (interceptor vehicle file) lets 15 m/s through.
  Px4Params fast;
  fast.MPC_XY_VEL_MAX = 20.0;
  Px4Cascade cf(fast);
  cf.SetOffboardSetpoint(Sp(Eigen::Vector3d(15.0, 0.0, 0.0)));
  EXPECT_DOUBLE_EQ(cf.offboard_setpoint().v_W_mps.x(), 15.0);
}

// An all-NaN setpoint holds hover thrust with a level attitude at the current yaw, and every
// output of every loop stays finite.
TEST(Px4VelocityControl, AllNanSetpointHoldsHoverLevel) {
  Px4Params p;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(OffboardSetpoint{});
  const Eigen::Quaterniond q = Rot(0.7, Eigen::Vector3d::UnitZ());
  const VehicleEstimate est = Est(Eigen::Vector3d(1.0, -2.0, 0.5), q, Eigen::Vector3d(0.1, 0, 0));
  for (int k = 0; k < 20; ++k) {
    c.UpdateVelocity(est, kVelDt);
    c.UpdateAttitude(est);
    c.UpdateRate(est, kRateDt);
  }
  const AttitudeSetpoint& a = c.attitude_setpoint();
  EXPECT_NEAR((a.thrust_W - Eigen::Vector3d(0, 0, -p.MPC_THR_HOVER)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(AngleBetween(a.q_d, q), 0.0, 1e-12);  // level, yaw held at the current 0.7 rad
  EXPECT_EQ(a.yaw_rate_ff_radps, 0.0);
  EXPECT_TRUE(c.velocity_integral().allFinite());
  EXPECT_TRUE(c.acceleration_setpoint().allFinite());
  EXPECT_TRUE(c.rate_setpoint().allFinite());
  EXPECT_TRUE(c.torque_setpoint().allFinite());
  for (double u : c.mixer_output().u) EXPECT_TRUE(std::isfinite(u));
}

// A NaN yaw-rate setpoint gives zero feed-forward; a finite one is passed through and shows
// up in the rate setpoint when the attitude error is zero.
TEST(Px4VelocityControl, NanYawRateGivesZeroFeedForward) {
  Px4Params p;
  for (double rate : {kNaN, 0.5}) {
    Px4Cascade c(p);
    c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), kNaN, rate));
    c.UpdateVelocity(Est(), kVelDt);
    c.UpdateAttitude(Est());
    const double expected = std::isnan(rate) ? 0.0 : rate;
    EXPECT_EQ(c.attitude_setpoint().yaw_rate_ff_radps, expected);
    EXPECT_NEAR(c.rate_setpoint().z(), expected, 1e-12);
    EXPECT_NEAR(c.rate_setpoint().head<2>().norm(), 0.0, 1e-12);
  }
}

// A NaN component of the velocity setpoint gives no P action on that axis (D off: its first
// sample would act on the 5 m/s estimate).
TEST(Px4VelocityControl, NanSetpointComponentGivesNoErrorOnThatAxis) {
  Px4Params p;
  p.MPC_XY_VEL_D_ACC = 0.0;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(kNaN, 1.0, 0.0), 0.0));
  c.UpdateVelocity(Est(Eigen::Vector3d(5.0, 0.0, 0.0)), kVelDt);
  EXPECT_EQ(c.acceleration_setpoint().x(), 0.0);
  EXPECT_NEAR(c.acceleration_setpoint().y(), p.MPC_XY_VEL_P_ACC * 1.0, 1e-12);
  EXPECT_EQ(c.attitude_setpoint().thrust_W.x(), 0.0);
  EXPECT_GT(c.attitude_setpoint().thrust_W.y(), 0.0);
}

// NaN in every estimate field for many ticks leaves integrators, filters and outputs finite,
// and control resumes once the estimate is back.
TEST(Px4VelocityControl, NanEstimateKeepsStateFinite) {
  Px4Params p;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(3.0, -1.0, -0.5), kNaN, 0.3));
  const Eigen::Vector3d nan3 = Eigen::Vector3d::Constant(kNaN);
  const VehicleEstimate bad = Est(nan3, Eigen::Quaterniond(kNaN, kNaN, kNaN, kNaN), nan3);
  for (int k = 0; k < 50; ++k) {
    c.UpdateVelocity(bad, kNaN);
    c.UpdateAttitude(bad);
    c.UpdateRate(bad, kNaN);
  }
  EXPECT_TRUE(c.velocity_integral().allFinite());
  EXPECT_TRUE(c.rate_integral().allFinite());
  EXPECT_TRUE(c.attitude_setpoint().thrust_W.allFinite());
  EXPECT_TRUE(c.attitude_setpoint().q_d.coeffs().allFinite());
  EXPECT_TRUE(c.rate_setpoint().allFinite());
  EXPECT_TRUE(c.torque_setpoint().allFinite());
  for (double u : c.mixer_output().u) EXPECT_TRUE(std::isfinite(u));
  // Recovery: a good estimate gives the usual response.
  const VehicleEstimate good = Est();
  for (int k = 0; k < 5; ++k) {
    c.UpdateVelocity(good, kVelDt);
    c.UpdateAttitude(good);
    c.UpdateRate(good, kRateDt);
  }
  EXPECT_GT(c.attitude_setpoint().thrust_W.x(), 0.0);
  EXPECT_TRUE(c.velocity_integral().allFinite());
  EXPECT_TRUE(c.velocity_derivative().allFinite());
  EXPECT_TRUE(c.angular_acceleration().allFinite());
}

// PX4 (PositionControl::update: `_yaw_sp = PX4_ISFINITE(_yaw_sp) ? _yaw_sp : _yaw`): with the yaw
// unset, every velocity run takes the CURRENT yaw, and the yaw-rate setpoint is only the
// feed-forward. No yaw is latched or integrated (a latched yaw would add a yaw-angle loop).
TEST(Px4VelocityControl, UnsetYawIsTheCurrentYawAtEveryRun) {
  Px4Params p;
  Px4Cascade c(p);
  const double rate = 0.5;
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), kNaN, rate));
  for (const double yaw : {0.3, 0.31, -2.0, 3.1}) {
    c.UpdateVelocity(Est(Eigen::Vector3d::Zero(), Rot(yaw, Eigen::Vector3d::UnitZ())), kVelDt);
    EXPECT_NEAR(c.yaw_setpoint_used(), yaw, 1e-12);
    EXPECT_NEAR(detail::YawOf(c.attitude_setpoint().q_d), yaw, 1e-9);
    EXPECT_EQ(c.attitude_setpoint().yaw_rate_ff_radps, rate);
  }
  // The same estimate over many runs: the yaw setpoint does not advance by rate * dt.
  const VehicleEstimate est = Est(Eigen::Vector3d::Zero(), Rot(0.3, Eigen::Vector3d::UnitZ()));
  for (int k = 0; k < 100; ++k) c.UpdateVelocity(est, kVelDt);
  EXPECT_NEAR(c.yaw_setpoint_used(), 0.3, 1e-12);
  // A finite yaw setpoint wins; with both unset the yaw is the current one and no feed-forward.
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), -1.0, rate));
  c.UpdateVelocity(est, kVelDt);
  EXPECT_NEAR(c.yaw_setpoint_used(), -1.0, 1e-12);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), kNaN, kNaN));
  c.UpdateVelocity(est, kVelDt);
  EXPECT_NEAR(c.yaw_setpoint_used(), 0.3, 1e-12);
  EXPECT_EQ(c.attitude_setpoint().yaw_rate_ff_radps, 0.0);
}

// The D term acts on the measured velocity derivative, low-passed first order at MPC_VELD_LP.
// As PX4's AlphaFilter, the previous velocity starts at 0, so the first sample of a vehicle
// already moving at 1 m/s is the derivative 1 m/s / dt of a start from rest, low-passed.
TEST(Px4VelocityControl, VelocityDerivativeFilter) {
  Px4Params p;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), 0.0));
  const double alpha = kVelDt / (kVelDt + 1.0 / (2.0 * kPi * p.MPC_VELD_LP));
  c.UpdateVelocity(Est(Eigen::Vector3d(1.0, 0.0, 0.0)), kVelDt);
  double f = alpha * (1.0 / kVelDt);
  EXPECT_NEAR(c.velocity_derivative().x(), f, 1e-12);
  EXPECT_NEAR(c.acceleration_setpoint().x(), -p.MPC_XY_VEL_P_ACC * 1.0 - p.MPC_XY_VEL_D_ACC * f, 1e-12);
  // Velocity ramps at 2 m/s^2: the filtered derivative follows alpha-filter steps.
  double v = 1.0;
  for (int k = 0; k < 30; ++k) {
    v += 2.0 * kVelDt;
    f += alpha * (2.0 - f);
    const Eigen::Vector3d int_before = c.velocity_integral();
    c.UpdateVelocity(Est(Eigen::Vector3d(v, 0.0, 0.0)), kVelDt);
    EXPECT_NEAR(c.velocity_derivative().x(), f, 1e-9);
    EXPECT_NEAR(c.acceleration_setpoint().x(),
                -p.MPC_XY_VEL_P_ACC * v + int_before.x() - p.MPC_XY_VEL_D_ACC * f, 1e-9);
  }
  EXPECT_NEAR(f, 2.0, 0.2);
}

// The D low-pass coefficient is that of the nominal loop period (PX4 sets it from the sample
// rate, not from each sample's dt): a 20 ms sample of a 10 ms loop divides by 20 ms but is
// filtered with the 10 ms coefficient.
TEST(Px4VelocityControl, VelocityDerivativeCoefficientIsTheNominalPeriods) {
  Px4Params p;
  Px4Cascade c(p, LoopPeriods{kVelDt, kRateDt});
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), 0.0));
  const double alpha = kVelDt / (kVelDt + 1.0 / (2.0 * kPi * p.MPC_VELD_LP));
  double f = 0.0, v = 0.0;
  for (int k = 0; k < 10; ++k) {
    const double dt = 0.02;
    const double v_new = v + 3.0 * dt;
    f += alpha * ((v_new - v) / dt - f);
    v = v_new;
    c.UpdateVelocity(Est(Eigen::Vector3d(v, 0.0, 0.0)), dt);
    EXPECT_NEAR(c.velocity_derivative().x(), f, 1e-12) << k;
  }
  // A cascade whose nominal period is 20 ms filters the same samples with its own coefficient.
  Px4Cascade slow(p, LoopPeriods{0.02, kRateDt});
  slow.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), 0.0));
  slow.UpdateVelocity(Est(Eigen::Vector3d(0.06, 0.0, 0.0)), 0.02);
  const double alpha20 = 0.02 / (0.02 + 1.0 / (2.0 * kPi * p.MPC_VELD_LP));
  EXPECT_NEAR(slow.velocity_derivative().x(), alpha20 * 3.0, 1e-12);
}

// Thrust at its maximum with an error asking for more climb: no vertical integration. The
// control case (same error, thrust not saturated) does integrate.
TEST(Px4VelocityControl, VerticalAntiWindupAtMaxThrust) {
  Px4Params p;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, -3.0), 0.0));
  for (int k = 0; k < 100; ++k) c.UpdateVelocity(Est(Eigen::Vector3d(0, 0, 10.0)), kVelDt);
  EXPECT_NEAR(c.attitude_setpoint().thrust_W.z(), -p.MPC_THR_MAX, 1e-12);
  EXPECT_EQ(c.velocity_integral().z(), 0.0);
  // Control: small climb error, unsaturated thrust -> the integral grows (more negative).
  Px4Cascade ctl(p);
  ctl.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, -0.1), 0.0));
  for (int k = 0; k < 100; ++k) ctl.UpdateVelocity(Est(), kVelDt);
  EXPECT_NEAR(ctl.velocity_integral().z(), -p.MPC_Z_VEL_I_ACC * 0.1 * 100 * kVelDt, 1e-9);
}

// Thrust at its minimum with an error asking for more descent: no vertical integration.
TEST(Px4VelocityControl, VerticalAntiWindupAtMinThrust) {
  Px4Params p;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, 1.5), 0.0));
  for (int k = 0; k < 100; ++k) c.UpdateVelocity(Est(Eigen::Vector3d(0, 0, -10.0)), kVelDt);
  EXPECT_NEAR(c.attitude_setpoint().thrust_W.z(), -p.MPC_THR_MIN, 1e-12);
  EXPECT_EQ(c.velocity_integral().z(), 0.0);
}

// The vertical integral is kept within +-g (clamped at the start of each tick).
TEST(Px4VelocityControl, VerticalIntegralClampedToG) {
  Px4Params p;
  p.MPC_THR_HOVER = 0.05;    // low hover thrust: the thrust does not saturate before +-g
  p.MPC_Z_VEL_I_ACC = 20.0;  // fast integration
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, -0.2), 0.0));
  double most_negative = 0.0;
  for (int k = 0; k < 1000; ++k) {
    c.UpdateVelocity(Est(), kVelDt);
    most_negative = std::min(most_negative, c.velocity_integral().z());
  }
  // One tick of integration may sit beyond g before the next tick's clamp.
  EXPECT_GE(most_negative, -kG - p.MPC_Z_VEL_I_ACC * 0.2 * kVelDt - 1e-12);
  EXPECT_LT(most_negative, -kG + 0.1);  // it did reach the clamp
}

// Tilt-limited for 30 s with a 12 m/s error: the Rundqwist term keeps the horizontal integral
// bounded, far below the unsaturated growth Ki*e*t, and it settles where the tracking error
// vanishes: e - (2/Kv)(Kv e + I - a_prod) = 0, i.e. I = a_prod - Kv e / 2. Without saturation
// it integrates Ki*e*t.
TEST(Px4VelocityControl, HorizontalAntiWindupUnderTiltSaturation) {
  Px4Params p;
  Px4Cascade c(p);
  const double e = 12.0;
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(e, 0.0, 0.0), 0.0));
  double max_abs = 0.0;
  const int n = 3000;
  for (int k = 0; k < n; ++k) {
    c.UpdateVelocity(Est(), kVelDt);
    EXPECT_NEAR(TiltOf(c.attitude_setpoint().thrust_W), p.MPC_TILTMAX_AIR * kDeg, 1e-9);
    max_abs = std::max(max_abs, std::abs(c.velocity_integral().x()));
  }
  const double unsaturated_growth = p.MPC_XY_VEL_I_ACC * e * n * kVelDt;  // 144 m/s^2
  EXPECT_LT(max_abs, 0.01 * unsaturated_growth);
  // Produced horizontal acceleration at the tilt limit, hover thrust vertical component.
  const double a_prod = std::tan(p.MPC_TILTMAX_AIR * kDeg) * kG;
  const double fixed_point = a_prod - p.MPC_XY_VEL_P_ACC * e / 2.0;  // -0.993 m/s^2
  EXPECT_LE(max_abs, std::abs(fixed_point) + 1e-9);
  EXPECT_NEAR(c.velocity_integral().x(), fixed_point, 1e-4);
  // Control: unsaturated small error integrates exactly Ki*e*t.
  Px4Cascade ctl(p);
  ctl.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.1, 0.0, 0.0), 0.0));
  for (int k = 0; k < 100; ++k) ctl.UpdateVelocity(Est(), kVelDt);
  EXPECT_NEAR(ctl.velocity_integral().x(), p.MPC_XY_VEL_I_ACC * 0.1 * 100 * kVelDt, 1e-9);
}

// Vertical thrust has priority, but a horizontal margin M = MPC_THR_XY_MARG is kept:
// |thr.z| <= sqrt(Tmax^2 - min(|thr.xy|, M)^2), and |thr.xy| fits in what remains.
TEST(Px4VelocityControl, VerticalThrustPriorityKeepsHorizontalMargin) {
  Px4Params p;
  const double tmax = p.MPC_THR_MAX, m = p.MPC_THR_XY_MARG;
  // Huge climb and huge horizontal demand: the margin is exactly kept.
  {
    Px4Cascade c(p);
    c.SetOffboardSetpoint(Sp(Eigen::Vector3d(12.0, 0.0, -3.0), 0.0));
    c.UpdateVelocity(Est(Eigen::Vector3d(-10.0, 0.0, 10.0)), kVelDt);
    const Eigen::Vector3d thr = c.attitude_setpoint().thrust_W;
    EXPECT_NEAR(-thr.z(), std::sqrt(tmax * tmax - m * m), 1e-12);
    EXPECT_NEAR(thr.head<2>().norm(), m, 1e-12);
    EXPECT_NEAR(thr.norm(), tmax, 1e-12);
  }
  // Huge climb, no horizontal demand: all thrust vertical.
  {
    Px4Cascade c(p);
    c.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, -3.0), 0.0));
    c.UpdateVelocity(Est(Eigen::Vector3d(0.0, 0.0, 10.0)), kVelDt);
    EXPECT_NEAR(c.attitude_setpoint().thrust_W.z(), -tmax, 1e-12);
    EXPECT_NEAR(c.attitude_setpoint().thrust_W.head<2>().norm(), 0.0, 1e-12);
  }
  // Moderate climb (|thr.z| = 0.8 < sqrt(1 - M^2)) with a tilt-limited horizontal demand:
  // vertical kept as demanded, horizontal cut to sqrt(Tmax^2 - thr.z^2).
  {
    const double tz = 0.8;
    const double e_z = -(tz - p.MPC_THR_HOVER) * kG / p.MPC_THR_HOVER / p.MPC_Z_VEL_P_ACC;
    Px4Cascade c(p);
    c.SetOffboardSetpoint(Sp(Eigen::Vector3d(12.0, 0.0, e_z), 0.0));
    c.UpdateVelocity(Est(Eigen::Vector3d(-10.0, 0.0, 0.0)), kVelDt);
    const Eigen::Vector3d thr = c.attitude_setpoint().thrust_W;
    EXPECT_NEAR(thr.z(), -tz, 1e-12);
    EXPECT_NEAR(thr.head<2>().norm(), std::sqrt(tmax * tmax - tz * tz), 1e-12);
  }
  // Sweep: the rule holds for any demand.
  for (double ez : {-3.0, -1.0, 0.0, 1.0}) {
    for (double ex : {0.0, 0.5, 3.0, 12.0}) {
      Px4Cascade c(p);
      c.SetOffboardSetpoint(Sp(Eigen::Vector3d(ex, 0.0, ez), 0.0));
      c.UpdateVelocity(Est(Eigen::Vector3d(-2.0 * ex, 0.0, -3.0 * ez)), kVelDt);
      const Eigen::Vector3d thr = c.attitude_setpoint().thrust_W;
      const double h = std::min(thr.head<2>().norm(), m);
      EXPECT_LE(-thr.z(), std::sqrt(tmax * tmax - h * h) + 1e-12);
      EXPECT_LE(thr.norm(), tmax + 1e-12);
    }
  }
}

// MPC_ACC_DECOUPLE = 0 adds the vertical acceleration to the tilt computation.
TEST(Px4VelocityControl, AccelerationDecoupleChangesTilt) {
  Px4Params p;
  p.MPC_ACC_DECOUPLE = 1;
  Px4Cascade dec(p);
  p.MPC_ACC_DECOUPLE = 0;
  Px4Cascade cpl(p);
  for (Px4Cascade* c : {&dec, &cpl}) {
    c->SetOffboardSetpoint(Sp(Eigen::Vector3d(1.0, 0.0, -0.5), 0.0));
    c->UpdateVelocity(Est(), kVelDt);
  }
  const Eigen::Vector3d a = dec.acceleration_setpoint();
  EXPECT_NEAR(TiltOf(dec.attitude_setpoint().thrust_W), std::atan2(a.x(), kG), 1e-12);
  EXPECT_NEAR(TiltOf(cpl.attitude_setpoint().thrust_W), std::atan2(a.x(), kG - a.z()), 1e-12);
}

// Reset clears integrators, filters and the latched yaw but keeps the setpoint.
TEST(Px4VelocityControl, ResetClearsState) {
  Px4Params p;
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d(2.0, 0.0, -0.5), kNaN, 0.4));
  VehicleEstimate est = Est(Eigen::Vector3d(0.0, 1.0, 0.0), Rot(0.2, Eigen::Vector3d::UnitX()),
                            Eigen::Vector3d(0.3, 0.0, 0.0));
  for (int k = 0; k < 50; ++k) {
    est.v_W_mps.y() = 1.0 + 0.05 * k;  // accelerating: non-zero velocity derivative
    est.w_B_radps.x() = 0.3 + 0.01 * k;
    c.UpdateVelocity(est, kVelDt);
    c.UpdateAttitude(est);
    c.UpdateRate(est, kRateDt);
  }
  ASSERT_GT(c.velocity_derivative().norm(), 1.0);
  ASSERT_GT(c.angular_acceleration().norm(), 1.0);
  ASSERT_GT(c.velocity_integral().norm(), 0.0);
  ASSERT_GT(c.rate_integral().norm(), 0.0);
  c.Reset();
  EXPECT_EQ(c.velocity_integral().norm(), 0.0);
  EXPECT_EQ(c.rate_integral().norm(), 0.0);
  EXPECT_EQ(c.velocity_derivative().norm(), 0.0);
  EXPECT_EQ(c.angular_acceleration().norm(), 0.0);
  EXPECT_EQ(c.torque_setpoint().norm(), 0.0);
  EXPECT_DOUBLE_EQ(c.offboard_setpoint().v_W_mps.x(), 2.0);
  // A fresh run from Reset reproduces a fresh cascade exactly.
  Px4Cascade fresh(p);
  fresh.SetOffboardSetpoint(Sp(Eigen::Vector3d(2.0, 0.0, -0.5), kNaN, 0.4));
  for (Px4Cascade* x : {&c, &fresh}) {
    x->UpdateVelocity(est, kVelDt);
    x->UpdateAttitude(est);
    x->UpdateRate(est, kRateDt);
  }
  EXPECT_EQ(c.yaw_setpoint_used(), fresh.yaw_setpoint_used());
  EXPECT_EQ((c.torque_setpoint() - fresh.torque_setpoint()).norm(), 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(c.mixer_output().u[i], fresh.mixer_output().u[i]);
}

// Parameters that cannot work are rejected with an InputError.
TEST(Px4VelocityControl, InvalidParamsThrow) {
  Px4Params p;
  p.MPC_THR_MIN = 0.9;
  p.MPC_THR_MAX = 0.5;
  EXPECT_THROW(Px4Cascade{p}, InputError);
  Px4Params q;
  q.MC_ROLL_P = kNaN;
  EXPECT_THROW(Px4Cascade{q}, InputError);
  EXPECT_NO_THROW(Px4Cascade{Px4Params{}});
}

// ---------------------------------------------------------------- control math

// LimitTilt leaves small tilts alone and clamps large ones to the limit, in the same plane.
TEST(Px4ControlMath, LimitTilt) {
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  for (double ang_deg : {0.0, 10.0, 44.0, 46.0, 80.0, 120.0, 180.0}) {
    const Eigen::Vector3d b(std::sin(ang_deg * kDeg), 0.0, std::cos(ang_deg * kDeg));
    const Eigen::Vector3d out = detail::LimitTilt(b, up, 45.0 * kDeg);
    EXPECT_NEAR(out.norm(), 1.0, 1e-12);
    EXPECT_NEAR(std::acos(std::clamp(out.z(), -1.0, 1.0)), std::min(ang_deg, 45.0) * kDeg, 1e-9);
    if (ang_deg > 0.0 && ang_deg < 180.0) {
      EXPECT_NEAR(out.y(), 0.0, 1e-12);
      EXPECT_GT(out.x(), 0.0);
    }
  }
}

// thrustToAttitude: the body z axis of q_d is -thr/|thr| and the yaw of q_d is the yaw
// setpoint (exact for any tilt below 90 deg); zero thrust is level.
TEST(Px4ControlMath, ThrustToAttitudeBodyZAndYaw) {
  for (double yaw = -3.0; yaw <= 3.0; yaw += 0.5) {
    for (double tilt = 0.0; tilt <= 60.0 * kDeg; tilt += 10.0 * kDeg) {
      for (double az = 0.0; az < 2 * kPi; az += kPi / 3) {
        const Eigen::Vector3d thr =
            0.6 * Eigen::Vector3d(std::sin(tilt) * std::cos(az), std::sin(tilt) * std::sin(az),
                                  -std::cos(tilt));
        const Eigen::Quaterniond q = detail::ThrustToAttitude(thr, yaw);
        EXPECT_NEAR(q.norm(), 1.0, 1e-12);
        EXPECT_GE(q.w(), 0.0);  // canonical
        const Eigen::Vector3d z_b = q * Eigen::Vector3d::UnitZ();
        EXPECT_NEAR((z_b + thr.normalized()).norm(), 0.0, 1e-12);
        EXPECT_NEAR(std::remainder(detail::YawOf(q) - yaw, 2 * kPi), 0.0, 1e-9);
      }
    }
  }
  // Upside down (thrust pointing down): the nose still points along the yaw setpoint.
  for (double yaw : {0.0, 0.7, -2.0}) {
    const Eigen::Quaterniond inv = detail::ThrustToAttitude(Eigen::Vector3d(0.05, 0.0, 0.5), yaw);
    const Eigen::Vector3d x_b = inv * Eigen::Vector3d::UnitX();
    EXPECT_GT(x_b.head<2>().normalized().dot(Eigen::Vector2d(std::cos(yaw), std::sin(yaw))),
              1.0 - 1e-12);
    EXPECT_NEAR(((inv * Eigen::Vector3d::UnitZ()) + Eigen::Vector3d(0.05, 0.0, 0.5).normalized())
                    .norm(),
                0.0, 1e-12);
  }
  const Eigen::Quaterniond level = detail::ThrustToAttitude(Eigen::Vector3d::Zero(), 0.4);
  EXPECT_NEAR(AngleBetween(level, Rot(0.4, Eigen::Vector3d::UnitZ())), 0.0, 1e-12);
  // Degenerate horizontal thrust still gives a valid rotation with the right body z.
  const Eigen::Quaterniond side = detail::ThrustToAttitude(Eigen::Vector3d(0.0, 0.5, 0.0), 0.0);
  EXPECT_NEAR(((side * Eigen::Vector3d::UnitZ()) - Eigen::Vector3d(0, -1, 0)).norm(), 0.0, 1e-12);
}

// ---------------------------------------------------------------- attitude loop

// Helper: one attitude step with a hover setpoint at yaw_sp and the given attitude.
Eigen::Vector3d AttitudeRates(const Px4Params& p, const Eigen::Quaterniond& q, double yaw_sp = 0.0,
                              double yaw_rate = kNaN) {
  Px4Cascade c(p);
  c.SetOffboardSetpoint(Sp(Eigen::Vector3d::Zero(), yaw_sp, yaw_rate));
  c.UpdateVelocity(Est(), kVelDt);
  c.UpdateAttitude(Est(Eigen::Vector3d::Zero(), q));
  return c.rate_setpoint();
}

// Zero attitude error gives zero rate setpoint, for many setpoint attitudes.
TEST(Px4AttitudeControl, ZeroErrorZeroRate) {
  Px4Params p;
  for (double yaw = -3.0; yaw <= 3.0; yaw += 0.75) {
    for (double tilt : {0.0, 0.3, 0.7}) {
      Px4Cascade c(p);
      c.SetOffboardSetpoint(Sp(Eigen::Vector3d(tilt * 10.0, -tilt * 4.0, 0.0), yaw));
      c.UpdateVelocity(Est(), kVelDt);
      const Eigen::Quaterniond q = c.attitude_setpoint().q_d;
      c.UpdateAttitude(Est(Eigen::Vector3d::Zero(), q));
      EXPECT_NEAR(c.rate_setpoint().norm(), 0.0, 1e-12);
      // The antipodal quaternion is the same attitude: still zero.
      const Eigen::Quaterniond qn(-q.w(), -q.x(), -q.y(), -q.z());
      c.UpdateAttitude(Est(Eigen::Vector3d::Zero(), qn));
      EXPECT_NEAR(c.rate_setpoint().norm(), 0.0, 1e-12);
    }
  }
}

// Upside down against a level setpoint (opposite thrust axes: the full setpoint is used): the
// canonical error gives the same rate setpoint for both signs of the estimate quaternion.
TEST(Px4AttitudeControl, UpsideDownErrorIndependentOfQuaternionSign) {
  Px4Params p;
  p.MC_ROLLRATE_MAX = 1000.0;
  const Eigen::Quaterniond q(0.0, 1.0, 0.0, 0.0);  // 180 deg about x
  const Eigen::Vector3d a = AttitudeRates(p, q);
  const Eigen::Vector3d b = AttitudeRates(p, Eigen::Quaterniond(0.0, -1.0, 0.0, 0.0));
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);
  EXPECT_NEAR(std::abs(a.x()), p.MC_ROLL_P * 2.0, 1e-12);  // 2 sin(90 deg) * P
  EXPECT_NEAR(a.tail<2>().norm(), 0.0, 1e-12);
}

// A pure roll (pitch) error gives MC_ROLL_P (MC_PITCH_P) * 2 sin(err/2) on that axis only.
TEST(Px4AttitudeControl, PureRollAndPitchError) {
  Px4Params p;
  for (double err : {-0.5, -0.1, 0.05, 0.3}) {
    const Eigen::Vector3d wr = AttitudeRates(p, Rot(-err, Eigen::Vector3d::UnitX()));
    EXPECT_NEAR(wr.x(), p.MC_ROLL_P * 2.0 * std::sin(err / 2.0), 1e-12);
    EXPECT_NEAR(wr.y(), 0.0, 1e-12);
    EXPECT_NEAR(wr.z(), 0.0, 1e-12);
    // The antipodal estimate quaternion is the same attitude: same rates (canonicalisation).
    const Eigen::Quaterniond qr = Rot(-err, Eigen::Vector3d::UnitX());
    const Eigen::Vector3d wn =
        AttitudeRates(p, Eigen::Quaterniond(-qr.w(), -qr.x(), -qr.y(), -qr.z()));
    EXPECT_NEAR((wn - wr).norm(), 0.0, 1e-12);
    const Eigen::Vector3d wp = AttitudeRates(p, Rot(-err, Eigen::Vector3d::UnitY()));
    EXPECT_NEAR(wp.y(), p.MC_PITCH_P * 2.0 * std::sin(err / 2.0), 1e-12);
    EXPECT_NEAR(wp.x(), 0.0, 1e-12);
    EXPECT_NEAR(wp.z(), 0.0, 1e-12);
  }
}

// The yaw weight scales the yaw part of the error: at equal effective yaw gain (MC_YAW_P / w)
// a smaller weight gives a smaller yaw-rate setpoint, exactly (P/w) * 2 sin(w*err/2); the
// division by w restores MC_YAW_P * err for small errors.
TEST(Px4AttitudeControl, YawWeightReducesYawRate) {
  const double err = 0.6, k_eff = 7.0;
  double previous = 0.0;
  for (double w : {1.0, 0.7, 0.4, 0.2}) {
    Px4Params p;
    p.MC_YAW_WEIGHT = w;
    p.MC_YAW_P = k_eff * w;
    p.MC_YAWRATE_MAX = 1000.0;
    const Eigen::Vector3d r = AttitudeRates(p, Rot(-err, Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(r.z(), k_eff * 2.0 * std::sin(w * err / 2.0), 1e-12);
    EXPECT_NEAR(r.head<2>().norm(), 0.0, 1e-12);
    if (w < 1.0) {
      EXPECT_LT(r.z(), previous);
    }
    previous = r.z();
  }
  for (double w : {1.0, 0.4}) {
    Px4Params p;
    p.MC_YAW_WEIGHT = w;
    const Eigen::Vector3d r = AttitudeRates(p, Rot(-1e-4, Eigen::Vector3d::UnitZ()));
    EXPECT_NEAR(r.z(), p.MC_YAW_P * 1e-4, 1e-9);
  }
  // Combined error: roll/pitch stay pure tilt correction when the weight is 0.
  Px4Params p0;
  p0.MC_YAW_WEIGHT = 0.0;
  const Eigen::Quaterniond q = Rot(-0.8, Eigen::Vector3d::UnitZ()) * Rot(-0.3, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d r0 = AttitudeRates(p0, q);
  EXPECT_NEAR(r0.z(), 0.0, 1e-12);
  EXPECT_NEAR(r0.head<2>().norm(), p0.MC_ROLL_P * 2.0 * std::sin(0.15), 1e-12);
}

// Rate setpoints are clamped per axis to MC_*RATE_MAX (deg/s -> rad/s).
TEST(Px4AttitudeControl, RateSetpointClamp) {
  Px4Params p;
  const Eigen::Vector3d r =
      AttitudeRates(p, Rot(-2.5, Eigen::Vector3d(1.0, 1.0, 0.0)), 0.0, 0.0);
  EXPECT_NEAR(std::abs(r.x()), p.MC_ROLLRATE_MAX * kDeg, 1e-12);
  EXPECT_NEAR(std::abs(r.y()), p.MC_PITCHRATE_MAX * kDeg, 1e-12);
  const Eigen::Vector3d ry = AttitudeRates(p, Rot(-2.0, Eigen::Vector3d::UnitZ()), 0.0, 50.0);
  EXPECT_NEAR(ry.z(), p.MC_YAWRATE_MAX * kDeg, 1e-12);
  const Eigen::Vector3d rn = AttitudeRates(p, Rot(2.0, Eigen::Vector3d::UnitZ()), 0.0, -50.0);
  EXPECT_NEAR(rn.z(), -p.MC_YAWRATE_MAX * kDeg, 1e-12);
  // Below the limits nothing is clamped.
  const Eigen::Vector3d small = AttitudeRates(p, Rot(-0.1, Eigen::Vector3d::UnitX()));
  EXPECT_LT(std::abs(small.x()), p.MC_ROLLRATE_MAX * kDeg);
}

// The yaw-rate feed-forward is about world z, expressed in body axes: dcm_z(q^-1) * rate.
TEST(Px4AttitudeControl, YawRateFeedForwardInBodyFrame) {
  Px4Params p;
  const Eigen::Quaterniond q = Rot(0.4, Eigen::Vector3d::UnitX()) * Rot(-0.2, Eigen::Vector3d::UnitY());
  const Eigen::Vector3d without = AttitudeRates(p, q, 0.0, kNaN);
  const Eigen::Vector3d with = AttitudeRates(p, q, 0.0, 0.5);
  const Eigen::Vector3d expected = q.inverse() * Eigen::Vector3d(0.0, 0.0, 0.5);
  EXPECT_NEAR((with - without - expected).norm(), 0.0, 1e-12);
}

// A zero or NaN attitude estimate gives a zero (finite) rate setpoint.
TEST(Px4AttitudeControl, InvalidAttitudeGivesZeroRates) {
  Px4Params p;
  EXPECT_EQ(AttitudeRates(p, Eigen::Quaterniond(kNaN, 0, 0, 0)).norm(), 0.0);
  EXPECT_EQ(AttitudeRates(p, Eigen::Quaterniond(0, 0, 0, 0)).norm(), 0.0);
  // A non-unit quaternion is normalised first.
  const Eigen::Quaterniond q = Rot(-0.2, Eigen::Vector3d::UnitX());
  const Eigen::Quaterniond q2(2 * q.w(), 2 * q.x(), 2 * q.y(), 2 * q.z());
  EXPECT_NEAR((AttitudeRates(p, q2) - AttitudeRates(p, q)).norm(), 0.0, 1e-12);
}

// ---------------------------------------------------------------- rate loop

// A cascade holding hover thrust (or full thrust) with a roll error from a rolled estimate.
struct RateRig {
  explicit RateRig(const Px4Params& p, double climb = 0.0) : c(p) {
    c.SetOffboardSetpoint(Sp(Eigen::Vector3d(0.0, 0.0, climb), 0.0));
    c.UpdateVelocity(Est(Eigen::Vector3d::Zero()), kVelDt);
  }
  const MixerOutput& Tick(const VehicleEstimate& est) {
    c.UpdateAttitude(est);
    return c.UpdateRate(est, kRateDt);
  }
  Px4Cascade c;
};

// First tick: torque = K*P*e + FF*w_sp (no integral yet, zero derivative on the first gyro
// sample); the integral then grows by K*I*e*dt.
TEST(Px4RateControl, PidTermsAndKScaling) {
  Px4Params p;
  p.MC_ROLLRATE_K = 2.0;
  p.MC_ROLLRATE_FF = 0.05;
  RateRig rig(p);
  const VehicleEstimate est = Est(Eigen::Vector3d::Zero(), Rot(-0.1, Eigen::Vector3d::UnitX()));
  rig.Tick(est);
  const double w_sp = rig.c.rate_setpoint().x();
  EXPECT_GT(w_sp, 0.0);
  EXPECT_NEAR(rig.c.torque_setpoint().x(), 2.0 * p.MC_ROLLRATE_P * w_sp + 0.05 * w_sp, 1e-12);
  const double f = 1.0 - std::pow(w_sp / (400.0 * kDeg), 2);  // I attenuation at this error
  EXPECT_NEAR(rig.c.rate_integral().x(), f * 2.0 * p.MC_ROLLRATE_I * w_sp * kRateDt, 1e-12);
  EXPECT_EQ(rig.c.angular_acceleration().x(), 0.0);
  EXPECT_NEAR(rig.c.torque_setpoint().y(), 0.0, 1e-12);
}

// Gyro low-pass and the derivative of the filtered gyro, both first-order alpha filters.
TEST(Px4RateControl, GyroAndDerivativeFilters) {
  Px4Params p;
  RateRig rig(p);
  rig.Tick(Est());
  const double ag = kRateDt / (kRateDt + 1.0 / (2 * kPi * p.IMU_GYRO_CUTOFF));
  const double ad = kRateDt / (kRateDt + 1.0 / (2 * kPi * p.IMU_DGYRO_CUTOFF));
  double g = 0.0, d = 0.0;
  for (int k = 0; k < 20; ++k) {
    const double g_prev = g;
    g += ag * (1.0 - g);
    d += ad * ((g - g_prev) / kRateDt - d);
    rig.Tick(Est(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                 Eigen::Vector3d(1.0, 0.0, 0.0)));
    EXPECT_NEAR(rig.c.filtered_rates().x(), g, 1e-12);
    EXPECT_NEAR(rig.c.angular_acceleration().x(), d, 1e-9);
  }
}

// PX4's rate integrator stops only where the allocator could not deliver the torque: at full
// climb thrust a roll demand is met by cutting thrust (the rotors then sit at 1, the torque is
// achieved) and the roll integral keeps growing; a roll demand beyond what the rotors can give
// sets the flag and freezes it.
TEST(Px4RateControl, IntegratorFreezesOnlyOnUnallocatedTorque) {
  Px4Params p;
  const VehicleEstimate est = Est(Eigen::Vector3d::Zero(), Rot(-0.3, Eigen::Vector3d::UnitX()));
  RateRig full(p, -3.0);  // full climb: thrust_norm 1
  ASSERT_NEAR(full.c.attitude_setpoint().thrust_norm, 1.0, 1e-12);
  full.Tick(est);
  const MixerOutput& m = full.c.mixer_output();
  EXPECT_NEAR(*std::max_element(m.u.begin(), m.u.end()), 1.0, 1e-12);  // desaturated to the top
  EXPECT_NEAR(detail::QuadXAchieved(m.u)[1], full.c.torque_setpoint().x(), 1e-12);  // roll achieved
  EXPECT_FALSE(m.saturated_pos[0]);
  const double after_one = full.c.rate_integral().x();
  for (int k = 0; k < 200; ++k) full.Tick(est);
  EXPECT_GT(full.c.rate_integral().x(), after_one + 0.01);
  // A roll torque the rotors cannot deliver (a very high rate P gain): flagged and frozen.
  Px4Params hot = p;
  hot.MC_ROLLRATE_P = 5.0;
  RateRig sat(hot);
  sat.Tick(est);
  ASSERT_TRUE(sat.c.mixer_output().saturated_pos[0]);
  EXPECT_GT(sat.c.torque_setpoint().x() - detail::QuadXAchieved(sat.c.mixer_output().u)[1], 1e-3);
  const double frozen = sat.c.rate_integral().x();
  for (int k = 0; k < 200; ++k) sat.Tick(est);
  EXPECT_EQ(sat.c.rate_integral().x(), frozen);
  // An error in the unsaturated direction still integrates.
  sat.Tick(Est(Eigen::Vector3d::Zero(), Rot(0.3, Eigen::Vector3d::UnitX())));
  EXPECT_LT(sat.c.rate_integral().x(), frozen);
}

// Integral clamped to MC_*_INT_LIM; no integration at 400 deg/s error; frozen when landed.
TEST(Px4RateControl, IntegratorLimitAttenuationAndLanded) {
  Px4Params p;
  p.MC_ROLLRATE_I = 50.0;
  {
    RateRig rig(p);
    const VehicleEstimate est = Est(Eigen::Vector3d::Zero(), Rot(-0.3, Eigen::Vector3d::UnitX()));
    for (int k = 0; k < 400; ++k) rig.Tick(est);
    EXPECT_NEAR(rig.c.rate_integral().x(), p.MC_RR_INT_LIM, 1e-12);
  }
  {
    // Gyro at -400 deg/s with a zero rate setpoint: error +400 deg/s -> factor 0.
    RateRig rig(p);
    rig.c.UpdateAttitude(Est());
    rig.c.UpdateRate(Est(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(),
                         Eigen::Vector3d(-400.0 * kDeg, 0.0, 0.0)), kRateDt);
    EXPECT_EQ(rig.c.rate_integral().x(), 0.0);
  }
  {
    RateRig rig(p);
    VehicleEstimate est = Est(Eigen::Vector3d::Zero(), Rot(-0.3, Eigen::Vector3d::UnitX()));
    est.landed = true;
    for (int k = 0; k < 50; ++k) rig.Tick(est);
    EXPECT_EQ(rig.c.rate_integral().norm(), 0.0);
  }
}

// The yaw torque is low-passed at MC_YAW_TQ_CUTOFF; roll/pitch are not.
TEST(Px4RateControl, YawTorqueLowPassed) {
  Px4Params p;
  p.MC_YAWRATE_I = 0.0;
  RateRig rig(p);
  const VehicleEstimate est = Est(Eigen::Vector3d::Zero(), Rot(-0.2, Eigen::Vector3d::UnitZ()));
  const double alpha = kRateDt / (kRateDt + 1.0 / (2 * kPi * p.MC_YAW_TQ_CUTOFF));
  rig.Tick(est);
  const double raw = p.MC_YAWRATE_P * rig.c.rate_setpoint().z();
  EXPECT_NEAR(rig.c.torque_setpoint().z(), alpha * raw, 1e-12);
  rig.Tick(est);
  EXPECT_NEAR(rig.c.torque_setpoint().z(), alpha * raw + alpha * (raw - alpha * raw), 1e-12);
}

// ---------------------------------------------------------------- allocation

// Sign conventions of the quad-X mix.
TEST(Px4Allocation, MixerSignConventions) {
  const double t = 0.5, d = 0.1;
  const MixerOutput roll = detail::MixQuadX(t, Eigen::Vector3d(d, 0, 0));
  EXPECT_GT(roll.u[1], t);  // rear-left up
  EXPECT_GT(roll.u[2], t);  // front-left up
  EXPECT_LT(roll.u[0], t);
  EXPECT_LT(roll.u[3], t);
  const MixerOutput pitch = detail::MixQuadX(t, Eigen::Vector3d(0, d, 0));
  EXPECT_GT(pitch.u[0], t);  // front-right up
  EXPECT_GT(pitch.u[2], t);  // front-left up
  EXPECT_LT(pitch.u[1], t);
  EXPECT_LT(pitch.u[3], t);
  const MixerOutput yaw = detail::MixQuadX(t, Eigen::Vector3d(0, 0, d));
  EXPECT_GT(yaw.u[0], t);  // CCW rotors up
  EXPECT_GT(yaw.u[1], t);
  EXPECT_LT(yaw.u[2], t);
  EXPECT_LT(yaw.u[3], t);
  // Exact coefficients.
  const double k = std::sqrt(0.5);
  EXPECT_NEAR(roll.u[1] - t, k * d, 1e-15);
  EXPECT_NEAR(yaw.u[0] - t, d, 1e-15);
  // Geometry cross-check: torque = sum r_i x (0,0,-T_i) of the PX4 4001 layout (FRD,
  // positions in arm/sqrt2) is proportional to the commanded torque.
  const Eigen::Vector3d pos[4] = {{1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0}};
  for (const Eigen::Vector3d& tau : {Eigen::Vector3d(d, 0, 0), Eigen::Vector3d(0, d, 0),
                                     Eigen::Vector3d(0.06, -0.08, 0)}) {
    const MixerOutput m = detail::MixQuadX(t, tau);
    Eigen::Vector3d geo = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) geo += pos[i].cross(Eigen::Vector3d(0, 0, -m.u[i]));
    EXPECT_NEAR(geo.z(), 0.0, 1e-15);
    EXPECT_NEAR((geo.head<2>().normalized() - tau.head<2>().normalized()).norm(), 0.0, 1e-12);
  }
}

// Exhaustive grid: outputs in [0, 1]; exact mix when nothing saturates (neither the
// roll/pitch/thrust stage nor the full mix); under saturation the achieved roll/pitch/yaw never
// oppose the command, without yaw they never exceed it, and the roll/pitch direction is exactly
// kept whenever the thrust cut alone resolves the saturation or, without yaw, when a single
// roll/pitch axis is commanded. (The general roll/pitch direction is not kept: see
// SequentialDesaturationCutsRollBeforePitch.)
TEST(Px4Allocation, DesaturationSweep) {
  const Eigen::Matrix4d mix = detail::QuadXMixMatrix();
  int unsaturated = 0, saturated = 0, thrust_only = 0, single_axis = 0;
  for (int it = 0; it <= 10; ++it) {
    for (int ix = -4; ix <= 4; ++ix) {
      for (int iy = -4; iy <= 4; ++iy) {
        for (int iz = -4; iz <= 4; ++iz) {
          const double t = it / 10.0;
          const Eigen::Vector3d tau(ix / 4.0, iy / 4.0, iz / 4.0);
          const MixerOutput m = detail::MixQuadX(t, tau);
          for (double u : m.u) {
            EXPECT_GE(u, 0.0);
            EXPECT_LE(u, 1.0);
          }
          const Eigen::Vector4d got = detail::QuadXAchieved(m.u);
          const Eigen::Vector4d cmd(t, tau.x(), tau.y(), tau.z());
          const Eigen::Vector4d raw = mix * cmd;
          const Eigen::Vector4d raw_rp = mix * Eigen::Vector4d(t, tau.x(), tau.y(), 0.0);
          if (raw.minCoeff() >= 0.0 && raw.maxCoeff() <= 1.0 && raw_rp.minCoeff() >= 0.0 &&
              raw_rp.maxCoeff() <= 1.0) {
            ++unsaturated;
            EXPECT_NEAR((got - cmd).norm(), 0.0, 1e-12) << t << " " << tau.transpose();
            continue;
          }
          ++saturated;
          for (int a = 1; a <= 3; ++a) {
            EXPECT_GE(got[a] * cmd[a], -1e-12) << "axis " << a << " reversed";
            if (tau.z() == 0.0) {
              EXPECT_LE(std::abs(got[a]), std::abs(cmd[a]) + 1e-12) << "axis " << a << " grew";
            }
          }
          if (tau.z() == 0.0) {
            EXPECT_LE(got[0], t + 1e-12) << "thrust added";
          }
          const Eigen::Vector2d c2 = cmd.segment<2>(1), g2 = got.segment<2>(1);
          EXPECT_GE(c2.dot(g2), -1e-12);
          // Torques fit in the range once the thrust is cut: roll/pitch exactly as commanded.
          const Eigen::Vector4d rp = mix * Eigen::Vector4d(0.0, tau.x(), tau.y(), 0.0);
          if (tau.z() == 0.0 && (t * Eigen::Vector4d::Ones() + rp).minCoeff() >= 0.0 &&
              rp.maxCoeff() - rp.minCoeff() <= 1.0) {
            ++thrust_only;
            EXPECT_NEAR((g2 - c2).norm(), 0.0, 1e-12);
            EXPECT_LT(got[0], t);  // thrust reduced, never increased
          }
          // One roll/pitch axis commanded, no yaw: direction kept (cross product zero).
          if (tau.z() == 0.0 && (ix == 0) != (iy == 0) && g2.norm() > 1e-9) {
            ++single_axis;
            EXPECT_NEAR(c2.x() * g2.y() - c2.y() * g2.x(), 0.0, 1e-12);
            EXPECT_GT(c2.dot(g2), 0.0);
          }
        }
      }
    }
  }
  // The grid really exercised every branch.
  EXPECT_GT(unsaturated, 50);
  EXPECT_GT(saturated, 1000);
  EXPECT_GT(thrust_only, 20);
  EXPECT_GT(single_axis, 100);
}

// PX4's MC_AIRMODE 0 sequence desaturates roll before pitch: a combined command that does not
// fit loses roll first, so the roll/pitch direction is NOT kept in general (spec section 5).
TEST(Px4Allocation, SequentialDesaturationCutsRollBeforePitch) {
  const MixerOutput m = detail::MixQuadX(0.5, Eigen::Vector3d(1.0, 0.5, 0.0));
  const Eigen::Vector4d got = detail::QuadXAchieved(m.u);
  EXPECT_NEAR(got[0], 0.5, 1e-12);                        // thrust untouched
  EXPECT_NEAR(got[1], std::sqrt(0.5) - 0.5, 1e-12);       // roll cut to 0.2071
  EXPECT_NEAR(got[2], 0.5, 1e-12);                        // pitch kept
  EXPECT_NEAR(m.u[2], 1.0, 1e-12);
  EXPECT_NEAR(m.u[3], 0.0, 1e-12);
}

// Without airmode the allocator never adds thrust to make room: at low thrust the roll is
// cut instead (0.1 thrust fits at most 0.1/sqrt(1/2) roll).
TEST(Px4Allocation, NeverAddsThrustWithoutAirmode) {
  const MixerOutput m = detail::MixQuadX(0.1, Eigen::Vector3d(0.5, 0.0, 0.0));
  const Eigen::Vector4d got = detail::QuadXAchieved(m.u);
  EXPECT_NEAR(got[0], 0.1, 1e-12);
  EXPECT_NEAR(got[1], 0.1 / std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(m.u[0], 0.0, 1e-12);
  EXPECT_NEAR(m.u[1], 0.2, 1e-12);
}

// Yaw gets 15 % headroom above full thrust, then thrust is cut to bring rotors back to 1.
TEST(Px4Allocation, YawHeadroomAtFullThrust) {
  const MixerOutput m = detail::MixQuadX(1.0, Eigen::Vector3d(0.0, 0.0, 0.3));
  const Eigen::Vector4d got = detail::QuadXAchieved(m.u);
  EXPECT_NEAR(m.u[0], 1.0, 1e-12);
  EXPECT_NEAR(m.u[1], 1.0, 1e-12);
  EXPECT_GT(got[3], 0.1);    // yaw partly delivered
  EXPECT_LT(got[0], 1.0);    // by cutting thrust
}

// Saturation flags from the unallocated torque (PX4 ControlAllocator + mc_rate_control): none
// while the torque is achieved, also when thrust desaturation puts rotors at a limit; the sign
// of what could not be delivered otherwise.
TEST(Px4Allocation, SaturationFlags) {
  const MixerOutput mid = detail::MixQuadX(0.5, Eigen::Vector3d(0.1, -0.1, 0.05));
  const MixerOutput full = detail::MixQuadX(1.0, Eigen::Vector3d(0.2, 0.0, 0.0));  // thrust cut, roll met
  const MixerOutput zero = detail::MixQuadX(0.0, Eigen::Vector3d::Zero());        // nothing asked
  for (const MixerOutput* m : {&mid, &full, &zero})
    for (int a = 0; a < 3; ++a) {
      EXPECT_FALSE(m->saturated_pos[a]);
      EXPECT_FALSE(m->saturated_neg[a]);
    }
  EXPECT_NEAR(*std::max_element(full.u.begin(), full.u.end()), 1.0, 1e-12);
  const MixerOutput roll = detail::MixQuadX(0.5, Eigen::Vector3d(1.5, 0.0, 0.0));   // beyond the range
  EXPECT_TRUE(roll.saturated_pos[0]);
  EXPECT_FALSE(roll.saturated_neg[0]);
  const MixerOutput pitch = detail::MixQuadX(0.5, Eigen::Vector3d(0.0, -1.5, 0.0));
  EXPECT_TRUE(pitch.saturated_neg[1]);
  EXPECT_FALSE(pitch.saturated_pos[1]);
  const MixerOutput yaw = detail::MixQuadX(0.1, Eigen::Vector3d(0.0, 0.0, -0.6));
  EXPECT_TRUE(yaw.saturated_neg[2]);
  EXPECT_FALSE(yaw.saturated_pos[2]);
}

// Over the desaturation sweep's grid: wherever the torque is achieved (to 1e-6), no flag; where
// an axis got less than asked (by > 1e-3), that axis is flagged in the direction of the shortfall.
TEST(Px4Allocation, FlagsMarkExactlyTheTorqueShortfall) {
  int achieved = 0, short_of = 0;
  for (int it = 0; it <= 10; ++it)
    for (int ix = -6; ix <= 6; ++ix)
      for (int iy = -6; iy <= 6; ++iy)
        for (int iz = -4; iz <= 4; ++iz) {
          const Eigen::Vector3d tau(ix / 4.0, iy / 4.0, iz / 4.0);
          const MixerOutput m = detail::MixQuadX(it / 10.0, tau);
          const Eigen::Vector3d got = detail::QuadXAchieved(m.u).tail<3>();
          const Eigen::Vector3d gap = tau - got;
          if (gap.norm() < 1e-6) {
            ++achieved;
            for (int a = 0; a < 3; ++a) EXPECT_FALSE(m.saturated_pos[a] || m.saturated_neg[a]);
          }
          for (int a = 0; a < 3; ++a) {
            if (gap[a] > 1e-3) {
              ++short_of;
              EXPECT_TRUE(m.saturated_pos[a] && !m.saturated_neg[a]);
            }
            if (gap[a] < -1e-3) {
              ++short_of;
              EXPECT_TRUE(m.saturated_neg[a] && !m.saturated_pos[a]);
            }
          }
        }
  EXPECT_GT(achieved, 100);
  EXPECT_GT(short_of, 1000);
}

// Non-finite allocator inputs are treated as zero.
TEST(Px4Allocation, NonFiniteInputs) {
  const MixerOutput m = detail::MixQuadX(kNaN, Eigen::Vector3d(kNaN, 0.1, kNaN));
  const MixerOutput ref = detail::MixQuadX(0.0, Eigen::Vector3d(0.0, 0.1, 0.0));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(m.u[i], ref.u[i]);
}

}  // namespace
}  // namespace isim::control
