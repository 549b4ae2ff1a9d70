// Counts heap allocations while an AllocationScope is open. The counter is test-only global state
// by necessity.
//
// Two ways to see every allocation, chosen at compile time:
//  * normal builds interpose the C allocation functions (malloc, calloc, realloc and the aligned
//    variants) and forward them to glibc; operator new and Eigen's aligned allocator end there;
//  * AddressSanitizer builds cannot interpose (ASan owns malloc, and a pointer from glibc freed
//    through ASan is a reported error), so the counter registers an allocation hook with the
//    sanitizer allocator, which calls it for every malloc, calloc, realloc, aligned allocation and
//    operator new it serves.
#include "support/allocation_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdio>
#include <cstdlib>

#if defined(__SANITIZE_ADDRESS__)
#define MAVMPC_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MAVMPC_TEST_ASAN 1
#endif
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
inline void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#if defined(MAVMPC_TEST_ASAN)

#if __has_include(<sanitizer/allocator_interface.h>)
#include <sanitizer/allocator_interface.h>
#else
// GCC 12 ships libasan with this entry point but not clang's header that declares it.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));
#endif

namespace {
void on_malloc(const volatile void*, std::size_t) { note_allocation(); }
void on_free(const volatile void*) {}
// Installed before main(), like the interposed functions of the normal build.
const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace

#else  // interpose the C allocation functions

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

extern "C" {
void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note_allocation();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note_allocation();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_allocation();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

#endif

namespace mavmpc::test {

AllocationScope::AllocationScope() {
#if defined(MAVMPC_TEST_ASAN)
  if (g_hooks_installed == 0) {  // the sanitizer refused the hook: nothing would be counted
    std::fputs("allocation_counter: __sanitizer_install_malloc_and_free_hooks failed\n", stderr);
    std::abort();
  }
#endif
  g_allocations = 0;
  g_counting = true;
}
AllocationScope::~AllocationScope() { g_counting = false; }
long AllocationScope::count() {
  g_counting = false;
  return g_allocations.load();
}

}  // namespace mavmpc::test
