// keep_freed_memory_for_reuse() (smc/synth/memory_tuning.hpp): with glibc, a freed 4 MiB block
// stays in the heap for the next allocation instead of going back to the system. Under
// AddressSanitizer, whose allocator replaces glibc's, the settings are refused (its mallopt
// does nothing and returns 0) and the function says so.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "smc/synth/memory_tuning.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#if defined(__SANITIZE_ADDRESS__)
#define SMC_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SMC_TEST_ASAN 1
#endif
#endif

TEST(MemoryTuning, AFreedBlockStaysInTheHeapForReuse) {
#if defined(SMC_TEST_ASAN)
  EXPECT_FALSE(smc::synth::keep_freed_memory_for_reuse());
#elif defined(__GLIBC__)
  ASSERT_TRUE(smc::synth::keep_freed_memory_for_reuse());
  constexpr std::size_t kBytes = 4u << 20;  // above glibc's default mmap threshold (128 KiB)
  const std::size_t mapped_before = mallinfo2().hblkhd;
  void* p = std::malloc(kBytes);
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, kBytes);
  EXPECT_EQ(mallinfo2().hblkhd, mapped_before) << "served from the heap, not by its own mmap";
  std::free(p);
  EXPECT_GE(mallinfo2().fordblks, kBytes) << "kept as free heap memory, not trimmed";
#else
  EXPECT_FALSE(smc::synth::keep_freed_memory_for_reuse());
#endif
}
