#include "isim/policy/method/particle.hpp"

#include <cmath>

#include "isim/base/errors.hpp"
#include "isim/render/image_kinematics.hpp"

namespace isim::policy::method {

ParticleRun SimulateParticle(const ParticleConfig& cfg, const ParticleInitialState& init,
                             const LateralCommand& policy, bool fixed_c_z, int index) {
  ParticleRun run;
  run.index = index;
  run.c_z_mode = fixed_c_z ? "fixed" : "true";
  run.init = init;
  if (!(init.c_z_m > cfg.c_z_stop_m))
    throw InputError("particle: initial c_z_m " + std::to_string(init.c_z_m) +
                     " must exceed c_z_stop_m " + std::to_string(cfg.c_z_stop_m));
  const double vz = cfg.v_z_mps, wy = cfg.omega_y_radps;
  // State s = (c_z, pbar_x, pbar_y); the policy sees the stage's state.
  auto command = [&](const Eigen::Vector3d& s) {
    return policy(s(1), s(2), vz, fixed_c_z ? cfg.fixed_c_z_m : s(0));
  };
  auto deriv = [&](const Eigen::Vector3d& s) {
    const Eigen::Vector2d v = command(s);
    const double cz = s(0), px = s(1), py = s(2);
    return Eigen::Vector3d(-vz, render::ImageRateX(px, v(0), vz, cz, wy),
                           render::ImageRateY(px, py, v(1), vz, cz, wy));
  };
  const double T = (init.c_z_m - cfg.c_z_stop_m) / vz;
  const long long steps = std::max<long long>(1, static_cast<long long>(std::ceil(T / cfg.dt_s - 1e-9)));
  const double h = T / static_cast<double>(steps);
  Eigen::Vector3d s(init.c_z_m, init.pbar_x, init.pbar_y);
  auto record = [&](double t) {
    const Eigen::Vector2d v = command(s);
    run.samples.push_back({t, s(0), s(1), s(2), v(0), v(1)});
  };
  record(0.0);
  for (long long i = 1; i <= steps; ++i) {
    const Eigen::Vector3d k1 = deriv(s);
    const Eigen::Vector3d k2 = deriv(s + 0.5 * h * k1);
    const Eigen::Vector3d k3 = deriv(s + 0.5 * h * k2);
    const Eigen::Vector3d k4 = deriv(s + h * k3);
    s += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (i == steps) s(0) = cfg.c_z_stop_m;  // c_z is linear in t: remove round-off at the end
    if (!s.allFinite()) {
      run.status = "non-finite state";
      break;
    }
    if (i % cfg.output_every == 0 || i == steps) record(h * static_cast<double>(i));
  }
  run.final_abs_px = std::abs(s(1));
  run.final_abs_py = std::abs(s(2));
  return run;
}

}  // namespace isim::policy::method
