// Counts heap allocations inside a marked region, for "the hot path allocates nothing" tests.
//  - the global operator new / delete are replaced (std::vector growth, strings, maps, ... are counted);
//  - Eigen's own aligned_malloc (dynamic matrices) does not go through operator new: it is caught with
//    EIGEN_RUNTIME_NO_MALLOC, and eigen_assert is redefined to count failures instead of aborting, so the
//    check works in Release builds too.
// Include it FIRST (before anything that includes Eigen) in exactly one translation unit of a test executable.
#pragma once

#if defined(EIGEN_CORE_H) || defined(EIGEN_WORLD_VERSION)
#error "rl_allocation_probe.hpp must be included before Eigen"
#endif

#include <cstddef>
#include <cstdlib>
#include <new>

namespace rl_allocation_probe {

inline bool counting = false;
inline int operator_new_calls = 0;     // inside the current region
inline int eigen_assert_failures = 0;  // since the program started (a forbidden Eigen malloc is one)
inline int eigen_failures_at_begin = 0;

}  // namespace rl_allocation_probe

#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x)                                              \
  do {                                                               \
    if (!(x)) ++::rl_allocation_probe::eigen_assert_failures;        \
  } while (false)

#include <Eigen/Core>

namespace rl_allocation_probe {

struct Counts {
  int operator_new_calls;
  int eigen_allocations;
};

// Starts a region: counts operator new calls and forbids Eigen heap allocations.
inline void begin() {
  operator_new_calls = 0;
  eigen_failures_at_begin = eigen_assert_failures;
  counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
}

// Ends the region and returns what happened in it.
inline Counts end() {
  counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  return {operator_new_calls, eigen_assert_failures - eigen_failures_at_begin};
}

}  // namespace rl_allocation_probe

// The replacements pair malloc with free; GCC 12 does not see that once they are inlined, hence the pragma.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
namespace rl_allocation_probe {
inline void* allocate(std::size_t size) noexcept {
  if (counting) ++operator_new_calls;
  return std::malloc(size == 0 ? 1 : size);
}
}  // namespace rl_allocation_probe

// Every non-aligned form is replaced, so that no pointer from another allocator (e.g. the sanitizer's) reaches
// these free()s; the aligned forms are left to the implementation and are not counted.
void* operator new(std::size_t size) {
  if (void* p = rl_allocation_probe::allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = rl_allocation_probe::allocate(size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return rl_allocation_probe::allocate(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return rl_allocation_probe::allocate(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop
