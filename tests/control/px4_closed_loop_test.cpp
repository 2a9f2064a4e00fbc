// Closed-loop check of the cascade against a minimal quad-X rigid body written here (spec
// section 6, NED/FRD). It is an independent end-to-end check of every sign convention (thrust
// direction, tilt, mixer roll/pitch/yaw, yaw feed-forward) and of loop stability with PX4's
// default gains; it is not sim/'s plant and its inertia is an assumption stated below.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "isim/control/px4_cascade.hpp"

namespace isim::control {
namespace {

constexpr double kG = 9.80665;
constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Paper-like interceptor: m, T_max, motor lag from spec section 6; arm, k_m, inertia assumed.
struct ToyVehicle {
  double mass_kg = 1.1;
  double thrust_max_N = 11.5;              // per rotor
  double motor_tau_s = 0.03;
  double arm_m = 0.15;                     // centre to rotor
  double km_m = 0.016;                     // yaw moment per thrust
  Eigen::Vector3d inertia_kgm2{0.01, 0.01, 0.018};
  double drag_Ns_per_m = 0.05;             // linear drag
};

struct ToyState {
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();         // m/s NED
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();         // rad/s FRD
  std::array<double, 4> rotor{};                         // lagged commands, 0..1
};

// One explicit Euler step of the rigid body with first-order rotor lag.
void Step(const ToyVehicle& veh, const std::array<double, 4>& u, double dt, ToyState* s) {
  // Rotor order and spin of PX4 4001_quad_x: r0 FR CCW, r1 RL CCW, r2 FL CW, r3 RR CW.
  const double a = veh.arm_m / std::sqrt(2.0);
  const Eigen::Vector3d pos[4] = {{a, a, 0}, {-a, -a, 0}, {a, -a, 0}, {-a, a, 0}};
  const double spin[4] = {1.0, 1.0, -1.0, -1.0};
  double thrust = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (int i = 0; i < 4; ++i) {
    s->rotor[i] += dt * (u[i] - s->rotor[i]) / veh.motor_tau_s;
    const double t_i = veh.thrust_max_N * s->rotor[i];
    thrust += t_i;
    torque += pos[i].cross(Eigen::Vector3d(0, 0, -t_i));
    torque.z() += spin[i] * veh.km_m * t_i;
  }
  const Eigen::Vector3d acc = Eigen::Vector3d(0, 0, kG) +
                              (s->q_WB * Eigen::Vector3d(0, 0, -thrust)) / veh.mass_kg -
                              veh.drag_Ns_per_m / veh.mass_kg * s->v_W;
  const Eigen::Vector3d& j = veh.inertia_kgm2;
  const Eigen::Vector3d w_dot =
      (torque - s->w_B.cross(j.cwiseProduct(s->w_B))).cwiseQuotient(j);
  s->v_W += dt * acc;
  const Eigen::Quaterniond dq(0.0, s->w_B.x(), s->w_B.y(), s->w_B.z());
  Eigen::Quaterniond q = s->q_WB;
  q.coeffs() += 0.5 * dt * (s->q_WB * dq).coeffs();
  s->q_WB = q.normalized();
  s->w_B += dt * w_dot;
}

// Multi-rate closed loop: rate+allocation 800 Hz, attitude 200 Hz, velocity 100 Hz, physics
// 3200 Hz. Calls observe(t, state) after each rate tick.
template <class Observe>
void Fly(Px4Cascade* c, const ToyVehicle& veh, ToyState* s, double duration_s, Observe observe) {
  const double dt_rate = 1.0 / 800.0;
  const int n = static_cast<int>(duration_s / dt_rate);
  for (int k = 0; k < n; ++k) {
    VehicleEstimate est;
    est.v_W_mps = s->v_W;
    est.q_WB = s->q_WB;
    est.w_B_radps = s->w_B;
    if (k % 8 == 0) c->UpdateVelocity(est, 8 * dt_rate);
    if (k % 4 == 0) c->UpdateAttitude(est);
    const MixerOutput& m = c->UpdateRate(est, dt_rate);
    for (int j = 0; j < 4; ++j) Step(veh, m.u, dt_rate / 4, s);
    observe((k + 1) * dt_rate, *s);
  }
}

Px4Params VehicleParams(const ToyVehicle& veh) {
  Px4Params p;
  p.MPC_THR_HOVER = veh.mass_kg * kG / (4 * veh.thrust_max_N);  // 0.2345
  p.MPC_XY_VEL_MAX = 20.0;                                      // interceptor vehicle file
  return p;
}

double Tilt(const Eigen::Quaterniond& q) {
  return std::acos(std::clamp((q * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

// A state at rest with the rotors at the cascade's hover thrust, and a zero-velocity setpoint
// with the given yaw and yaw rate.
ToyState AtHover(Px4Cascade* c, double yaw_rad, double yaw_rate_radps = kNaN) {
  ToyState s;
  s.rotor.fill(c->params().MPC_THR_HOVER);
  OffboardSetpoint sp;
  sp.v_W_mps.setZero();
  sp.yaw_rad = yaw_rad;
  sp.yaw_rate_radps = yaw_rate_radps;
  c->SetOffboardSetpoint(sp);
  return s;
}

// Starting at rest at hover thrust, a zero setpoint keeps the vehicle still and level.
TEST(Px4ClosedLoop, HoverIsEquilibrium) {
  const ToyVehicle veh;
  Px4Cascade c(VehicleParams(veh));
  ToyState s = AtHover(&c, 0.0);
  double max_speed = 0.0, max_tilt = 0.0;
  Fly(&c, veh, &s, 3.0, [&](double, const ToyState& st) {
    max_speed = std::max(max_speed, st.v_W.norm());
    max_tilt = std::max(max_tilt, Tilt(st.q_WB));
  });
  EXPECT_LT(max_speed, 1e-6);
  EXPECT_LT(max_tilt, 1e-6);
}

// 0 -> 15 m/s steps north and east with PX4 default gains: 95 % reached within 4 s, overshoot
// under 5 %, no oscillation (at most 3 crossings of a +-0.05 m/s band), tilt within
// MPC_TILTMAX_AIR (+ a transient degree), altitude and the other axis held.
TEST(Px4ClosedLoop, TracksFifteenMetrePerSecondStep) {
  const ToyVehicle veh;
  for (int axis : {0, 1}) {
    Px4Cascade c(VehicleParams(veh));
    ToyState s;
    s.rotor.fill(c.params().MPC_THR_HOVER);
    OffboardSetpoint sp;
    sp.v_W_mps = Eigen::Vector3d::Zero();
    sp.v_W_mps[axis] = 15.0;
    sp.yaw_rad = 0.0;
    c.SetOffboardSetpoint(sp);
    double peak = 0.0, t_reach = -1.0, max_tilt = 0.0, max_vz = 0.0, max_cross = 0.0;
    int crossings = 0;
    double prev_err = -15.0;
    Fly(&c, veh, &s, 10.0, [&](double t, const ToyState& st) {
      const double v = st.v_W[axis];
      peak = std::max(peak, v);
      if (t_reach < 0.0 && v > 0.95 * 15.0) t_reach = t;
      max_tilt = std::max(max_tilt, Tilt(st.q_WB));
      max_vz = std::max(max_vz, std::abs(st.v_W.z()));
      max_cross = std::max(max_cross, std::abs(st.v_W[1 - axis]));
      const double err = v - 15.0;
      if ((err > 0.05 && prev_err <= 0.05) || (err < -0.05 && prev_err >= -0.05)) ++crossings;
      if (std::abs(err) > 0.05) prev_err = err;
    });
    EXPECT_GT(t_reach, 0.0) << "axis " << axis;
    EXPECT_LT(t_reach, 4.0) << "axis " << axis;
    EXPECT_LT(peak, 15.0 * 1.05) << "axis " << axis;
    EXPECT_LE(crossings, 3) << "axis " << axis;
    // The integral still settles toward the drag compensation: a slow, monotone tail.
    EXPECT_NEAR(s.v_W[axis], 15.0, 0.1) << "axis " << axis;
    EXPECT_LT(max_tilt, (c.params().MPC_TILTMAX_AIR + 1.0) * kPi / 180.0);
    EXPECT_LT(max_vz, 0.5);
    EXPECT_LT(max_cross, 0.05);
  }
}

// A yaw setpoint and a yaw-rate-only setpoint both turn the vehicle the commanded way.
TEST(Px4ClosedLoop, YawSetpointAndYawRate) {
  const ToyVehicle veh;
  {
    Px4Cascade c(VehicleParams(veh));
    ToyState s = AtHover(&c, 1.0);
    Fly(&c, veh, &s, 5.0, [](double, const ToyState&) {});
    EXPECT_NEAR(detail::YawOf(s.q_WB), 1.0, 0.01);
  }
  {
    Px4Cascade c(VehicleParams(veh));
    ToyState s = AtHover(&c, kNaN, 0.5);
    Fly(&c, veh, &s, 2.0, [](double, const ToyState&) {});
    EXPECT_NEAR(s.w_B.z(), 0.5, 0.05);
    EXPECT_NEAR(detail::YawOf(s.q_WB), 1.0, 0.1);  // ~0.5 rad/s * 2 s, minus spin-up lag
  }
}

}  // namespace
}  // namespace isim::control
