#include "smc/synth/memory_tuning.hpp"

#include <cstddef>  // any C library header defines __GLIBC__ (through <features.h>)

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace smc::synth {

bool keep_freed_memory_for_reuse() noexcept {
#if defined(__GLIBC__)
  constexpr int kMiB = 1024 * 1024;
  // mallopt returns 1 on success; M_MMAP_THRESHOLD above HEAP_MAX would be refused (32 MiB is
  // the 64-bit maximum).
  const bool trim = mallopt(M_TRIM_THRESHOLD, 256 * kMiB) == 1;
  const bool pad = mallopt(M_TOP_PAD, 16 * kMiB) == 1;
  const bool mmap = mallopt(M_MMAP_THRESHOLD, 32 * kMiB) == 1;
  return trim && pad && mmap;
#else
  return false;
#endif
}

}  // namespace smc::synth
