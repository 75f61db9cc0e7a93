#pragma once
// Monte Carlo robustness campaigns over an uncertainty set, generic over what one sample
// does: the caller's SampleEvaluator simulates (or otherwise checks) one parameter set and
// reports pass/fail, the tightest requirement margin, metrics and optionally one signal on
// a fixed grid; run_campaign() draws the parameter sets, evaluates them on a thread pool
// and reduces everything into constant-memory statistics. Full description, formulas and
// sources in docs/campaigns.md.
//
// Determinism: sample i gets sample(set, seed, i) (uncertainty.hpp); samples are evaluated
// in batches of `batch` consecutive indices in parallel, each outcome stored in its slot, and
// every batch is reduced sequentially in index order. So the result (everything but `seconds`
// and `threads_used`) is bit-identical for any thread count and any batch size, provided the
// evaluator is a deterministic function of (index, parameters).
//
// Memory: O(batch + metrics + keep_worst + envelope grid), independent of `samples`.
//
// Several processes (CampaignOptions::exchange, sample_exchange.hpp) share the samples by
// index and rank 0 reduces them in the same order: the result does not depend on the number
// of processes either.
#include "smc/verify/uncertainty.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace smc::verify {

class SampleExchange;  // sample_exchange.hpp: campaigns shared among processes

struct CampaignOptions {
  std::size_t samples = 100;   ///< number of samples, indices 0 … samples − 1 (≥ 1)
  unsigned threads = 0;        ///< worker threads incl. the caller; 0 = std::thread::hardware_concurrency()
  std::uint64_t seed = 1;      ///< stream of the parameter sets (uncertainty.hpp sample())
  std::size_t keep_worst = 5;  ///< how many lowest-margin samples to keep in full (0 = none)
  std::size_t batch = 64;      ///< samples evaluated in parallel before a reduction (≥ 1);
                               ///< larger = less synchronisation, more memory (one outcome each)
  bool progress = false;       ///< samples done, rate and ETA on stderr (only if it is a terminal)
  double confidence = 0.95;    ///< level of the Clopper–Pearson failure bound, in (0, 1)
  /// Optional: share the samples with other processes (sample_exchange.hpp; not owned). Each
  /// process evaluates its share with `threads` threads, `batch` samples per round; rank 0
  /// reduces and returns the campaign's statistics, identical to a one-process run.
  SampleExchange* exchange = nullptr;
  /// Throws std::invalid_argument "CampaignOptions.<field>: …" (samples = 0, batch = 0,
  /// threads > 1024, confidence outside (0, 1)).
  void validate() const;
};

/// What the evaluator reports for one sample.
struct SampleOutcome {
  bool ok = true;    ///< the simulation succeeded (false: a numerical failure, counted as failed)
  bool pass = true;  ///< every requirement held (a sample passes iff ok && pass)
  double min_margin = std::numeric_limits<double>::quiet_NaN();  ///< smallest relative requirement margin
  std::vector<std::pair<std::string, double>> metrics;  ///< (name, value); fed to MetricStatistics
  std::string failure;                 ///< the first failure's text ("" if none)
  /// Optional: one signal on the campaign's envelope grid (exactly grid.size() values when
  /// the grid is not empty; a sample that leaves it empty does not contribute).
  std::vector<double> envelope_values;
  /// Optional: what the grid's unit maps to for this sample (e.g. its duration in seconds when
  /// the grid is a fraction of the run), so the envelope can be drawn against time.
  double envelope_time_scale = std::numeric_limits<double>::quiet_NaN();
};

/// Evaluates sample `index` at `parameters`. Called concurrently from several threads: it must
/// be thread-safe, and for reproducible campaigns a deterministic function of its arguments.
/// An exception it throws aborts the campaign (the lowest index's exception is rethrown).
using SampleEvaluator =
    std::function<SampleOutcome(std::uint64_t index, const std::map<std::string, double>& parameters)>;

/// Streaming statistics of one metric over the samples that reported it, in index order.
/// count, mean, std_dev (sample, n − 1; Welford), p05 … p99 (P², exact while count ≤ 5) are
/// over the finite values; min and max over all non-NaN values (so an "+inf = never settled"
/// shows up in max); non_finite counts the NaN and ±inf values left out of the moments.
/// Unavailable statistics are NaN.
struct MetricStatistics {
  std::string name;
  std::size_t count = 0;
  std::size_t non_finite = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double std_dev = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double p05 = std::numeric_limits<double>::quiet_NaN();
  double p50 = std::numeric_limits<double>::quiet_NaN();
  double p95 = std::numeric_limits<double>::quiet_NaN();
  double p99 = std::numeric_limits<double>::quiet_NaN();
};

/// One of the keep_worst samples with the smallest margin, kept in full. Ranking key: −inf for
/// a simulation failure (ok = false) or a failing sample without a margin (NaN), +inf for a
/// passing sample without a margin, else min_margin; ties by lower index.
struct WorstSample {
  std::uint64_t index = 0;
  std::map<std::string, double> parameters;
  bool ok = true;
  bool pass = true;
  double min_margin = std::numeric_limits<double>::quiet_NaN();  ///< as reported
  std::string failure;
  std::vector<std::pair<std::string, double>> metrics;
};

/// Pointwise envelope of SampleOutcome::envelope_values across the samples that provided them.
struct Envelope {
  std::vector<double> grid;  ///< the campaign's envelope grid
  std::vector<double> min;   ///< per grid point
  std::vector<double> max;
  std::vector<double> mean;  ///< running sum in index order / count
  std::size_t count = 0;     ///< samples that contributed
  /// The contributors' SampleOutcome::envelope_time_scale when they all agree (bit for bit),
  /// else NaN.
  double time_scale = std::numeric_limits<double>::quiet_NaN();
  bool empty() const { return grid.empty(); }
};

struct CampaignResult {
  std::size_t samples = 0;
  std::size_t passed = 0;               ///< ok && pass
  std::size_t failed = 0;               ///< samples − passed (includes simulation failures)
  std::size_t simulation_failures = 0;  ///< ok = false
  double pass_rate = 0.0;               ///< passed / samples
  /// Clopper–Pearson upper limit of the failure probability at `confidence` (two-sided
  /// convention, clopper_pearson.hpp): Beta⁻¹(1 − α/2; k + 1, n − k), 1 − (α/2)^{1/n} for k = 0.
  double failure_upper_bound = 1.0;
  double failure_lower_bound = 0.0;     ///< the matching lower limit Beta⁻¹(α/2; k, n − k + 1)
  double confidence = 0.95;
  std::vector<MetricStatistics> metrics;  ///< per metric name, in first-seen order
  std::vector<WorstSample> worst;         ///< ascending ranking key (see WorstSample)
  Envelope envelope;                      ///< empty unless an envelope grid was given
  double seconds = 0.0;                   ///< wall-clock time (not deterministic)
  unsigned threads_used = 0;              ///< min(threads, batch, samples), per process
  unsigned processes = 1;                 ///< CampaignOptions::exchange's size(), else 1
  /// False on the ranks other than 0 of a shared campaign: they evaluated their share and hold
  /// no statistics (samples = 0); rank 0's result is the campaign's.
  bool reduced = true;
  /// e.g. "1000 samples: 987 passed, 13 failed (2 simulation failures); failure probability
  /// <= 2.21 % (95 % Clopper-Pearson); worst margin -0.12 at sample 41; 3.2 s on 4 threads"
  std::string summary() const;
  /// The statistics of metric `name`; throws std::invalid_argument if no sample reported it.
  const MetricStatistics& metric(const std::string& name) const;
};

/// Runs options.samples evaluations of `evaluator` at sample(set, options.seed, i) and reduces
/// them (see the header comment). Throws std::invalid_argument for invalid options or set, an
/// empty evaluator, a non-finite envelope grid, or an outcome whose envelope_values length
/// differs from the grid's; rethrows an evaluator's exception (the lowest index's; in a shared
/// campaign rank 0 rethrows it as std::invalid_argument or std::runtime_error with its
/// message, the other ranks throw StoppedByRoot, a std::runtime_error "campaign: stopped by rank 0 …").
CampaignResult run_campaign(const UncertaintySet& set, const SampleEvaluator& evaluator,
                            const CampaignOptions& options, const std::vector<double>& envelope_grid = {});

}  // namespace smc::verify
