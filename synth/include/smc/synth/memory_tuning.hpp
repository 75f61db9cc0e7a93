#pragma once
// Process-wide allocator settings for programs that solve many small problems one after the
// other (the synth command, the synthesis benchmarks). By default glibc gives freed memory at
// the top of the heap back to the system as soon as 128 KiB of it is free (M_TRIM_THRESHOLD)
// and serves every block of 128 KiB or more by its own mmap: an LMI solve that builds its
// expressions and workspaces and frees them again then pays the system calls and page faults
// of fresh memory on every solve (about 90 µs of a 0.8 ms Lyapunov LMI at n = 10, 2026-12-24).
// With the settings below freed memory stays in the heap for the next solve.
namespace smc::synth {

/// glibc: trim threshold 256 MiB, top pad 16 MiB, mmap threshold 32 MiB (so at most 256 MiB
/// of freed memory is kept). Other C libraries, or an allocator that replaces glibc's
/// (AddressSanitizer's): nothing. Returns whether the settings were applied. For main(): a
/// library never changes its host process's allocator on its own.
bool keep_freed_memory_for_reuse() noexcept;

}  // namespace smc::synth
