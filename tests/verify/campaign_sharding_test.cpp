// Campaigns shared among processes (verify/sample_exchange.hpp) without MPI: K ranks are K
// threads joined by an in-memory SampleExchange (in_memory_exchange.hpp); every outcome really
// travels encoded.
// The merged result must be bit-identical to a one-process run for any K, thread count and
// batch; an evaluator's error must stop every rank; the outcome encoding must round-trip
// NaN payloads and reject truncated buffers. (The MPI transport itself: tests/cli.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "smc/verify/campaign.hpp"
#include "smc/verify/sample_exchange.hpp"
#include "smc/verify/uncertainty.hpp"
#include "in_memory_exchange.hpp"

namespace {

using smc::verify::CampaignOptions;
using smc::verify::CampaignResult;
using smc::verify::SampleOutcome;
using smc::verify::ShardOutcome;
using smc::verify::UncertainParameter;
using smc::verify::UncertaintySet;

UncertaintySet two_parameters() {
  UncertaintySet set;
  set.parameters = {UncertainParameter::uniform("mass", 0.5, 2.0), UncertainParameter::normal("gain", 1.0, 0.2, 0.5, 1.5)};
  return set;
}

/// Deterministic in (index, parameters): failures, NaN and infinite metrics, an envelope.
SampleOutcome evaluate(std::uint64_t index, const std::map<std::string, double>& p) {
  SampleOutcome o;
  const double m = p.at("mass"), g = p.at("gain");
  o.min_margin = 1.2 - m * g;
  o.pass = o.min_margin >= 0.0;
  o.ok = index % 41 != 5;
  if (!o.ok) o.failure = "simulated integrator failure at sample " + std::to_string(index);
  o.metrics = {{"peak", m * g + 0.001 * static_cast<double>(index % 7)},
               {"settling", index % 13 == 0 ? std::numeric_limits<double>::infinity() : 0.3 * m}};
  if (index % 17 == 3) o.metrics.emplace_back("rare", std::nan(""));
  o.envelope_values = {m, g, m - g};
  o.envelope_time_scale = 5.0;
  return o;
}

std::string hex(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", x);
  return buf;
}

/// Everything of a result that must not depend on how it was computed (not seconds, threads
/// or processes), doubles in hexadecimal: equal strings = bit-identical statistics.
std::string fingerprint(const CampaignResult& r) {
  std::string s = std::to_string(r.samples) + " " + std::to_string(r.passed) + " " + std::to_string(r.failed) + " " +
                  std::to_string(r.simulation_failures) + " " + hex(r.pass_rate) + " " + hex(r.failure_upper_bound) +
                  " " + hex(r.failure_lower_bound) + "\n";
  for (const auto& m : r.metrics) {
    s += m.name + " " + std::to_string(m.count) + " " + std::to_string(m.non_finite);
    for (double v : {m.mean, m.std_dev, m.min, m.max, m.p05, m.p50, m.p95, m.p99}) s += " " + hex(v);
    s += "\n";
  }
  for (const auto& w : r.worst) {
    s += "worst " + std::to_string(w.index) + " " + hex(w.min_margin) + " " + w.failure;
    for (const auto& [k, v] : w.parameters) s += " " + k + "=" + hex(v);
    s += "\n";
  }
  s += "envelope " + std::to_string(r.envelope.count) + " " + hex(r.envelope.time_scale);
  for (const auto* series : {&r.envelope.min, &r.envelope.max, &r.envelope.mean}) {
    for (double v : *series) s += " " + hex(v);
  }
  return s;
}

/// Runs the campaign on `ranks` thread-ranks; returns every rank's result (or rethrows the
/// exception of rank `rethrow_from`, recording the others' messages in `messages`).
std::vector<CampaignResult> run_shared(unsigned ranks, CampaignOptions options,
                                       const smc::verify::SampleEvaluator& evaluator,
                                       std::vector<std::string>* messages = nullptr) {
  smc::verify_test::SharedWorld world(ranks);
  std::vector<CampaignResult> results(ranks);
  std::vector<std::exception_ptr> errors(ranks);
  std::vector<std::thread> threads;
  for (unsigned r = 0; r < ranks; ++r) {
    threads.emplace_back([&, r] {
      smc::verify_test::InMemoryExchange exchange(world, r);
      CampaignOptions o = options;
      o.exchange = &exchange;
      try {
        results[r] = smc::verify::run_campaign(two_parameters(), evaluator, o, {0.0, 0.5, 1.0});
      } catch (...) {
        errors[r] = std::current_exception();
      }
    });
  }
  for (auto& t : threads) t.join();
  for (unsigned r = 0; r < ranks; ++r) {
    if (!errors[r]) continue;
    if (messages == nullptr) std::rethrow_exception(errors[r]);
    try {
      std::rethrow_exception(errors[r]);
    } catch (const std::invalid_argument& e) {
      messages->push_back(std::string("invalid_argument: ") + e.what());
    } catch (const std::exception& e) {
      messages->push_back(std::string("other: ") + e.what());
    }
  }
  return results;
}

TEST(CampaignSharding, MergedStatisticsAreBitIdenticalToOneProcess) {
  CampaignOptions base;
  base.samples = 613;
  base.seed = 77;
  base.keep_worst = 6;
  base.threads = 1;
  base.batch = 32;
  const CampaignResult single = smc::verify::run_campaign(two_parameters(), evaluate, base, {0.0, 0.5, 1.0});
  ASSERT_EQ(single.samples, 613U);
  ASSERT_GT(single.failed, 0U);
  ASSERT_GT(single.simulation_failures, 0U);
  const std::string expected = fingerprint(single);
  for (const unsigned ranks : {1U, 2U, 3U, 5U}) {
    for (const unsigned threads : {1U, 2U}) {
      for (const std::size_t batch : {std::size_t{1}, std::size_t{10}, std::size_t{64}}) {
        CampaignOptions o = base;
        o.threads = threads;
        o.batch = batch;
        const auto results = run_shared(ranks, o, evaluate);
        const std::string what =
            std::to_string(ranks) + " ranks, " + std::to_string(threads) + " threads, batch " + std::to_string(batch);
        ASSERT_TRUE(results[0].reduced) << what;
        EXPECT_EQ(results[0].processes, ranks) << what;
        EXPECT_EQ(fingerprint(results[0]), expected) << what;
        for (unsigned r = 1; r < ranks; ++r) {
          EXPECT_FALSE(results[r].reduced) << what;
          EXPECT_EQ(results[r].samples, 0U) << what;
        }
      }
    }
  }
}

TEST(CampaignSharding, EveryRankEvaluatesOnlyItsShare) {
  constexpr unsigned kRanks = 3;
  std::mutex mutex;
  std::map<std::thread::id, std::vector<std::uint64_t>> seen;
  const auto recording = [&](std::uint64_t index, const std::map<std::string, double>& p) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      seen[std::this_thread::get_id()].push_back(index);
    }
    return evaluate(index, p);
  };
  CampaignOptions o;
  o.samples = 100;
  o.threads = 1;  // one evaluating thread per rank: a thread id identifies its rank
  o.batch = 8;
  run_shared(kRanks, o, recording);
  ASSERT_EQ(seen.size(), kRanks);
  std::vector<int> evaluated(100, 0);
  for (const auto& [id, indices] : seen) {
    const std::uint64_t residue = indices.front() % kRanks;
    for (const std::uint64_t i : indices) {
      EXPECT_EQ(i % kRanks, residue) << "sample " << i << " evaluated by the rank of residue " << residue;
      ++evaluated[static_cast<std::size_t>(i)];
    }
  }
  for (std::size_t i = 0; i < evaluated.size(); ++i) EXPECT_EQ(evaluated[i], 1) << "sample " << i;
}

TEST(CampaignSharding, AnEvaluatorErrorOnAnyRankStopsEveryRank) {
  const auto throwing = [](std::uint64_t index, const std::map<std::string, double>& p) {
    if (index == 44) throw std::invalid_argument("bad parameter at sample 44");
    if (index == 61) throw std::runtime_error("integrator exploded at sample 61");
    return evaluate(index, p);
  };
  CampaignOptions o;
  o.samples = 200;
  o.threads = 2;
  o.batch = 16;
  std::vector<std::string> messages;
  run_shared(2, o, throwing, &messages);
  ASSERT_EQ(messages.size(), 2U);
  // Both errors fall in one round (32 samples): rank 0 evaluated 44, rank 1 evaluated 61.
  // Rank 0 rethrows the lowest index's error with its type; rank 1 is told rank 0 stopped.
  EXPECT_EQ(messages[0], "invalid_argument: bad parameter at sample 44");
  EXPECT_NE(messages[1].find("stopped by rank 0"), std::string::npos) << messages[1];
}

TEST(CampaignSharding, OutcomeEncodingRoundTripsBitsAndRejectsBadBuffers) {
  ShardOutcome a;
  a.index = 0xFFFFFFFFFFFFULL;
  a.outcome.ok = false;
  a.outcome.pass = false;
  a.outcome.min_margin = -0.0;
  a.outcome.metrics = {{"nan", std::nan("0x5")}, {"inf", -std::numeric_limits<double>::infinity()}, {"", 1e-310}};
  a.outcome.failure = std::string("with\0nul", 8);
  a.outcome.envelope_values = {1.0, std::numeric_limits<double>::max()};
  ShardOutcome b;
  b.index = 3;
  b.error = ShardOutcome::Error::invalid_argument;
  b.error_message = "why";
  const std::vector<char> bytes = smc::verify::encode_shard_outcomes({a, b});
  const auto back = smc::verify::decode_shard_outcomes(bytes.data(), bytes.size());
  ASSERT_EQ(back.size(), 2U);
  EXPECT_EQ(back[0].index, a.index);
  EXPECT_FALSE(back[0].outcome.ok);
  EXPECT_TRUE(std::signbit(back[0].outcome.min_margin));
  ASSERT_EQ(back[0].outcome.metrics.size(), 3U);
  std::uint64_t sent = 0, received = 0;
  std::memcpy(&sent, &a.outcome.metrics[0].second, 8);
  std::memcpy(&received, &back[0].outcome.metrics[0].second, 8);
  EXPECT_EQ(received, sent) << "the NaN payload";
  EXPECT_EQ(back[0].outcome.metrics[2].second, 1e-310);
  EXPECT_EQ(back[0].outcome.failure, a.outcome.failure);
  EXPECT_EQ(back[0].outcome.envelope_values, a.outcome.envelope_values);
  EXPECT_TRUE(std::isnan(back[0].outcome.envelope_time_scale));
  EXPECT_EQ(back[1].error, ShardOutcome::Error::invalid_argument);
  EXPECT_EQ(back[1].error_message, "why");
}

TEST(CampaignSharding, TruncatedOrCorruptBuffersAreRefused) {
  ShardOutcome a;
  a.outcome.metrics = {{"x", 1.0}};
  const std::vector<char> bytes = smc::verify::encode_shard_outcomes({a});
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    EXPECT_THROW(smc::verify::decode_shard_outcomes(bytes.data(), cut), std::runtime_error) << "cut at " << cut;
  }
  std::vector<char> trailing = bytes;
  trailing.push_back('x');
  EXPECT_THROW(smc::verify::decode_shard_outcomes(trailing.data(), trailing.size()), std::runtime_error);
  std::vector<char> bad_kind = bytes;
  bad_kind[16] = 9;  // the error kind of the first outcome (after the count and the index)
  EXPECT_THROW(smc::verify::decode_shard_outcomes(bad_kind.data(), bad_kind.size()), std::runtime_error);
}

}  // namespace
