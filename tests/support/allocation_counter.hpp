// Counts heap allocations while `counting` is set, for the tests that check a real-time path allocates
// nothing: the executable's malloc family (glibc's own underneath) serves the kernel, the plugins, Eigen
// (which calls malloc, not operator new) and C libraries such as MuJoCo. Not under AddressSanitizer, which
// owns malloc (EMMA_COUNT_ALLOCATIONS is 0 there). Include it in one source file of a test executable.
#pragma once

#include <cerrno>
#include <cstddef>
#include <cstdlib>

// The system's declarations first (Eigen includes mm_malloc.h), so the definitions below match them.
#include <mm_malloc.h>

#if defined(__SANITIZE_ADDRESS__)
#define EMMA_COUNT_ALLOCATIONS 0
#else
#define EMMA_COUNT_ALLOCATIONS 1
namespace {
bool counting = false;
long allocations = 0;
}  // namespace
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  if (counting) ++allocations;
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) {
  if (counting) ++allocations;
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) {
  if (counting) ++allocations;
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  if (counting) ++allocations;
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t n) {
  if (counting) ++allocations;
  *p = __libc_memalign(alignment, n);
  return *p != nullptr ? 0 : ENOMEM;
}
}
#endif
