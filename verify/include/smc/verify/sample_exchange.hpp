#pragma once
// Campaigns shared among cooperating processes (MPI ranks, docs/campaigns.md "Beyond one
// machine"). Process `rank` of `size` evaluates the samples i with i mod size = rank; after
// every round of batch × size consecutive indices the outcomes travel to rank 0, which
// reduces them in index order exactly as a single process does. The reduction is the same
// code and sees the same outcomes in the same order, so the merged statistics are
// bit-identical to a one-process run of the same campaign (same seed, any thread count).
// The worst-case search (verify/worst_case.hpp) shares its work over the same transport.
//
// This header knows nothing of MPI: SampleExchange is the transport, implemented with MPI in
// the synth command line (built with SMCSYNTH_WITH_MPI) and in memory by the tests.
#include "smc/verify/campaign.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace smc::verify {

/// One evaluated sample as it travels between processes: its index and outcome, or the error
/// its evaluator threw (the parameters are not sent: rank 0 recomputes sample(set, seed, index)).
struct ShardOutcome {
  enum class Error : std::uint8_t { none = 0, invalid_argument = 1, other = 2 };
  std::uint64_t index = 0;
  SampleOutcome outcome;
  Error error = Error::none;
  std::string error_message;  ///< what() of the evaluator's exception
};

/// Byte encoding of a list of ShardOutcome (little-endian IEEE doubles as their bit patterns,
/// so NaN payloads and −0 survive): what SampleExchange implementations send.
std::vector<char> encode_shard_outcomes(const std::vector<ShardOutcome>& outcomes);
/// Inverse of encode_shard_outcomes(); throws std::runtime_error "shard outcomes: …" on a
/// truncated or malformed buffer.
std::vector<ShardOutcome> decode_shard_outcomes(const char* data, std::size_t size);

/// Thrown by run_campaign() on the ranks other than 0 when rank 0 stopped the campaign on an
/// error (which rank 0 reports itself).
class StoppedByRoot : public std::runtime_error {
 public:
  StoppedByRoot() : std::runtime_error("campaign: stopped by rank 0 (its error message says why)") {}
};

/// The transport between the processes of one campaign or worst-case search. Every method is
/// collective: every process calls it the same number of times in the same order.
/// Implementations provide the two byte collectives; the rest is built on them.
class SampleExchange {
 public:
  virtual ~SampleExchange() = default;
  virtual unsigned rank() const = 0;  ///< this process, 0 … size() − 1
  virtual unsigned size() const = 0;  ///< number of processes (≥ 1)
  /// Every process's `local` bytes, in rank order, on rank 0; an empty list on the others.
  virtual std::vector<std::vector<char>> gather_bytes(const std::vector<char>& local) = 0;
  /// Rank 0's `bytes` on every process (the argument of the other ranks is ignored).
  virtual std::vector<char> broadcast_bytes(const std::vector<char>& bytes) = 0;

  /// Once per campaign round: `local` holds this process's outcomes of the round. Returns, on
  /// rank 0, the outcomes of every process (rank order); on the other ranks, nothing.
  std::vector<ShardOutcome> gather(const std::vector<ShardOutcome>& local);
  /// Once per round, after rank 0 reduced it: rank 0's `stop` (an error ends the campaign on
  /// every process), returned on every rank.
  bool broadcast_stop(bool stop);
};

}  // namespace smc::verify
