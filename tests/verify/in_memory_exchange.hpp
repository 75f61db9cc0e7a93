#pragma once
// An in-memory verify::SampleExchange for tests: K "processes" are K threads of one test that
// share a SharedWorld; the byte collectives copy through it behind a barrier.
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

#include "smc/verify/sample_exchange.hpp"

namespace smc::verify_test {

/// A reusable barrier for `parties` threads.
class Barrier {
 public:
  explicit Barrier(unsigned parties) : parties_(parties) {}
  void wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    const std::uint64_t generation = generation_;
    if (++arrived_ == parties_) {
      arrived_ = 0;
      ++generation_;
      changed_.notify_all();
      return;
    }
    changed_.wait(lock, [&] { return generation_ != generation; });
  }

 private:
  unsigned parties_;
  unsigned arrived_ = 0;
  std::uint64_t generation_ = 0;
  std::mutex mutex_;
  std::condition_variable changed_;
};

/// What the ranks of one in-memory "communicator" share.
struct SharedWorld {
  explicit SharedWorld(unsigned n) : size(n), barrier(n), buffers(n) {}
  unsigned size;
  Barrier barrier;
  std::vector<std::vector<char>> buffers;  // one contribution per rank (gather_bytes)
  std::vector<char> root;                  // rank 0's broadcast
};

class InMemoryExchange final : public smc::verify::SampleExchange {
 public:
  InMemoryExchange(SharedWorld& world, unsigned rank) : world_(world), rank_(rank) {}
  unsigned rank() const override { return rank_; }
  unsigned size() const override { return world_.size; }
  std::vector<std::vector<char>> gather_bytes(const std::vector<char>& local) override {
    world_.buffers[rank_] = local;
    world_.barrier.wait();
    std::vector<std::vector<char>> all;
    if (rank_ == 0) all = world_.buffers;
    world_.barrier.wait();  // rank 0 has read every buffer before the next call overwrites them
    return all;
  }
  std::vector<char> broadcast_bytes(const std::vector<char>& bytes) override {
    if (rank_ == 0) world_.root = bytes;
    world_.barrier.wait();
    std::vector<char> result = world_.root;
    world_.barrier.wait();
    return result;
  }

 private:
  SharedWorld& world_;
  unsigned rank_;
};

}  // namespace smc::verify_test
