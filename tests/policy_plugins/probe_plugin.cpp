// A C++ plug-in for the loader tests: act echoes what the host passed in and throws a C++
// exception when asked to (obs.t_s < 0), to check seeds, the C mirror and the exception path.
#include <cstdint>
#include <stdexcept>

#include "isim/policy/plugin_abi.h"

namespace {
struct Probe {
  std::uint64_t seed;
};
}  // namespace

extern "C" {

int isim_policy_abi_version(void) { return ISIM_POLICY_ABI_VERSION; }

void* isim_policy_create(const char*, uint64_t seed, char*, size_t) { return new Probe{seed}; }

// v_G = (seed, c_z_source, target_valid), yaw rate = t_s; throws for t_s < 0.
int isim_policy_act(void* self, const isim_observation* obs, isim_action* act, char*, size_t) {
  if (obs->t_s < 0) throw std::runtime_error("probe plug-in: negative time");
  act->v_G_mps[0] = static_cast<double>(static_cast<Probe*>(self)->seed);
  act->v_G_mps[1] = obs->c_z_source;
  act->v_G_mps[2] = obs->target_valid;
  act->yaw_rate_radps = obs->t_s;
  return 0;
}

void isim_policy_destroy(void* self) { delete static_cast<Probe*>(self); }

}  // extern "C"
