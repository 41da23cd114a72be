#pragma once
// Counts heap allocations for the "a right-hand side does not allocate" tests (design.md,
// convention 10): every allocation made while g_armed is set is counted. Eigen's dynamic
// vectors and matrices allocate with malloc (not operator new), so counting operator new
// alone let such a regression pass (issue 19). This header therefore replaces glibc's malloc
// family in the test executable (glibc supports that: the replacements forward to its own
// __libc_* entry points), and operator new allocates through malloc, so each allocation is
// counted exactly once, whichever way it was made.
// Under AddressSanitizer (the hardening stage, tools/hardening.sh) malloc belongs to ASan and
// cannot be replaced; the counter then listens to the sanitizer allocator's hooks instead
// (__sanitizer_install_malloc_and_free_hooks, called for malloc, calloc, realloc, the aligned
// forms and operator new alike), so the same tests count the same allocations in both builds.
// Replacing malloc and operator new is program-wide, so include this header in exactly ONE
// source file of a test executable.
#if defined(__SANITIZE_ADDRESS__)
#define KOSMODYN_COUNT_WITH_ASAN_HOOKS 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define KOSMODYN_COUNT_WITH_ASAN_HOOKS 1
#endif
#endif
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <malloc.h>
#include <new>

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
inline void count_allocation() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

#ifdef KOSMODYN_COUNT_WITH_ASAN_HOOKS
// Declared here rather than through <sanitizer/allocator_interface.h>: clang ships that header,
// gcc's libasan has the function but no header.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_sanitizer_malloc(const volatile void*, std::size_t) { count_allocation(); }
void on_sanitizer_free(const volatile void*) {}
// Installed before main(), like the replacements of the other branch are in force before main().
[[maybe_unused]] const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_sanitizer_malloc, on_sanitizer_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t) noexcept;
void* __libc_calloc(std::size_t, std::size_t) noexcept;
void* __libc_realloc(void*, std::size_t) noexcept;
void* __libc_memalign(std::size_t, std::size_t) noexcept;
void __libc_free(void*) noexcept;
}


extern "C" {
void* malloc(std::size_t n) noexcept {
  count_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {
  count_allocation();
  return __libc_realloc(p, n);
}
void free(void* p) noexcept { __libc_free(p); }
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  count_allocation();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  count_allocation();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return EINVAL;
  count_allocation();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
}

// operator new goes through the counting malloc (one count per allocation).
void* operator new(std::size_t n) {
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif  // KOSMODYN_COUNT_WITH_ASAN_HOOKS
