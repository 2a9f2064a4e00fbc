// The simplified simulation (Eq. partcle_sim_model) against closed-form trajectories.
#include <cmath>

#include <gtest/gtest.h>

#include "isim/policy/method/particle.hpp"
#include "isim/base/errors.hpp"

namespace isim::policy::method {
namespace {

// The exact policy of the dataset condition (omega_y = 0): v = pbar (v_z + eta c_z_fed).
LateralCommand ExactPolicy(double eta) {
  return [eta](double px, double py, double vz, double cz) {
    return Eigen::Vector2d(px * (vz + eta * cz), py * (vz + eta * cz));
  };
}

TEST(SimulateParticle, TrueDistanceMatchesExponentialDecay) {
  // Fed the true c_z: pbar' = -eta pbar, so pbar(T) = pbar0 exp(-eta T), T = (c_z0 - stop) / v_z.
  const ParticleConfig cfg;
  for (const auto& init : cfg.initial_states) {
    const ParticleRun r = SimulateParticle(cfg, init, ExactPolicy(2.0), false, 1);
    const double T = (init.c_z_m - cfg.c_z_stop_m) / cfg.v_z_mps;
    ASSERT_EQ(r.status, "ok");
    EXPECT_NEAR(r.final_abs_px, std::abs(init.pbar_x) * std::exp(-2.0 * T), 1e-9);
    EXPECT_NEAR(r.final_abs_py, std::abs(init.pbar_y) * std::exp(-2.0 * T), 1e-9);
    EXPECT_DOUBLE_EQ(r.samples.back().c_z_m, cfg.c_z_stop_m);
    EXPECT_NEAR(r.samples.back().t_s, T, 1e-12);
  }
}

TEST(SimulateParticle, FixedDistanceMatchesPowerLaw) {
  // Fed c_f: pbar' = -eta c_f pbar / c_z with c_z' = -v_z, so pbar = pbar0 (c_z/c_z0)^(eta c_f/v_z).
  const ParticleConfig cfg;
  for (const auto& init : cfg.initial_states) {
    const ParticleRun r = SimulateParticle(cfg, init, ExactPolicy(2.0), true, 1);
    const double k = 2.0 * cfg.fixed_c_z_m / cfg.v_z_mps;
    const double expect = std::pow(cfg.c_z_stop_m / init.c_z_m, k);
    EXPECT_NEAR(r.final_abs_px, std::abs(init.pbar_x) * expect, 1e-8);
    EXPECT_NEAR(r.final_abs_py, std::abs(init.pbar_y) * expect, 1e-8);
  }
}

TEST(SimulateParticle, HalvingTheStepChangesLittle) {
  // A nonlinear policy (saturating): RK4 at dt and dt/2 agree to 1e-8.
  const LateralCommand pol = [](double px, double py, double vz, double cz) {
    return Eigen::Vector2d(20 * std::tanh(px * (vz + 2 * cz) / 20), 20 * std::tanh(py * (vz + 2 * cz) / 20));
  };
  ParticleConfig a;
  ParticleConfig b = a;
  b.dt_s = a.dt_s / 2;
  for (const auto& init : a.initial_states) {
    const ParticleRun ra = SimulateParticle(a, init, pol, false), rb = SimulateParticle(b, init, pol, false);
    EXPECT_NEAR(ra.final_abs_px, rb.final_abs_px, 1e-8);
    EXPECT_NEAR(ra.final_abs_py, rb.final_abs_py, 1e-8);
  }
}

TEST(SimulateParticle, NonFinitePolicyEndsTheRunWithAReason) {
  const LateralCommand bad = [](double, double, double, double cz) {
    return Eigen::Vector2d(cz < 10 ? std::nan("") : 0.0, 0.0);
  };
  const ParticleConfig cfg;
  const ParticleRun r = SimulateParticle(cfg, {30, 0.1, 0.1}, bad, false);
  EXPECT_EQ(r.status, "non-finite state");
  EXPECT_THROW(SimulateParticle(cfg, {0.4, 0.1, 0.1}, bad, false), InputError);
}

}  // namespace
}  // namespace isim::policy::method
