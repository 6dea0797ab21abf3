// Kept out of the unity build (tests/CMakeLists.txt), so that no other file sees these
// definitions. The executable's malloc and friends take precedence over glibc's (ELF symbol
// interposition) and forward to glibc's own entry points.
#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>

namespace {
std::atomic<long> allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)

namespace waverley::forecast::test {
bool counting_allocations() { return false; }
long allocation_count() { return 0; }
}  // namespace waverley::forecast::test

#else

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) {
  allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}

namespace waverley::forecast::test {
bool counting_allocations() { return true; }
long allocation_count() { return allocations.load(); }
}  // namespace waverley::forecast::test

#endif
