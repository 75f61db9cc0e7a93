#pragma once
// Shared pieces of the libFuzzer targets (fuzz/README.md): the contract under test is that
// bad input is rejected with std::invalid_argument (one precise line) and nothing else:
// any other exception escapes the target and aborts the run (libFuzzer reports it as a
// crash), as do sanitizer reports, leaks and hangs.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

namespace smc::fuzz {

inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A per-process scratch file for readers that take a path (the design-file readers).
inline const std::string& scratch_path(const char* suffix) {
  static const std::string path = "/tmp/smcsynth-fuzz-" + std::to_string(::getpid()) + suffix;
  return path;
}

inline void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

}  // namespace smc::fuzz
