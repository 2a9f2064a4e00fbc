// Shared by the fuzz targets: a property that must hold whatever the input (a broken one is a
// bug, reported like a crash: libFuzzer saves the input, the corpus replay test fails).
#pragma once

#include <cstdio>
#include <cstdlib>

#define ISIM_FUZZ_REQUIRE(cond, what)                                                       \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "%s:%d: fuzz property violated: %s (%s)\n", __FILE__, __LINE__, \
                   #cond, what);                                                            \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)
