// A policy plug-in that fails on purpose, for the faults-in-the-loop tests. Each run's mode is
// seed % 4 (the host passes the run's seed), or fixed by the config "mode=<name>":
//   0 ok      steer towards the target in the image (a working policy)
//   1 nan     return a NaN velocity
//   2 throw   throw a C++ exception out of act
//   3 status  return an error status with a message
// Faults begin 0.5 s after the policy's first tick, mid-flight.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "isim/policy/plugin_abi.h"

namespace {
struct Fault {
  int mode = 0;
  double t_first = -1;
};
}  // namespace

extern "C" {

int isim_policy_abi_version(void) { return ISIM_POLICY_ABI_VERSION; }

void* isim_policy_create(const char* config, uint64_t seed, char* err, size_t err_len) {
  auto* f = new Fault;
  f->mode = static_cast<int>(seed % 4);
  const char* names[] = {"ok", "nan", "throw", "status"};
  if (std::strncmp(config, "mode=", 5) == 0) {
    f->mode = -1;
    for (int i = 0; i < 4; ++i)
      if (std::strcmp(config + 5, names[i]) == 0) f->mode = i;
    if (f->mode < 0) {
      std::snprintf(err, err_len, "fault plug-in: unknown config '%s'", config);
      delete f;
      return nullptr;
    }
  }
  return f;
}

int isim_policy_act(void* self, const isim_observation* obs, isim_action* act, char* err, size_t err_len) {
  auto* f = static_cast<Fault*>(self);
  if (f->t_first < 0) f->t_first = obs->t_s;
  const bool faulty = obs->t_s - f->t_first >= 0.5;
  if (faulty && f->mode == 2) throw std::runtime_error("fault plug-in: thrown on purpose");
  if (faulty && f->mode == 3) {
    std::snprintf(err, err_len, "fault plug-in: error status on purpose at t=%.3f s", obs->t_s);
    return 7;
  }
  const double v = obs->forward_speed_cmd_mps;
  act->v_G_mps[0] = obs->target_valid ? v * obs->p_bar[0] : 0.0;
  act->v_G_mps[1] = obs->target_valid ? v * obs->p_bar[1] : 0.0;
  act->v_G_mps[2] = v;
  act->yaw_rate_radps = obs->target_valid ? 2.0 * obs->p_bar[0] : 0.0;
  if (faulty && f->mode == 1) act->v_G_mps[1] = std::nan("");
  return 0;
}

void isim_policy_destroy(void* self) { delete static_cast<Fault*>(self); }

}  // extern "C"
