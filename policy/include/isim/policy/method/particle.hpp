// The paper's simplified simulation (Eq. partcle_sim_model): velocity commands are executed
// instantly, omega_y = 0 (configurable), v_z fixed:
//   c_z'    = -v_z
//   pbar_x' = -v_x / c_z + pbar_x v_z / c_z
//   pbar_y' = -v_y / c_z + pbar_y v_z / c_z
// (the general form keeps the omega_y terms of Eq. imageJacobianMatrix_small). Integrated with
// fixed-step RK4 from c_z0 down to c_z_stop exactly (c_z' is constant, so the end time is known).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "isim/base/serialize.hpp"

namespace isim::policy::method {

struct ParticleInitialState {
  double c_z_m = 30;  // object distance (m)
  double pbar_x = 0;  // normalised gimbal image coordinates (-)
  double pbar_y = 0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("c_z_m", &c_z_m, Bounds::Positive());
    a->Visit("pbar_x", &pbar_x);
    a->Visit("pbar_y", &pbar_y);
  }
};

struct ParticleConfig {
  double v_z_mps = 15;        // speed along the gimbal optical axis
  double omega_y_radps = 0;   // gimbal yaw rate (the paper: 0)
  double c_z_stop_m = 0.5;    // end of the run (the figures' "at c_z = 0.5 m")
  double fixed_c_z_m = 10;    // the distance fed to the policy in the "fixed" mode
  double dt_s = 1e-3;         // RK4 step (shortened so the last step lands on c_z_stop)
  int output_every = 10;      // write every n-th step (and always the last)
  // The paper's six initial states (commented table table_init_state).
  std::vector<ParticleInitialState> initial_states = {
      {30, 0.05, -0.5}, {40, 0.5, -0.75}, {50, 0.85, -0.5},
      {25, -0.35, 0.2}, {35, -0.7, 0.6},  {45, -0.9, 0.8}};

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit("v_z_mps", &v_z_mps, Bounds::Positive());
    a->Visit("omega_y_radps", &omega_y_radps);
    a->Visit("c_z_stop_m", &c_z_stop_m, Bounds::Positive());
    a->Visit("fixed_c_z_m", &fixed_c_z_m, Bounds::Positive());
    a->Visit("dt_s", &dt_s, Bounds::Open(0.0, 1.0));
    a->Visit("output_every", &output_every, Bounds::Closed(1, 1e9));
    a->Visit("initial_states", &initial_states);
  }
};

struct ParticleSample {
  double t_s, c_z_m, pbar_x, pbar_y, v_x_mps, v_y_mps;
};

struct ParticleRun {
  int index = 0;                    // 1-based initial state number
  std::string c_z_mode;             // "true" or "fixed"
  ParticleInitialState init;
  std::vector<ParticleSample> samples;
  double final_abs_px = 0, final_abs_py = 0;  // at c_z = c_z_stop
  std::string status = "ok";        // "ok", or why the run ended early ("non-finite state")
};

// (pbar_x, pbar_y, v_z, c_z fed to the policy) -> (v_x, v_y) in m/s.
using LateralCommand = std::function<Eigen::Vector2d(double, double, double, double)>;

// One run. fixed_c_z: feed cfg.fixed_c_z_m to the policy instead of the true c_z.
ParticleRun SimulateParticle(const ParticleConfig& cfg, const ParticleInitialState& init,
                             const LateralCommand& policy, bool fixed_c_z, int index = 0);

}  // namespace isim::policy::method
