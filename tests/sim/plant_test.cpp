// Plant dynamics against analytic expectations: hover equilibrium, free fall, J^-1 tau, rotor lag.
#include <cmath>

#include <gtest/gtest.h>

#include "isim/sim/integrator.hpp"
#include "isim/sim/plant.hpp"
#include "start_integrator.hpp"

namespace isim::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::array<double, kStateSize> Derivative(const VehicleParams& p, const PlantState& s,
                                          const PlantInput& in) {
  std::array<double, kStateSize> x{}, xd{};
  s.Pack(x.data());
  Dynamics(p, x.data(), in, xd.data());
  return xd;
}

// The default vehicle without air drag: a free fall is then exactly g.
VehicleParams DragFree() {
  VehicleParams p;
  p.drag_linear_Nspm.setZero();
  p.drag_quadratic_Ns2pm2.setZero();
  return p;
}

TEST(Plant, HoverIsEquilibrium) {
  const VehicleParams p;
  PlantState s;
  s.p_W_m = {3, -2, -15};
  s.q_WB = QuatFromRPY(0, 0, 0.7);  // any heading
  s.rotor.fill(p.HoverCommand());
  PlantInput in;
  in.u = s.rotor;
  const auto xd = Derivative(p, s, in);
  const Eigen::Vector3d a(xd[kVel], xd[kVel + 1], xd[kVel + 2]);
  const Eigen::Vector3d wd(xd[kRate], xd[kRate + 1], xd[kRate + 2]);
  EXPECT_LT(a.norm(), 1e-9);
  EXPECT_LT(wd.norm(), 1e-9);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(xd[kQuat + i], 0.0);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(xd[kRotor + i], 0.0);

  // Held for 5 s by CVODE, the attitude stays put and the vehicle does not move.
  IntegratorConfig cfg;
  auto integ = StartFrom(MakeIntegrator(cfg, p), s);
  ASSERT_EQ(integ->Advance(5.0, in, kInf), AdvanceStatus::kOk);
  const PlantState e = StateOf(*integ);
  EXPECT_LT(e.q_WB.angularDistance(s.q_WB), 1e-9);
  EXPECT_LT((e.p_W_m - s.p_W_m).norm(), 1e-6);
  EXPECT_LT(e.w_B_radps.norm(), 1e-9);
}

TEST(Plant, FreeFallMatchesGravity) {
  const VehicleParams p = DragFree();
  PlantState s;
  s.p_W_m = {0, 0, -100};
  s.q_WB = QuatFromRPY(0.3, -0.2, 1.0);  // attitude is irrelevant with rotors off
  PlantInput in;  // u = 0, rotors already stopped
  const auto xd = Derivative(p, s, in);
  EXPECT_NEAR(xd[kVel + 0], 0.0, 1e-12);
  EXPECT_NEAR(xd[kVel + 1], 0.0, 1e-12);
  EXPECT_NEAR(xd[kVel + 2], p.gravity_mps2, 1e-12);

  IntegratorConfig cfg;
  auto integ = StartFrom(MakeIntegrator(cfg, p), s);
  ASSERT_EQ(integ->Advance(2.0, in, kInf), AdvanceStatus::kOk);
  const PlantState e = StateOf(*integ);
  EXPECT_NEAR(e.v_W_mps.z(), p.gravity_mps2 * 2.0, 1e-6);
  EXPECT_NEAR(e.p_W_m.z(), -100 + 0.5 * p.gravity_mps2 * 4.0, 1e-6);
}

TEST(Plant, FreeFallStopsAtGroundContact) {
  const VehicleParams p = DragFree();
  PlantState s;
  s.p_W_m = {0, 0, -5};
  for (const char* type : {"cvode", "rk4"}) {
    IntegratorConfig cfg;
    cfg.type = type;
    auto integ = StartFrom(MakeIntegrator(cfg, p), s);
    ASSERT_EQ(integ->Advance(3.0, PlantInput{}, 0.0), AdvanceStatus::kGroundContact) << type;
    // Contact time of a 5 m drop: sqrt(2 h / g).
    EXPECT_NEAR(integ->time(), std::sqrt(2 * 5.0 / p.gravity_mps2), 1e-4) << type;
    EXPECT_NEAR(integ->state()[kPos + 2], 0.0, 1e-4) << type;
  }
}

// Rotor states whose thrust differences give a pure torque about one body axis.
struct TorqueCase {
  int axis;
  std::array<double, 4> sign;
};

TEST(Plant, PureTorqueGivesInverseInertiaTimesTorque) {
  const VehicleParams p;
  const double d = p.arm_m / std::sqrt(2.0), delta = 0.05, h = p.HoverCommand();
  // Torque per unit delta, from the geometry: arm projections (roll, pitch) or k_m (yaw).
  const TorqueCase cases[] = {{0, {-1, 1, 1, -1}}, {1, {1, -1, 1, -1}}, {2, {1, 1, -1, -1}}};
  for (const auto& c : cases) {
    PlantState s;
    for (int i = 0; i < 4; ++i) s.rotor[i] = h + delta * c.sign[i];
    PlantInput in;
    in.u = s.rotor;
    const auto xd = Derivative(p, s, in);
    const double lever = c.axis < 2 ? d : p.rotor_torque_coeff_m;
    const double tau = lever * p.rotor_thrust_max_N * 4 * delta;
    for (int ax = 0; ax < 3; ++ax) {
      const double expected = ax == c.axis ? tau / p.inertia_kgm2[ax] : 0.0;
      EXPECT_NEAR(xd[kRate + ax], expected, 1e-9) << "case axis " << c.axis << " component " << ax;
    }
    // The collective is unchanged, so a pure torque leaves the vehicle hovering.
    EXPECT_NEAR(xd[kVel + 2], 0.0, 1e-9);
  }
}

TEST(Plant, GyroscopicTermMatchesEuler) {
  // Torque-free rotation about two axes: J wdot = -w x J w.
  VehicleParams p;
  p.rot_damping_Nmspr.setZero();
  PlantState s;
  s.w_B_radps = {1.0, -2.0, 0.5};
  s.rotor.fill(p.HoverCommand());
  PlantInput in;
  in.u = s.rotor;
  const auto xd = Derivative(p, s, in);
  const Eigen::Vector3d J = p.inertia_kgm2, w = s.w_B_radps;
  const Eigen::Vector3d expected = (-w.cross(J.cwiseProduct(w))).cwiseQuotient(J);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(xd[kRate + i], expected[i], 1e-12);
}

TEST(Plant, RotorStepReaches63PercentAtTimeConstant) {
  const VehicleParams p;
  for (const char* type : {"cvode", "rk4"}) {
    IntegratorConfig cfg;
    cfg.type = type;
    PlantState s;
    s.p_W_m = {0, 0, -1000};
    auto integ = StartFrom(MakeIntegrator(cfg, p), s);
    PlantInput in;
    in.u.fill(1.0);
    ASSERT_EQ(integ->Advance(p.rotor_time_constant_s, in, kInf), AdvanceStatus::kOk);
    const PlantState e = StateOf(*integ);
    const Wrench w = ComputeWrench(p, e, in);
    const double thrust = -(e.q_WB.conjugate() * (w.force_W_N - Eigen::Vector3d(0, 0, p.mass_kg * p.gravity_mps2))).z();
    const double final_thrust = 4 * p.rotor_thrust_max_N;
    EXPECT_NEAR(thrust / final_thrust, 0.632, 0.02 * 0.632) << type;
    EXPECT_NEAR(e.rotor[0], 1 - std::exp(-1.0), 1e-6) << type;
  }
}

TEST(Plant, DragOpposesWindRelativeVelocity) {
  const VehicleParams p;
  PlantState s;
  s.rotor.fill(p.HoverCommand());
  PlantInput in;
  in.u = s.rotor;
  in.wind_W_mps = {0, 5, 0};  // 5 m/s wind from the west, vehicle at rest
  const Wrench w = ComputeWrench(p, s, in);
  const double v = 5.0;
  EXPECT_NEAR(w.force_W_N.y(), p.drag_linear_Nspm.y() * v + p.drag_quadratic_Ns2pm2.y() * v * v, 1e-9);
  EXPECT_NEAR(w.force_W_N.x(), 0.0, 1e-12);
}

TEST(Plant, EulerRoundTrip) {
  for (double r : {-1.0, 0.0, 0.4})
    for (double pch : {-1.2, 0.0, 0.7})
      for (double y : {-3.0, 0.0, 2.5}) {
        const Eigen::Vector3d e = EulerRPY(QuatFromRPY(r, pch, y));
        EXPECT_NEAR(e.x(), r, 1e-12);
        EXPECT_NEAR(e.y(), pch, 1e-12);
        EXPECT_NEAR(e.z(), y, 1e-12);
      }
  EXPECT_NEAR(TiltAngle(QuatFromRPY(0.3, 0, 1.0)), 0.3, 1e-12);
}

}  // namespace
}  // namespace isim::sim
