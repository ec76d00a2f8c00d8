// What the libFuzzer targets share: how a broken invariant is reported, whether a status is a
// named one, and numbers the way hostile input gives them.
#pragma once

#include <fuzzer/FuzzedDataProvider.h>

#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

#include "sidestep/status.hpp"

// A broken invariant: say which, then abort (libFuzzer keeps the input).
#define SIDESTEP_FUZZ_REQUIRE(condition)                                                  \
  do {                                                                                    \
    if (!(condition)) {                                                                   \
      std::fprintf(stderr, "invariant broken at %s:%d: %s\n", __FILE__, __LINE__, #condition); \
      std::abort();                                                                       \
    }                                                                                     \
  } while (0)

namespace sidestep::fuzz {

inline bool named(Status s) { return std::string(to_string(s)) != "unknown"; }

// Mostly in [lo, hi], sometimes its negative, zero, NaN, an infinity or any double at all.
inline double hostile_number(FuzzedDataProvider& in, double lo, double hi) {
  switch (in.ConsumeIntegralInRange<int>(0, 15)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -std::numeric_limits<double>::infinity();
    case 3: return in.ConsumeFloatingPoint<double>();
    case 4: return 0.0;
    case 5: return -in.ConsumeFloatingPointInRange<double>(lo, hi);
    default: return in.ConsumeFloatingPointInRange<double>(lo, hi);
  }
}

}  // namespace sidestep::fuzz
