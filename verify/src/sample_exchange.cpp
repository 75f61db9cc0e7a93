#include "smc/verify/sample_exchange.hpp"

#include <cstring>
#include <stdexcept>

namespace smc::verify {
namespace {

// Fixed-width little-endian fields; doubles travel as their 64-bit patterns.
class Writer {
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

class Reader {
 public:
  Reader(const char* data, std::size_t size) : data_(data), size_(size) {}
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
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("shard outcomes: " + what + " at byte " + std::to_string(at_));
  }

 private:
  void need(std::size_t n) const {
    if (size_ - at_ < n) fail("truncated buffer");
  }
  const char* data_;
  std::size_t size_;
  std::size_t at_ = 0;
};

}  // namespace

std::vector<char> encode_shard_outcomes(const std::vector<ShardOutcome>& outcomes) {
  Writer w;
  w.u64(outcomes.size());
  for (const ShardOutcome& s : outcomes) {
    w.u64(s.index);
    w.u8(static_cast<std::uint8_t>(s.error));
    w.text(s.error_message);
    const SampleOutcome& o = s.outcome;
    w.u8(o.ok ? 1 : 0);
    w.u8(o.pass ? 1 : 0);
    w.f64(o.min_margin);
    w.u64(o.metrics.size());
    for (const auto& [name, value] : o.metrics) {
      w.text(name);
      w.f64(value);
    }
    w.text(o.failure);
    w.u64(o.envelope_values.size());
    for (double v : o.envelope_values) w.f64(v);
    w.f64(o.envelope_time_scale);
  }
  return w.take();
}

std::vector<ShardOutcome> decode_shard_outcomes(const char* data, std::size_t size) {
  if (data == nullptr && size > 0) throw std::runtime_error("shard outcomes: null buffer");
  Reader r(data, size);
  // The smallest encoded outcome: index, error, empty message, ok, pass, margin, no metrics,
  // empty failure, no envelope, time scale.
  constexpr std::size_t kMinOutcomeBytes = 8 + 1 + 8 + 1 + 1 + 8 + 8 + 8 + 8 + 8;
  std::vector<ShardOutcome> out(r.count(kMinOutcomeBytes));
  for (ShardOutcome& s : out) {
    s.index = r.u64();
    const std::uint8_t error = r.u8();
    if (error > static_cast<std::uint8_t>(ShardOutcome::Error::other)) r.fail("unknown error kind " + std::to_string(error));
    s.error = static_cast<ShardOutcome::Error>(error);
    s.error_message = r.text();
    SampleOutcome& o = s.outcome;
    o.ok = r.u8() != 0;
    o.pass = r.u8() != 0;
    o.min_margin = r.f64();
    o.metrics.resize(r.count(16));
    for (auto& [name, value] : o.metrics) {
      name = r.text();
      value = r.f64();
    }
    o.failure = r.text();
    o.envelope_values.resize(r.count(8));
    for (double& v : o.envelope_values) v = r.f64();
    o.envelope_time_scale = r.f64();
  }
  if (!r.at_end()) r.fail("trailing bytes");
  return out;
}

}  // namespace smc::verify
