#pragma once
// Small file helpers of the tests that derive design files from the examples: read a file
// whole, and write a variant into the test's temporary directory.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <string>

namespace smc_test {

/// The bytes of `path` ("" if it cannot be read).
inline std::string text_of(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Writes `text` to TempDir()/name and returns that path.
inline std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace smc_test
