// The explicit instantiations declared in sidestep/instantiations.hpp for float, so that the static
// library carries the code (and the firmware size report measures it). One file per scalar type:
// GCC's inlining budget is per translation unit, and both in one unit inline less.
#define SIDESTEP_DEFINING_INSTANTIATIONS
#include "sidestep/sidestep.hpp"

namespace sidestep {
SIDESTEP_DEFAULT_INSTANTIATIONS(template, float)
}  // namespace sidestep
