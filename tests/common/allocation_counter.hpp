#pragma once
// Counts heap allocations for the "a right-hand side does not allocate" tests (design.md,
// convention 10): a replaced global operator new that counts only while g_armed is set.
// Replacing operator new is program-wide, so include this header in exactly ONE source file
// of a test executable.
#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_armed.load()) g_allocations.fetch_add(1);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
