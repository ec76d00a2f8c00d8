// Platform profile: the one place that knows about the build environment.
//
// The library never throws, never allocates and never uses RTTI, so the only platform facts it
// needs are how to assert (debug builds only) and which capacities to use by default. A firmware
// build overrides these with -D flags instead of patching headers (ETL-style profile).
#pragma once

#include <cstddef>
#include <cstdint>

#ifndef SIDESTEP_ASSERT
#  ifdef NDEBUG
#    define SIDESTEP_ASSERT(cond) ((void)0)
#  else
#    include <cassert>
#    define SIDESTEP_ASSERT(cond) assert(cond)
#  endif
#endif

// sin/cos: the library's polynomial pair by default, on every platform, so that a host and a
// target compute the same numbers (the firmware test compares a Cortex-M7 plan with the host's
// to 1e-9). -DSIDESTEP_POLYNOMIAL_SINCOS=0 uses the C library's instead: on glibc that is ~10 %
// faster (FMA-dispatched, merged into sincos by GCC); on newlib it is much slower.
// Small helpers of the kinematics' inner loop that GCC would otherwise call out of line (a call
// costs more than the few moves they are).
#ifndef SIDESTEP_ALWAYS_INLINE
#  if defined(__GNUC__) || defined(__clang__)
#    define SIDESTEP_ALWAYS_INLINE inline __attribute__((always_inline))
#  else
#    define SIDESTEP_ALWAYS_INLINE inline
#  endif
#endif
// The opposite, for a helper whose locals should not sit in its caller's frame on the deepest
// call chain (the stack of plan() is a measured target).
#ifndef SIDESTEP_NOINLINE
#  if defined(__GNUC__) || defined(__clang__)
#    define SIDESTEP_NOINLINE __attribute__((noinline))
#  else
#    define SIDESTEP_NOINLINE
#  endif
#endif

// The library uses IEEE infinities and NaN as values (empty minima, the joint rotor's "no angle
// held"): a build that assumes neither would silently compute something else.
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#  error "sidestep needs IEEE infinities and NaN: do not build it with -ffinite-math-only / -ffast-math"
#endif

#ifndef SIDESTEP_POLYNOMIAL_SINCOS
#  define SIDESTEP_POLYNOMIAL_SINCOS 1
#endif

namespace sidestep {

// Default capacities used by the explicit instantiations in the static library. They bound every
// array inside the library: nothing is sized at run time beyond these.
#ifndef SIDESTEP_MAX_JOINTS
#  define SIDESTEP_MAX_JOINTS 7
#endif
#ifndef SIDESTEP_MAX_WINDOWS
#  define SIDESTEP_MAX_WINDOWS 4
#endif
#ifndef SIDESTEP_MAX_OBSTACLES
#  define SIDESTEP_MAX_OBSTACLES 8
#endif

inline constexpr int kMaxJoints = SIDESTEP_MAX_JOINTS;
inline constexpr int kMaxWindows = SIDESTEP_MAX_WINDOWS;
inline constexpr int kMaxObstacles = SIDESTEP_MAX_OBSTACLES;

}  // namespace sidestep
