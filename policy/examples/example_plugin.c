/* Example InterceptSim policy plug-in, in plain C: pursuit plus proportional yaw.
 *
 *   v_G = s * (p̄x, p̄y, 1) / |(p̄x, p̄y, 1)|   with s = the commanded forward speed
 *   ω_y = k * p_x                               with p_x the target's x in pixels
 *
 * i.e. fly along the line of sight to the target at the commanded speed and turn towards it.
 * When the target is not valid it flies straight ahead at s and does not turn.
 *
 * Config string: space- or comma-separated key=value pairs.
 *   k=0.002     yaw gain, rad/s per pixel (default 0.002, the paper's)
 *   throw=N     fail on the N-th act() call (N >= 1), for testing the error path
 *
 * Build (from the repository root):
 *   gcc -std=c99 -O2 -shared -fPIC -Wall -Wextra -Ipolicy/include \
 *       policy/examples/example_plugin.c -o libexample_plugin.so -lm
 */
#define _POSIX_C_SOURCE 200809L /* strtok_r */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "isim/policy/plugin_abi.h"

/* One instance: the parameters plus a call counter. No globals, so instances are independent. */
typedef struct {
  double k_radps_per_px; /* yaw gain */
  long throw_at;         /* fail on this act() call; 0 = never */
  long calls;            /* act() calls so far */
} example_policy;

int isim_policy_abi_version(void) { return ISIM_POLICY_ABI_VERSION; }

/* Parses "key=value" pairs into p; returns 0, or -1 with a message in err. */
static int parse_config(const char* config, example_policy* p, char* err, size_t err_len) {
  char buf[512];
  char* save = NULL;
  char* tok;
  if (strlen(config) >= sizeof buf) {
    snprintf(err, err_len, "config too long (max %zu characters)", sizeof buf - 1);
    return -1;
  }
  strcpy(buf, config);
  for (tok = strtok_r(buf, " ,\t\n", &save); tok; tok = strtok_r(NULL, " ,\t\n", &save)) {
    char* eq = strchr(tok, '=');
    char* end = NULL;
    if (!eq) {
      snprintf(err, err_len, "config entry '%s' is not key=value", tok);
      return -1;
    }
    *eq = '\0';
    if (strcmp(tok, "k") == 0) {
      p->k_radps_per_px = strtod(eq + 1, &end);
      if (end == eq + 1 || *end != '\0' || !isfinite(p->k_radps_per_px)) {
        snprintf(err, err_len, "config k: '%s' is not a number", eq + 1);
        return -1;
      }
    } else if (strcmp(tok, "throw") == 0) {
      p->throw_at = strtol(eq + 1, &end, 10);
      if (end == eq + 1 || *end != '\0' || p->throw_at < 0) {
        snprintf(err, err_len, "config throw: '%s' is not a call count >= 0", eq + 1);
        return -1;
      }
    } else {
      snprintf(err, err_len, "unknown config key '%s' (known: k, throw)", tok);
      return -1;
    }
  }
  return 0;
}

void* isim_policy_create(const char* config, uint64_t seed, char* err, size_t err_len) {
  example_policy* p = (example_policy*)calloc(1, sizeof *p);
  (void)seed; /* this policy is deterministic */
  if (!p) {
    snprintf(err, err_len, "out of memory");
    return NULL;
  }
  p->k_radps_per_px = 0.002;
  if (parse_config(config, p, err, err_len) != 0) {
    free(p);
    return NULL;
  }
  return p;
}

int isim_policy_act(void* self, const isim_observation* obs, isim_action* act, char* err,
                    size_t err_len) {
  example_policy* p = (example_policy*)self;
  const double s = obs->forward_speed_cmd_mps;
  p->calls++;
  if (p->throw_at > 0 && p->calls >= p->throw_at) {
    snprintf(err, err_len, "example plug-in: failing on call %ld as configured", p->calls);
    return 1;
  }
  if (!obs->target_valid) {
    /* Target lost: straight ahead, no turn. */
    act->v_G_mps[0] = 0.0;
    act->v_G_mps[1] = 0.0;
    act->v_G_mps[2] = s;
    act->yaw_rate_radps = 0.0;
    return 0;
  }
  {
    /* Line of sight in the gimbal frame is (p̄x, p̄y, 1); fly along it at speed s. */
    const double n = sqrt(obs->p_bar[0] * obs->p_bar[0] + obs->p_bar[1] * obs->p_bar[1] + 1.0);
    act->v_G_mps[0] = s * obs->p_bar[0] / n;
    act->v_G_mps[1] = s * obs->p_bar[1] / n;
    act->v_G_mps[2] = s / n;
    act->yaw_rate_radps = p->k_radps_per_px * obs->p_px[0];
  }
  return 0;
}

void isim_policy_destroy(void* self) { free(self); }
