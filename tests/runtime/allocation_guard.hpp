#pragma once
// Heap-use counter at the C allocator level, for the runtime abuse tests.
//
// The runtime_tests binary already replaces the global operator new (in
// delay_smc_test.cpp, private to that file), so a second replacement cannot be linked.
// This guard counts one level lower instead: it replaces malloc, calloc, realloc, free,
// aligned_alloc and posix_memalign through ELF symbol interposition — the mechanism the
// GNU C Library documents for substituting its allocator ("Replacing malloc", glibc
// manual §3.2.5) — and forwards every call to glibc's own allocator (__libc_malloc, …),
// so memory from either entry point is interchangeable. Every operator new of the
// binary, every C-API allocation and every allocation of libstdc++ ends up here, so
// the guard sees heap use that an operator-new counter would miss (a malloc in the C
// API, for instance).
//
// Include this header in EXACTLY ONE translation unit of a test binary (a second one
// fails to link with duplicate definitions of malloc). The replacement is compiled only
// on glibc without AddressSanitizer/ThreadSanitizer/MemorySanitizer (those runtimes own
// malloc); elsewhere HeapCounter::available() is false and the tests that need it say so.
// Valgrind redirects malloc & co. of the executable to its own allocator as well, so under
// valgrind the replacement is never called and available() is false at run time (valgrind
// then checks the heap itself: invalid accesses and leaks, not the absence of calls).
#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define SMC_TEST_SANITIZED_ALLOCATOR 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SMC_TEST_SANITIZED_ALLOCATOR 1
#endif

#if defined(__GLIBC__) && !defined(SMC_TEST_SANITIZED_ALLOCATOR)
#define SMC_TEST_HEAP_COUNTER 1
#else
#define SMC_TEST_HEAP_COUNTER 0
#endif

namespace smc_test {

namespace heap_detail {
inline std::atomic<bool> counting{false};
inline std::atomic<long> calls{0};
inline void note() noexcept {
  if (counting.load(std::memory_order_relaxed)) {
    calls.fetch_add(1, std::memory_order_relaxed);
  }
}
}  // namespace heap_detail

/// Counts allocation calls (malloc, calloc, realloc, aligned_alloc, posix_memalign and so
/// every operator new) between start() and stop(). Not reentrant; one counter at a time.
class HeapCounter {
 public:
  /// True if the replacement is compiled in and live: a probe allocation is counted.
  static bool available() noexcept {
#if SMC_TEST_HEAP_COUNTER
    // Through a volatile pointer, so that the compiler cannot elide the malloc/free pair.
    void* (*volatile allocate)(std::size_t) = &std::malloc;
    heap_detail::calls.store(0);
    heap_detail::counting.store(true);
    void* probe = allocate(16);
    heap_detail::counting.store(false);
    std::free(probe);
    return heap_detail::calls.load() == 1;
#else
    return false;
#endif
  }

  /// True if the process runs under valgrind (its preload objects are in LD_PRELOAD).
  static bool under_valgrind() noexcept {
    const char* preload = std::getenv("LD_PRELOAD");
    return preload != nullptr && std::strstr(preload, "vgpreload") != nullptr;  // vgpreload_*.so
  }

  void start() noexcept {
    heap_detail::calls.store(0);
    heap_detail::counting.store(true);
  }
  /// Stops counting; returns the number of allocation calls since start().
  long stop() noexcept {
    heap_detail::counting.store(false);
    return heap_detail::calls.load();
  }
};

}  // namespace smc_test

#if SMC_TEST_HEAP_COUNTER
// glibc's allocator under its exported internal names (libc.so.6, GLIBC_2.2.5).
extern "C" {
void* __libc_malloc(std::size_t size) noexcept;
void* __libc_calloc(std::size_t count, std::size_t size) noexcept;
void* __libc_realloc(void* pointer, std::size_t size) noexcept;
void* __libc_memalign(std::size_t alignment, std::size_t size) noexcept;
void __libc_free(void* pointer) noexcept;

void* malloc(std::size_t size) noexcept {
  smc_test::heap_detail::note();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  smc_test::heap_detail::note();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) noexcept {
  smc_test::heap_detail::note();
  return __libc_realloc(pointer, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  smc_test::heap_detail::note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** pointer, std::size_t alignment, std::size_t size) noexcept {
  smc_test::heap_detail::note();
  // POSIX: the alignment must be a power of two and a multiple of sizeof(void*).
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0 || alignment == 0) {
    return EINVAL;
  }
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) {
    return ENOMEM;
  }
  *pointer = p;
  return 0;
}
void free(void* pointer) noexcept { __libc_free(pointer); }
}  // extern "C"
#endif
