// Counts heap allocations in the test binary (see allocation_counter.hpp).
//
// The count is taken at malloc: the binary is linked with -Wl,--wrap=malloc
// (tests/device/CMakeLists.txt), so every malloc call from the binary's own objects goes through
// __wrap_malloc below. The global operator new is replaced here by WEAK definitions that call
// malloc (libstdc++'s own operator new calls malloc from inside the shared library, where the wrap
// does not reach). Weak, so that another test file in this binary may replace operator new too
// (tests/device/controller_test.cpp does) without a duplicate-symbol error: whichever replacement
// wins, it allocates through a wrapped malloc call and is counted.
#include <atomic>
#include <cstdlib>
#include <new>

#include "allocation_counter.hpp"

namespace {
std::atomic<uint64_t> g_allocations{0};
}  // namespace

extern "C" void* __real_malloc(std::size_t n);
extern "C" void* __wrap_malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __real_malloc(n);
}

namespace sea::device::testing {
uint64_t allocation_count() { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace sea::device::testing

namespace {
void* checked_malloc(std::size_t n) {
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
}  // namespace

[[gnu::weak]] void* operator new(std::size_t n) { return checked_malloc(n); }
[[gnu::weak]] void* operator new[](std::size_t n) { return checked_malloc(n); }
[[gnu::weak]] void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return std::malloc(n == 0 ? 1 : n); }
[[gnu::weak]] void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  return std::malloc(n == 0 ? 1 : n);
}
[[gnu::weak]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::weak]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::weak]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::weak]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
