// The one way a fuzz target reports a broken invariant: a message and abort(),
// which libFuzzer records as a crash with the input that caused it.
#pragma once

#include <cstdio>
#include <cstdlib>

#define RAYPACK_FUZZ_CHECK(cond, ...)                                               \
  do {                                                                              \
    if (!(cond)) {                                                                  \
      std::fprintf(stderr, "fuzz invariant failed at %s:%d: %s\n  ", __FILE__,     \
                   __LINE__, #cond);                                                \
      std::fprintf(stderr, __VA_ARGS__);                                            \
      std::fprintf(stderr, "\n");                                                   \
      std::abort();                                                                 \
    }                                                                               \
  } while (0)
