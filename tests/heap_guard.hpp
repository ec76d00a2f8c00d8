// Counts heap use inside a region: every global operator new and every malloc/calloc/realloc
// (glibc's allocator entry points are interposed). Link heap_guard.cpp into a test binary of its
// own: it replaces the program's global allocation functions.
#pragma once

#include <cstddef>

namespace sidestep::test {

struct HeapCounter {
  static void start();
  static std::size_t stop();  // allocations since start()
  static bool malloc_interposed();
};

}  // namespace sidestep::test
