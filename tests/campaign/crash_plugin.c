/* A policy plug-in that crashes the process on a chosen run, for the crash-journal tests of the
 * batch (crash_resume_test.cpp). Built twice from this file:
 *   isim_test_plugin_crash    (ISIM_TEST_CRASH defined) crashes as its config says;
 *   isim_test_plugin_nocrash  the same policy, never crashes: the reference campaign.
 * The policy is the example plug-in's pursuit law (policy/examples/example_plugin.c, k = 0.002).
 *
 * Config: space-separated key=value pairs.
 *   crash_seed=N  crash in the instance created with seed N (a run's seed; never 0, the seed of
 *                 the instance the batch creates to check the plug-in before any run)
 *   crash_call=M  on its M-th act() call (default 10: in the middle of the approach)
 *   crash=KIND    segv (default: a write through a null pointer), stack (a runaway recursion
 *                 that overflows the thread's stack) or abort */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "isim/policy/plugin_abi.h"

typedef struct {
  unsigned long long seed;
  unsigned long long crash_seed; /* 0: never */
  long crash_call;
  char crash[16];
  long calls;
} crash_policy;

int isim_policy_abi_version(void) { return ISIM_POLICY_ABI_VERSION; }

void* isim_policy_create(const char* config, uint64_t seed, char* err, size_t err_len) {
  char buf[256];
  char* save = NULL;
  char* tok;
  crash_policy* p = (crash_policy*)calloc(1, sizeof *p);
  if (!p || strlen(config) >= sizeof buf) {
    snprintf(err, err_len, p ? "config too long" : "out of memory");
    free(p);
    return NULL;
  }
  p->seed = seed;
  p->crash_call = 10;
  strcpy(p->crash, "segv");
  strcpy(buf, config);
  for (tok = strtok_r(buf, " ", &save); tok; tok = strtok_r(NULL, " ", &save)) {
    if (strncmp(tok, "crash_seed=", 11) == 0) p->crash_seed = strtoull(tok + 11, NULL, 10);
    else if (strncmp(tok, "crash_call=", 11) == 0) p->crash_call = strtol(tok + 11, NULL, 10);
    else if (strncmp(tok, "crash=", 6) == 0 && strlen(tok + 6) < sizeof p->crash) strcpy(p->crash, tok + 6);
    else {
      snprintf(err, err_len, "unknown config entry '%s'", tok);
      free(p);
      return NULL;
    }
  }
  return p;
}

#ifdef ISIM_TEST_CRASH
/* Deep enough to overflow any thread stack (1 KiB a frame, up to 100 GB); the volatile buffer
 * keeps each frame real. */
static long recurse(long n) {
  volatile char frame[1024];
  if (n > 100000000) return n;
  frame[n % sizeof frame] = (char)n;
  return recurse(n + 1) + frame[(n + 1) % sizeof frame];
}

static void crash_now(const char* kind) {
  if (strcmp(kind, "stack") == 0) {
    printf("%ld\n", recurse(0));
  } else if (strcmp(kind, "abort") == 0) {
    abort();
  } else {
    volatile int* volatile nowhere = NULL; /* volatile: the compiler must load it and store */
    *nowhere = 1;
  }
}
#endif

int isim_policy_act(void* self, const isim_observation* obs, isim_action* act, char* err,
                    size_t err_len) {
  crash_policy* p = (crash_policy*)self;
  const double s = obs->forward_speed_cmd_mps;
  (void)err, (void)err_len;
  p->calls++;
#ifdef ISIM_TEST_CRASH
  if (p->crash_seed != 0 && p->seed == p->crash_seed && p->calls == p->crash_call) crash_now(p->crash);
#endif
  if (!obs->target_valid) {
    act->v_G_mps[2] = s;
    return 0;
  }
  {
    const double n = sqrt(obs->p_bar[0] * obs->p_bar[0] + obs->p_bar[1] * obs->p_bar[1] + 1.0);
    act->v_G_mps[0] = s * obs->p_bar[0] / n;
    act->v_G_mps[1] = s * obs->p_bar[1] / n;
    act->v_G_mps[2] = s / n;
    act->yaw_rate_radps = 0.002 * obs->p_px[0];
  }
  return 0;
}

void isim_policy_destroy(void* self) { free(self); }
