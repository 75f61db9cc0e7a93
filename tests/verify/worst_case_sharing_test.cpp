// The worst-case search shared among processes (verify/worst_case.hpp, options.exchange)
// without MPI: K ranks are K threads joined by the in-memory SampleExchange. Rank 0's merged
// result must find what the single-process search finds, account for every evaluation of
// every rank, keep each rank's global phase in its slab, be deterministic for a given K, equal
// the single-process search for K = 1, and stop every rank on one rank's error.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "in_memory_exchange.hpp"
#include "smc/verify/campaign.hpp"
#include "smc/verify/sample_exchange.hpp"
#include "smc/verify/worst_case.hpp"

namespace {

using smc::verify::SampleEvaluator;
using smc::verify::SampleOutcome;
using smc::verify::UncertainParameter;
using smc::verify::UncertaintySet;
using smc::verify::WorstCaseOptions;
using smc::verify::WorstCaseResult;
using smc::verify::WorstCaseStatus;

UncertaintySet box3() {
  UncertaintySet set;
  set.parameters = {UncertainParameter::uniform("mass", 10.0, 20.0), UncertainParameter::uniform("gain", 0.5, 1.5),
                    UncertainParameter::fixed("supply", 7e5), UncertainParameter::uniform("delay", 0.0, 0.1)};
  return set;
}

/// Normalised coordinates of a point of box3().
std::vector<double> unit_of(const std::map<std::string, double>& p) {
  return {(p.at("mass") - 10.0) / 10.0, p.at("gain") - 0.5, p.at("delay") / 0.1};
}

/// Squared distance of a point of box3() to c, in normalised coordinates.
double squared_distance(const std::map<std::string, double>& p, const std::vector<double>& c) {
  const std::vector<double> x = unit_of(p);
  double d2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) d2 += (x[i] - c[i]) * (x[i] - c[i]);
  return d2;
}

/// A smooth passing margin with its minimum 0.1 at c = (0.37, 0.64, 0.22), off every slab edge.
SampleOutcome bowl(std::uint64_t, const std::map<std::string, double>& p) {
  const double d2 = squared_distance(p, {0.37, 0.64, 0.22});
  SampleOutcome o;
  o.min_margin = 0.1 + d2;
  o.pass = true;
  o.metrics = {{"d2", d2}};
  return o;
}

/// A small failure ball (radius 0.06) around (0.81, 0.3, 0.7), in the last of two or three slabs.
SampleOutcome planted(std::uint64_t, const std::map<std::string, double>& p) {
  const double d2 = squared_distance(p, {0.81, 0.3, 0.7});
  SampleOutcome o;
  o.min_margin = std::sqrt(d2) - 0.06;
  o.pass = o.min_margin >= 0.0;
  if (!o.pass) o.failure = "planted region";
  return o;
}

/// Runs the search on `ranks` thread-ranks, each with its own evaluator (made by `make(rank)`)
/// and options (rank 0's rule); returns every rank's result, or the exception each rank threw.
struct RankOutcome {
  WorstCaseResult result;
  std::exception_ptr error;
};
template <class MakeEvaluator>
std::vector<RankOutcome> run_ranks(unsigned ranks, const UncertaintySet& set, const WorstCaseOptions& root_options,
                                   MakeEvaluator make) {
  smc::verify_test::SharedWorld world(ranks);
  std::vector<RankOutcome> out(ranks);
  std::vector<std::thread> threads;
  for (unsigned r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      smc::verify_test::InMemoryExchange exchange(world, r);
      // Only rank 0's budgets and starts count: the others pass different ones on purpose.
      WorstCaseOptions o = r == 0 ? root_options : WorstCaseOptions{};
      if (r != 0) o.global_evaluations = 7;
      o.exchange = &exchange;
      const SampleEvaluator evaluator = make(r);
      try {
        out[r].result = smc::verify::find_worst_case(set, evaluator, o);
      } catch (...) {
        out[r].error = std::current_exception();
      }
    });
  }
  for (auto& t : threads) t.join();
  return out;
}

/// Everything of a result that must not depend on timing.
std::string fingerprint(const WorstCaseResult& w) {
  std::string s = std::string(smc::verify::to_string(w.status)) + " " + std::to_string(w.min_margin) + " " +
                  std::to_string(w.pass) + " " + w.failure + " " + std::to_string(w.evaluations) + " " +
                  std::to_string(w.global_evaluations);
  for (const auto& [k, v] : w.parameters) s += " " + k + "=" + std::to_string(v);
  for (const auto& [e, m] : w.trace) s += " (" + std::to_string(e) + "," + std::to_string(m) + ")";
  return s;
}

WorstCaseOptions budget(std::size_t global, std::size_t local) {
  WorstCaseOptions o;
  o.global_evaluations = global;
  o.local_evaluations = local;
  return o;
}

TEST(WorstCaseSharing, OneRankIsExactlyTheSingleProcessSearch) {
  const UncertaintySet set = box3();
  WorstCaseOptions o = budget(60, 40);
  o.starts = {{{"mass", 19.0}, {"gain", 0.6}, {"delay", 0.09}}};
  const WorstCaseResult alone = smc::verify::find_worst_case(set, &bowl, o);
  const auto shared = run_ranks(1, set, o, [](unsigned) { return SampleEvaluator(&bowl); });
  ASSERT_FALSE(shared[0].error);
  EXPECT_EQ(fingerprint(shared[0].result), fingerprint(alone));
  EXPECT_EQ(shared[0].result.processes, 1U);
  EXPECT_TRUE(shared[0].result.reduced);
}

TEST(WorstCaseSharing, SeveralRanksFindTheMinimumAndAccountForEveryEvaluation) {
  const UncertaintySet set = box3();
  const WorstCaseOptions o = budget(90, 60);
  const WorstCaseResult alone = smc::verify::find_worst_case(set, &bowl, o);
  EXPECT_NEAR(alone.min_margin, 0.1, 1e-4) << alone.summary();
  for (const unsigned ranks : {2U, 3U}) {
    std::atomic<std::size_t> calls{0};
    std::mutex mutex;
    std::map<unsigned, std::vector<std::pair<std::uint64_t, double>>> seen;  // rank → (index, unit mass)
    const auto make = [&](unsigned rank) {
      return SampleEvaluator([&, rank](std::uint64_t index, const std::map<std::string, double>& p) {
        ++calls;
        {
          std::lock_guard<std::mutex> lock(mutex);
          seen[rank].emplace_back(index, unit_of(p)[0]);
        }
        return bowl(index, p);
      });
    };
    const auto out = run_ranks(ranks, set, o, make);
    for (const auto& r : out) ASSERT_FALSE(r.error);
    const WorstCaseResult& w = out[0].result;
    SCOPED_TRACE(std::to_string(ranks) + " ranks: " + w.summary());
    EXPECT_TRUE(w.reduced);
    EXPECT_EQ(w.processes, ranks);
    EXPECT_EQ(w.status, WorstCaseStatus::no_counterexample);
    EXPECT_NEAR(w.min_margin, 0.1, 1e-4);
    EXPECT_NEAR(unit_of(w.parameters)[0], 0.37, 0.01);
    EXPECT_NEAR(unit_of(w.parameters)[1], 0.64, 0.01);
    EXPECT_EQ(w.evaluations, calls.load());  // the merge counts every rank's evaluations
    EXPECT_LE(w.global_evaluations, o.global_evaluations);
    EXPECT_GT(w.global_evaluations, 0U);
    ASSERT_FALSE(w.trace.empty());
    for (std::size_t i = 1; i < w.trace.size(); ++i) {
      EXPECT_LT(w.trace[i].second, w.trace[i - 1].second);
      EXPECT_GT(w.trace[i].first, w.trace[i - 1].first);
    }
    EXPECT_EQ(w.trace.back().second, w.min_margin);
    for (unsigned r = 0; r < ranks; ++r) {
      if (r > 0) {
        EXPECT_FALSE(out[r].result.reduced);
        EXPECT_GE(out[r].result.min_margin, w.min_margin);  // rank 0 keeps the worst of all shares
      }
      // The first evaluations of every rank are its global phase: inside its slab of the first
      // coordinate (indices count this rank's evaluations, the global phase first).
      const std::size_t global_share = o.global_evaluations / ranks + (r < o.global_evaluations % ranks ? 1 : 0);
      std::size_t in_global = 0;
      for (const auto& [index, u0] : seen[r]) {
        if (index >= global_share) continue;
        ++in_global;
        EXPECT_GE(u0, static_cast<double>(r) / ranks - 1e-12) << "rank " << r << " evaluation " << index;
        EXPECT_LE(u0, static_cast<double>(r + 1) / ranks + 1e-12) << "rank " << r << " evaluation " << index;
      }
      EXPECT_GT(in_global, 0U) << "rank " << r;
    }
    // Deterministic for a given K.
    const auto again = run_ranks(ranks, set, o, [](unsigned) { return SampleEvaluator(&bowl); });
    ASSERT_FALSE(again[0].error);
    EXPECT_EQ(fingerprint(again[0].result), fingerprint(w));
  }
}

TEST(WorstCaseSharing, TheMergedPointIsTheWorstEvaluationOfAnyRank) {
  const UncertaintySet set = box3();
  for (const std::size_t local : {std::size_t{0}, std::size_t{30}}) {
    for (const unsigned ranks : {2U, 3U}) {
      std::mutex mutex;
      double lowest = HUGE_VAL;
      std::map<std::string, double> at;
      const auto make = [&](unsigned) {
        return SampleEvaluator([&](std::uint64_t index, const std::map<std::string, double>& p) {
          const SampleOutcome o = bowl(index, p);
          std::lock_guard<std::mutex> lock(mutex);
          if (o.min_margin < lowest) {
            lowest = o.min_margin;
            at = p;
          }
          return o;
        });
      };
      const auto out = run_ranks(ranks, set, budget(45, local), make);
      ASSERT_FALSE(out[0].error);
      SCOPED_TRACE(std::to_string(ranks) + " ranks, local budget " + std::to_string(local));
      EXPECT_EQ(out[0].result.min_margin, lowest);
      EXPECT_EQ(out[0].result.parameters, at);
      EXPECT_EQ(out[0].result.trace.back().second, lowest);
    }
  }
}

TEST(WorstCaseSharing, ACounterexampleInAnotherRanksSlabIsRank0sResult) {
  const UncertaintySet set = box3();
  WorstCaseOptions o = budget(120, 80);
  o.stop_at_counterexample = true;
  for (const unsigned ranks : {2U, 3U}) {
    const auto out = run_ranks(ranks, set, o, [](unsigned) { return SampleEvaluator(&planted); });
    for (const auto& r : out) ASSERT_FALSE(r.error);
    const WorstCaseResult& w = out[0].result;
    SCOPED_TRACE(std::to_string(ranks) + " ranks: " + w.summary());
    EXPECT_EQ(w.status, WorstCaseStatus::counterexample_found);
    EXPECT_FALSE(w.pass);
    EXPECT_EQ(w.failure, "planted region");
    EXPECT_NEAR(unit_of(w.parameters)[0], 0.81, 0.06);
  }
}

TEST(WorstCaseSharing, AnEvaluatorErrorOnOneRankStopsEveryRank) {
  const UncertaintySet set = box3();
  const WorstCaseOptions o = budget(60, 40);
  for (const unsigned failing : {0U, 1U}) {
    const auto make = [failing](unsigned rank) {
      return SampleEvaluator([rank, failing](std::uint64_t index, const std::map<std::string, double>& p) {
        if (rank == failing && index == 3) throw std::runtime_error("model blew up at evaluation 3");
        return bowl(index, p);
      });
    };
    const auto out = run_ranks(2, set, o, make);
    ASSERT_TRUE(out[0].error) << "rank " << failing << " failed";
    try {
      std::rethrow_exception(out[0].error);
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "model blew up at evaluation 3");
    }
    ASSERT_TRUE(out[1].error);
    EXPECT_THROW(std::rethrow_exception(out[1].error), smc::verify::StoppedByRoot);
  }
}

TEST(WorstCaseSharing, InvalidOptionsOnRank0StopEveryRankWithItsMessage) {
  const UncertaintySet set = box3();
  const auto out = run_ranks(3, set, budget(0, 0), [](unsigned) { return SampleEvaluator(&bowl); });
  ASSERT_TRUE(out[0].error);
  try {
    std::rethrow_exception(out[0].error);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WorstCaseOptions.global_evaluations"), std::string::npos) << e.what();
  }
  for (unsigned r = 1; r < 3; ++r) {
    ASSERT_TRUE(out[r].error);
    EXPECT_THROW(std::rethrow_exception(out[r].error), smc::verify::StoppedByRoot);
  }
}

TEST(WorstCaseSharing, NothingToSearchEvaluatesTheNominalPointOnce) {
  UncertaintySet set;
  set.parameters = {UncertainParameter::fixed("mass", 15.0), UncertainParameter::fixed("gain", 1.0),
                    UncertainParameter::fixed("delay", 0.05)};
  std::atomic<int> calls{0};
  const auto out = run_ranks(2, set, budget(10, 10), [&](unsigned) {
    return SampleEvaluator([&](std::uint64_t index, const std::map<std::string, double>& p) {
      ++calls;
      return bowl(index, p);
    });
  });
  ASSERT_FALSE(out[0].error);
  ASSERT_FALSE(out[1].error);
  EXPECT_EQ(out[0].result.status, WorstCaseStatus::no_dimension);
  EXPECT_EQ(out[0].result.evaluations, 1U);
  EXPECT_EQ(calls.load(), 1);
}

}  // namespace
