#include "smc/verify/campaign.hpp"

#include "smc/verify/clopper_pearson.hpp"
#include "smc/verify/sample_exchange.hpp"
#include "smc/verify/streaming_statistics.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <locale>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#if defined(_WIN32)
#include <io.h>
#define SMC_ISATTY _isatty
#define SMC_FILENO _fileno
#else
#include <unistd.h>
#define SMC_ISATTY isatty
#define SMC_FILENO fileno
#endif

namespace smc::verify {
namespace {

constexpr unsigned kMaxThreads = 1024;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// One batch slot: the sample's parameters and outcome, or the exception it threw.
struct Slot {
  std::uint64_t index = 0;
  std::map<std::string, double> parameters;
  SampleOutcome outcome;
  std::exception_ptr error;
};

/// A fixed set of worker threads that, together with the calling thread, run task(slot) for
/// slot = 0 … count − 1 of one batch; slots are claimed from an atomic counter.
class BatchPool {
 public:
  BatchPool(unsigned threads, std::function<void(std::size_t)> task) : task_(std::move(task)) {
    workers_.reserve(threads > 0 ? threads - 1 : 0);
    try {
      for (unsigned i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
    } catch (...) {
      shutdown();
      throw;
    }
  }
  BatchPool(const BatchPool&) = delete;
  BatchPool& operator=(const BatchPool&) = delete;
  ~BatchPool() { shutdown(); }

  /// Runs the batch of `count` slots and returns when every slot is done.
  void run(std::size_t count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      count_ = count;
      next_.store(0);
      active_ = workers_.size();
      ++generation_;
    }
    start_.notify_all();
    work();
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return active_ == 0; });
  }

 private:
  void work() {
    for (std::size_t slot = next_.fetch_add(1); slot < count_; slot = next_.fetch_add(1)) task_(slot);
  }
  void worker_loop() {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      work();
      std::lock_guard<std::mutex> lock(mutex_);
      if (--active_ == 0) done_.notify_one();
    }
  }
  void shutdown() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (auto& t : workers_) {
      if (t.joinable()) t.join();
    }
    workers_.clear();
  }

  std::function<void(std::size_t)> task_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;
  std::size_t count_ = 0;  // written under the mutex before the generation changes
  std::size_t active_ = 0;
  bool stop_ = false;
  std::atomic<std::size_t> next_{0};
};

/// Streaming statistics of one metric.
class MetricAccumulator {
 public:
  explicit MetricAccumulator(std::string name) : name_(std::move(name)) {}
  void add(double x) {
    if (!std::isnan(x)) {
      min_ = std::isnan(min_) ? x : std::min(min_, x);
      max_ = std::isnan(max_) ? x : std::max(max_, x);
    }
    if (!std::isfinite(x)) {
      ++non_finite_;
      return;
    }
    moments_.add(x);
    for (auto& q : quantiles_) q.add(x);
  }
  MetricStatistics statistics() const {
    MetricStatistics s;
    s.name = name_;
    s.count = moments_.count();
    s.non_finite = non_finite_;
    s.mean = moments_.mean();
    s.std_dev = moments_.std_dev();
    s.min = min_;
    s.max = max_;
    s.p05 = quantiles_[0].value();
    s.p50 = quantiles_[1].value();
    s.p95 = quantiles_[2].value();
    s.p99 = quantiles_[3].value();
    return s;
  }

 private:
  std::string name_;
  RunningMoments moments_;
  std::array<P2Quantile, 4> quantiles_{P2Quantile(0.05), P2Quantile(0.50), P2Quantile(0.95), P2Quantile(0.99)};
  std::size_t non_finite_ = 0;
  double min_ = std::numeric_limits<double>::quiet_NaN();
  double max_ = std::numeric_limits<double>::quiet_NaN();
};

double ranking_key(const SampleOutcome& o) {
  if (!o.ok) return -kInf;
  if (std::isnan(o.min_margin)) return o.pass ? kInf : -kInf;
  return o.min_margin;
}

/// The keep_worst samples with the smallest ranking key; samples arrive in index order, so
/// inserting after equal keys keeps lower indices first.
class WorstKeeper {
 public:
  explicit WorstKeeper(std::size_t capacity) : capacity_(capacity) { entries_.reserve(capacity + 1); }
  void offer(const Slot& slot) {
    if (capacity_ == 0) return;
    const double key = ranking_key(slot.outcome);
    if (entries_.size() == capacity_ && !(key < entries_.back().first)) return;
    const auto at = std::upper_bound(entries_.begin(), entries_.end(), key,
                                     [](double k, const auto& e) { return k < e.first; });
    WorstSample w;
    w.index = slot.index;
    w.parameters = slot.parameters;
    w.ok = slot.outcome.ok;
    w.pass = slot.outcome.pass;
    w.min_margin = slot.outcome.min_margin;
    w.failure = slot.outcome.failure;
    w.metrics = slot.outcome.metrics;
    entries_.emplace(at, key, std::move(w));
    if (entries_.size() > capacity_) entries_.pop_back();
  }
  std::vector<WorstSample> take() {
    std::vector<WorstSample> out;
    out.reserve(entries_.size());
    for (auto& e : entries_) out.push_back(std::move(e.second));
    return out;
  }

 private:
  std::size_t capacity_;
  std::vector<std::pair<double, WorstSample>> entries_;
};

/// A progress line on stderr, rewritten with '\r' at most four times a second.
class Progress {
 public:
  Progress(bool wanted, std::size_t total)
      : enabled_(wanted && SMC_ISATTY(SMC_FILENO(stderr)) != 0), total_(total),
        start_(std::chrono::steady_clock::now()), last_(start_) {}
  void update(std::size_t done) {
    if (!enabled_) return;
    const auto now = std::chrono::steady_clock::now();
    if (done < total_ && now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = elapsed > 0.0 ? static_cast<double>(done) / elapsed : 0.0;
    const double eta = rate > 0.0 ? static_cast<double>(total_ - done) / rate : 0.0;
    std::fprintf(stderr, "\rcampaign: %zu/%zu samples, %.1f samples/s, ETA %.0f s   ", done, total_, rate, eta);
    std::fflush(stderr);
    printed_ = true;
  }
  void finish() {
    if (printed_) {
      std::fputc('\n', stderr);
      std::fflush(stderr);
    }
  }

 private:
  bool enabled_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  bool printed_ = false;
};

std::string percent(double fraction) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(3);
  os << 100.0 * fraction << " %";
  return os.str();
}

/// A slot as it travels to rank 0: its outcome (moved out), or its exception's kind and text.
ShardOutcome to_shard(Slot& slot) {
  ShardOutcome out;
  out.index = slot.index;
  if (!slot.error) {
    out.outcome = std::move(slot.outcome);
    return out;
  }
  out.error = ShardOutcome::Error::other;
  try {
    std::rethrow_exception(slot.error);
  } catch (const std::invalid_argument& e) {
    out.error = ShardOutcome::Error::invalid_argument;
    out.error_message = e.what();
  } catch (const std::exception& e) {
    out.error_message = e.what();
  } catch (...) {
    out.error_message = "unknown exception";
  }
  return out;
}

/// Rank 0: every process's outcomes of the round [begin, begin + count) as slots in index
/// order (parameters not yet filled). Throws std::runtime_error if an index is missing,
/// repeated or outside the round.
std::vector<Slot> slots_of_round(std::vector<ShardOutcome> all, std::uint64_t begin, std::size_t count) {
  if (all.size() != count) {
    throw std::runtime_error("campaign: rank 0 received " + std::to_string(all.size()) + " outcomes of a round of " +
                             std::to_string(count) + " samples");
  }
  std::vector<Slot> slots(count);
  std::vector<char> seen(count, 0);
  for (ShardOutcome& o : all) {
    if (o.index < begin || o.index >= begin + count || seen[o.index - begin] != 0) {
      throw std::runtime_error("campaign: rank 0 received sample " + std::to_string(o.index) +
                               " twice or outside the round");
    }
    const auto at = static_cast<std::size_t>(o.index - begin);
    seen[at] = 1;
    Slot& slot = slots[at];
    slot.index = o.index;
    if (o.error == ShardOutcome::Error::invalid_argument) {
      slot.error = std::make_exception_ptr(std::invalid_argument(o.error_message));
    } else if (o.error != ShardOutcome::Error::none) {
      slot.error = std::make_exception_ptr(std::runtime_error(o.error_message));
    } else {
      slot.outcome = std::move(o.outcome);
    }
  }
  return slots;
}

}  // namespace

void CampaignOptions::validate() const {
  if (samples == 0) throw std::invalid_argument("CampaignOptions.samples: must be at least 1");
  if (batch == 0) throw std::invalid_argument("CampaignOptions.batch: must be at least 1");
  if (threads > kMaxThreads) {
    throw std::invalid_argument("CampaignOptions.threads: must be at most " + std::to_string(kMaxThreads) +
                                " (0 = hardware concurrency), got " + std::to_string(threads));
  }
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument("CampaignOptions.confidence: must lie in (0, 1), got " +
                                std::to_string(confidence));
  }
}

const MetricStatistics& CampaignResult::metric(const std::string& name) const {
  for (const auto& m : metrics) {
    if (m.name == name) return m;
  }
  throw std::invalid_argument("CampaignResult::metric: no sample reported metric '" + name + "'");
}

std::string CampaignResult::summary() const {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os << samples << " samples: " << passed << " passed, " << failed << " failed";
  if (simulation_failures > 0) os << " (" << simulation_failures << " simulation failures)";
  os << "; failure probability <= " << percent(failure_upper_bound) << " (" << percent(confidence)
     << " Clopper-Pearson)";
  if (!worst.empty()) {
    os << "; worst margin ";
    os.precision(3);
    if (!worst.front().ok) {
      os << "simulation failure";
    } else {
      os << worst.front().min_margin;
    }
    os << " at sample " << worst.front().index;
  }
  os.precision(3);
  os << "; " << seconds << " s on ";
  if (processes > 1) os << processes << " processes x ";
  os << threads_used << (threads_used == 1 ? " thread" : " threads");
  return os.str();
}

CampaignResult run_campaign(const UncertaintySet& set, const SampleEvaluator& evaluator,
                            const CampaignOptions& options, const std::vector<double>& envelope_grid) {
  options.validate();
  set.validate();
  if (!evaluator) throw std::invalid_argument("run_campaign: the evaluator must not be empty");
  for (std::size_t i = 0; i < envelope_grid.size(); ++i) {
    if (!std::isfinite(envelope_grid[i])) {
      throw std::invalid_argument("run_campaign: envelope_grid[" + std::to_string(i) + "] must be finite");
    }
  }
  SampleExchange* const exchange = options.exchange;
  const unsigned ranks = exchange != nullptr ? exchange->size() : 1U;
  const unsigned me = exchange != nullptr ? exchange->rank() : 0U;
  if (ranks == 0 || me >= ranks) {
    throw std::invalid_argument("CampaignOptions.exchange: rank " + std::to_string(me) + " of " +
                                std::to_string(ranks) + " processes");
  }
  const auto start = std::chrono::steady_clock::now();

  unsigned threads = options.threads != 0 ? options.threads : std::thread::hardware_concurrency();
  threads = std::max(1U, threads);
  const std::size_t batch = std::min(options.batch, options.samples);
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, batch));
  // One round: `batch` samples per process, consecutive indices dealt out by index mod ranks.
  const std::size_t round = batch * ranks;

  CampaignResult result;
  result.confidence = options.confidence;
  result.threads_used = threads;
  result.processes = ranks;
  result.reduced = me == 0;

  const std::size_t grid_size = envelope_grid.size();
  Envelope& envelope = result.envelope;
  envelope.grid = envelope_grid;
  std::vector<double> envelope_sum(grid_size, 0.0);
  if (grid_size > 0) {
    envelope.min.assign(grid_size, std::numeric_limits<double>::quiet_NaN());
    envelope.max.assign(grid_size, std::numeric_limits<double>::quiet_NaN());
    envelope.mean.assign(grid_size, std::numeric_limits<double>::quiet_NaN());
  }

  std::vector<MetricAccumulator> metrics;
  std::map<std::string, std::size_t> metric_position;
  WorstKeeper worst(options.keep_worst);
  Progress progress(options.progress && me == 0, options.samples);

  // Folds one sample into the statistics; samples must arrive in index order.
  const auto reduce = [&](const Slot& slot) {
    const SampleOutcome& o = slot.outcome;
    ++result.samples;
    if (!o.ok) ++result.simulation_failures;
    if (o.ok && o.pass) {
      ++result.passed;
    } else {
      ++result.failed;
    }
    for (const auto& [name, value] : o.metrics) {
      auto it = metric_position.find(name);
      if (it == metric_position.end()) {
        it = metric_position.emplace(name, metrics.size()).first;
        metrics.emplace_back(name);
      }
      metrics[it->second].add(value);
    }
    if (grid_size > 0 && !o.envelope_values.empty()) {
      if (o.envelope_values.size() != grid_size) {
        throw std::invalid_argument("SampleOutcome.envelope_values: sample " + std::to_string(slot.index) + " has " +
                                    std::to_string(o.envelope_values.size()) + " values, the envelope grid " +
                                    std::to_string(grid_size));
      }
      for (std::size_t g = 0; g < grid_size; ++g) {
        const double v = o.envelope_values[g];
        envelope.min[g] = envelope.count == 0 ? v : std::min(envelope.min[g], v);
        envelope.max[g] = envelope.count == 0 ? v : std::max(envelope.max[g], v);
        envelope_sum[g] += v;
      }
      if (envelope.count == 0) {
        envelope.time_scale = o.envelope_time_scale;
      } else if (!(envelope.time_scale == o.envelope_time_scale)) {
        envelope.time_scale = std::numeric_limits<double>::quiet_NaN();
      }
      ++envelope.count;
    }
    worst.offer(slot);
  };

  std::vector<Slot> slots(batch);
  std::uint64_t round_begin = 0;
  BatchPool pool(threads, [&](std::size_t s) {
    Slot& slot = slots[s];
    slot.index = round_begin + me + static_cast<std::uint64_t>(s) * ranks;
    slot.error = nullptr;
    try {
      slot.parameters = sample(set, options.seed, slot.index);
      slot.outcome = evaluator(slot.index, slot.parameters);
    } catch (...) {
      slot.error = std::current_exception();
    }
  });

  for (std::size_t done = 0; done < options.samples;) {
    const std::size_t count = std::min(round, options.samples - done);
    round_begin = static_cast<std::uint64_t>(done);
    // This process's share of indices round_begin + me, + me + ranks, … below round_begin + count.
    const std::size_t local = count > me ? (count - me + ranks - 1) / ranks : 0;
    pool.run(local);
    if (exchange == nullptr) {
      for (std::size_t s = 0; s < local; ++s) {
        if (slots[s].error) std::rethrow_exception(slots[s].error);
      }
      for (std::size_t s = 0; s < local; ++s) reduce(slots[s]);
    } else {
      std::vector<ShardOutcome> mine;
      mine.reserve(local);
      for (std::size_t s = 0; s < local; ++s) mine.push_back(to_shard(slots[s]));
      std::vector<ShardOutcome> all = exchange->gather(mine);
      std::exception_ptr failure;
      if (me == 0) {
        try {
          std::vector<Slot> merged = slots_of_round(std::move(all), round_begin, count);
          for (const Slot& slot : merged) {
            if (slot.error) std::rethrow_exception(slot.error);
          }
          for (Slot& slot : merged) {
            slot.parameters = sample(set, options.seed, slot.index);
            reduce(slot);
          }
        } catch (...) {
          failure = std::current_exception();
        }
      }
      const bool stop = exchange->broadcast_stop(failure != nullptr);
      if (failure) std::rethrow_exception(failure);
      if (stop) throw StoppedByRoot();
    }
    done += count;
    progress.update(done);
  }
  progress.finish();
  if (me != 0) {
    result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
  }

  if (envelope.count > 0) {
    for (std::size_t g = 0; g < grid_size; ++g) {
      envelope.mean[g] = envelope_sum[g] / static_cast<double>(envelope.count);
    }
  }
  result.metrics.reserve(metrics.size());
  for (const auto& m : metrics) result.metrics.push_back(m.statistics());
  result.worst = worst.take();
  result.pass_rate = static_cast<double>(result.passed) / static_cast<double>(result.samples);
  result.failure_upper_bound = clopper_pearson_upper(result.failed, result.samples, options.confidence);
  result.failure_lower_bound = clopper_pearson_lower(result.failed, result.samples, options.confidence);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace smc::verify
