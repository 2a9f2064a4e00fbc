/* Broken plug-ins for the loader's error tests, one per compile definition:
 *   ISIM_TEST_WRONG_VERSION  all four functions, but reports ABI version 42
 *   ISIM_TEST_MISSING_ACT    no isim_policy_act */
#include <stdlib.h>

#include "isim/policy/plugin_abi.h"

#ifdef ISIM_TEST_WRONG_VERSION
int isim_policy_abi_version(void) { return 42; }
#else
int isim_policy_abi_version(void) { return ISIM_POLICY_ABI_VERSION; }
#endif

void* isim_policy_create(const char* config, uint64_t seed, char* err, size_t err_len) {
  (void)config, (void)seed, (void)err, (void)err_len;
  return malloc(1);
}

#ifndef ISIM_TEST_MISSING_ACT
int isim_policy_act(void* self, const isim_observation* obs, isim_action* act, char* err,
                    size_t err_len) {
  (void)self, (void)obs, (void)act, (void)err, (void)err_len;
  return 0;
}
#endif

void isim_policy_destroy(void* self) { free(self); }
