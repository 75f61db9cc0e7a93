#pragma once
// Fixed-width little-endian byte encoding for what travels between the processes of a shared
// campaign or worst-case search (verify/sample_exchange.hpp): unsigned integers as 8 bytes,
// doubles as their 64-bit patterns (NaN payloads and −0 survive), strings with their length.
// Internal to the verify library.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace smc::verify::detail {

class ByteWriter {
 public:
  void u8(std::uint8_t v) { bytes_.push_back(static_cast<char>(v)); }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<char>(static_cast<std::uint8_t>(v >> (8 * i))));
  }
  void f64(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    u64(bits);
  }
  void text(const std::string& s) {
    u64(s.size());
    bytes_.insert(bytes_.end(), s.begin(), s.end());
  }
  std::vector<char> take() { return std::move(bytes_); }

 private:
  std::vector<char> bytes_;
};

/// Reads what ByteWriter wrote; every malformed input throws std::runtime_error
/// "<what>: <problem> at byte <offset>".
class ByteReader {
 public:
  ByteReader(const char* data, std::size_t size, std::string what)
      : data_(data), size_(size), what_(std::move(what)) {
    if (data_ == nullptr && size_ > 0) fail("null buffer");
  }
  std::uint8_t u8() {
    need(1);
    return static_cast<std::uint8_t>(data_[at_++]);
  }
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) {
      v |= static_cast<std::uint64_t>(static_cast<std::uint8_t>(data_[at_ + static_cast<std::size_t>(i)])) << (8 * i);
    }
    at_ += 8;
    return v;
  }
  double f64() {
    const std::uint64_t bits = u64();
    double v = 0.0;
    std::memcpy(&v, &bits, sizeof v);
    return v;
  }
  /// A count of items of at least `item_bytes` bytes each that must still fit in the buffer.
  std::size_t count(std::size_t item_bytes) {
    const std::uint64_t n = u64();
    if (item_bytes > 0 && n > (size_ - at_) / item_bytes) fail("a count of " + std::to_string(n) + " exceeds the buffer");
    return static_cast<std::size_t>(n);
  }
  std::string text() {
    const std::size_t n = count(1);
    std::string s(data_ + at_, n);
    at_ += n;
    return s;
  }
  bool at_end() const { return at_ == size_; }
  /// Throws unless every byte was read.
  void finish() const {
    if (!at_end()) fail("trailing bytes");
  }
  [[noreturn]] void fail(const std::string& problem) const {
    throw std::runtime_error(what_ + ": " + problem + " at byte " + std::to_string(at_));
  }

 private:
  void need(std::size_t n) const {
    if (size_ - at_ < n) fail("truncated buffer");
  }
  const char* data_;
  std::size_t size_;
  std::string what_;
  std::size_t at_ = 0;
};

}  // namespace smc::verify::detail
