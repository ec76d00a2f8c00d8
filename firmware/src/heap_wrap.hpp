// Heap-call counters for the image's link check.
//
// The image is linked with -Wl,--wrap=malloc,--wrap=free,--wrap=calloc,--wrap=realloc: every
// call to these, from our code, libstdc++ (operator new) or newlib, lands in heap_wrap.cpp, which
// counts it and forwards it. newlib's own code allocates through the reentrant entry points
// (_malloc_r ...: stdio buffers, printf of floating point), so on newlib those are wrapped too
// (--wrap=_malloc_r,...) and counted apart (a malloc() call shows in both: malloc calls
// _malloc_r). The firmware fails its run if any count moves in the measured region.
#pragma once

#include <cstdint>

namespace sidestep::firmware {

struct HeapCalls {
  std::uint32_t malloc_calls;
  std::uint32_t free_calls;
  std::uint32_t calloc_calls;
  std::uint32_t realloc_calls;
  std::uint32_t reentrant_calls;  // newlib _malloc_r, _free_r, _calloc_r, _realloc_r

  std::uint32_t total() const {
    return malloc_calls + free_calls + calloc_calls + realloc_calls + reentrant_calls;
  }
};

// Calls counted since the program started.
HeapCalls heap_calls();

}  // namespace sidestep::firmware
