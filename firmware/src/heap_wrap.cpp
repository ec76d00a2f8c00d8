// The --wrap targets (see heap_wrap.hpp). __real_X is the original X, resolved by the linker.
#include "heap_wrap.hpp"

#include <cstddef>
#include <cstdlib>  // defines _NEWLIB_VERSION on newlib

extern "C" {
void* __real_malloc(std::size_t size);
void __real_free(void* p);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
}

namespace sidestep::firmware {
namespace {
HeapCalls g_calls = {0, 0, 0, 0, 0};
}  // namespace

HeapCalls heap_calls() { return g_calls; }

}  // namespace sidestep::firmware

extern "C" {

void* __wrap_malloc(std::size_t size) {
  ++sidestep::firmware::g_calls.malloc_calls;
  return __real_malloc(size);
}

void __wrap_free(void* p) {
  ++sidestep::firmware::g_calls.free_calls;
  __real_free(p);
}

void* __wrap_calloc(std::size_t count, std::size_t size) {
  ++sidestep::firmware::g_calls.calloc_calls;
  return __real_calloc(count, size);
}

void* __wrap_realloc(void* p, std::size_t size) {
  ++sidestep::firmware::g_calls.realloc_calls;
  return __real_realloc(p, size);
}

#if defined(_NEWLIB_VERSION)
struct _reent;
void* __real__malloc_r(struct _reent* r, std::size_t size);
void __real__free_r(struct _reent* r, void* p);
void* __real__calloc_r(struct _reent* r, std::size_t count, std::size_t size);
void* __real__realloc_r(struct _reent* r, void* p, std::size_t size);

void* __wrap__malloc_r(struct _reent* r, std::size_t size) {
  ++sidestep::firmware::g_calls.reentrant_calls;
  return __real__malloc_r(r, size);
}

void __wrap__free_r(struct _reent* r, void* p) {
  ++sidestep::firmware::g_calls.reentrant_calls;
  __real__free_r(r, p);
}

void* __wrap__calloc_r(struct _reent* r, std::size_t count, std::size_t size) {
  ++sidestep::firmware::g_calls.reentrant_calls;
  return __real__calloc_r(r, count, size);
}

void* __wrap__realloc_r(struct _reent* r, void* p, std::size_t size) {
  ++sidestep::firmware::g_calls.reentrant_calls;
  return __real__realloc_r(r, p, size);
}
#endif

}  // extern "C"
