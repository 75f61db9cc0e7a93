#include "smc/verify/sample_exchange.hpp"

#include <stdexcept>

#include "byte_codec.hpp"

namespace smc::verify {

std::vector<char> encode_shard_outcomes(const std::vector<ShardOutcome>& outcomes) {
  detail::ByteWriter w;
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
  detail::ByteReader r(data, size, "shard outcomes");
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
  r.finish();
  return out;
}

std::vector<ShardOutcome> SampleExchange::gather(const std::vector<ShardOutcome>& local) {
  const std::vector<std::vector<char>> parts = gather_bytes(encode_shard_outcomes(local));
  std::vector<ShardOutcome> all;
  for (const auto& b : parts) {
    for (auto& o : decode_shard_outcomes(b.data(), b.size())) all.push_back(std::move(o));
  }
  return all;
}

bool SampleExchange::broadcast_stop(bool stop) {
  const std::vector<char> flag = broadcast_bytes(std::vector<char>{static_cast<char>(stop ? 1 : 0)});
  if (flag.size() != 1) throw std::runtime_error("sample exchange: a stop flag of " + std::to_string(flag.size()) + " bytes");
  return flag[0] != 0;
}

}  // namespace smc::verify
