#pragma once
// A requirement on a closed-loop metric, "metric ≤ limit" or "metric ≥ limit", checked
// with a signed margin: positive inside the limit, negative outside.
//   at_most:  margin = limit − value      at_least:  margin = value − limit
//   relative_margin = margin / |limit|   (NaN for limit = 0)
// A NaN metric (not applicable) never holds and has NaN margins.
#include "smc/verify/metrics.hpp"

#include <string>
#include <vector>

namespace smc::verify {

enum class Comparison { at_most, at_least };
const char* to_string(Comparison comparison);  ///< "<=" / ">="

struct Requirement {
  std::string metric;  ///< a name of Metrics::table(), e.g. "settling_time", "segment1.overshoot_percent"
  Comparison comparison = Comparison::at_most;
  double limit = 0.0;
  void validate() const;  ///< throws std::invalid_argument (empty name, NaN limit)
  /// Parses "name <= value" or "name >= value" (spaces optional).
  static Requirement parse(const std::string& text);
};

struct RequirementCheck {
  Requirement requirement;
  double value = 0.0;
  double limit = 0.0;
  bool holds = false;
  double margin = 0.0;
  double relative_margin = 0.0;
  std::string summary() const;  ///< e.g. "settling_time = 0.61 <= 0.8: holds, margin +0.19 (+24 %)"
};

RequirementCheck check_requirement(const Requirement& requirement, double value);

struct RequirementReport {
  std::vector<RequirementCheck> checks;
  bool all_hold() const;
  /// The smallest relative margin (the tightest requirement); NaN without checks.
  double worst_relative_margin() const;
  std::string summary() const;
};

/// What check_requirements does with a requirement whose metric the table lacks.
enum class MissingMetric {
  error,  ///< throw std::invalid_argument naming it (a misspelt metric)
  fail,   ///< a failing check with value NaN (the run did not produce it)
  skip,   ///< no check (the metric does not apply to this run)
};

/// Looks every requirement's metric up in the table; a missing one as `missing` says.
RequirementReport check_requirements(const std::vector<Requirement>& requirements,
                                     const MetricTable& metrics, MissingMetric missing = MissingMetric::error);

}  // namespace smc::verify
