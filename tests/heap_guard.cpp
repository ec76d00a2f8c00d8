#include "heap_guard.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<std::size_t> g_count{0};
inline void note() {
  if (g_counting.load(std::memory_order_relaxed)) g_count.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace sidestep::test {
void HeapCounter::start() {
  g_count = 0;
  g_counting = true;
}
std::size_t HeapCounter::stop() {
  g_counting = false;
  return g_count.load();
}
}  // namespace sidestep::test

// Replaceable global allocation functions ([new.delete]): counted, then served by malloc.
void* operator new(std::size_t n) {
  note();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note();
  return std::malloc(n ? n : 1);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

// The C allocator: glibc exports its implementation as __libc_*, so these definitions interpose
// malloc for the whole program and still reach the real allocator. AddressSanitizer brings its
// own malloc and cannot be interposed; it calls hooks on every allocation instead. Whether ASan
// is in is the compiler's to say, however the build asked for it: GCC defines
// __SANITIZE_ADDRESS__, Clang 14 answers only __has_feature.
#if defined(__SANITIZE_ADDRESS__)
#define SIDESTEP_HEAP_GUARD_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SIDESTEP_HEAP_GUARD_ASAN 1
#endif
#endif
#if defined(SIDESTEP_HEAP_GUARD_ASAN)
extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t), void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { note(); }
void on_free(const volatile void*) {}
const bool g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) != 0;
}  // namespace
namespace sidestep::test {
bool HeapCounter::malloc_interposed() { return g_hooks_installed; }
}
#elif defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
}
namespace sidestep::test {
bool HeapCounter::malloc_interposed() { return true; }
}
#else
namespace sidestep::test {
bool HeapCounter::malloc_interposed() { return false; }
}
#endif
