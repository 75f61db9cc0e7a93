#include "smc/verify/requirement.hpp"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace smc::verify {

const char* to_string(Comparison comparison) {
  return comparison == Comparison::at_most ? "<=" : ">=";
}

void Requirement::validate() const {
  if (metric.empty()) throw std::invalid_argument("requirement metric: must not be empty");
  if (std::isnan(limit)) {
    throw std::invalid_argument("requirement '" + metric + "' limit: must not be NaN");
  }
}

Requirement Requirement::parse(const std::string& text) {
  const auto pos_le = text.find("<=");
  const auto pos_ge = text.find(">=");
  if ((pos_le == std::string::npos) == (pos_ge == std::string::npos)) {
    throw std::invalid_argument("requirement '" + text + "': expected 'metric <= limit' or 'metric >= limit'");
  }
  const bool le = pos_le != std::string::npos;
  const auto pos = le ? pos_le : pos_ge;
  const auto trim = [](std::string s) {
    const auto b = s.find_first_not_of(" \t");
    const auto e = s.find_last_not_of(" \t");
    return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
  };
  Requirement r;
  r.metric = trim(text.substr(0, pos));
  r.comparison = le ? Comparison::at_most : Comparison::at_least;
  const std::string number = trim(text.substr(pos + 2));
  std::istringstream is(number);
  is.imbue(std::locale::classic());
  double v = 0.0;
  if (!(is >> v) || !is.eof()) {
    throw std::invalid_argument("requirement '" + text + "': limit '" + number + "' is not a number");
  }
  r.limit = v;
  r.validate();
  return r;
}

RequirementCheck check_requirement(const Requirement& requirement, double value) {
  requirement.validate();
  RequirementCheck c;
  c.requirement = requirement;
  c.value = value;
  c.limit = requirement.limit;
  if (std::isnan(value)) {
    c.holds = false;
    c.margin = c.relative_margin = std::numeric_limits<double>::quiet_NaN();
    return c;
  }
  c.margin = requirement.comparison == Comparison::at_most ? c.limit - value : value - c.limit;
  if (std::isnan(c.margin)) c.margin = 0.0;  // inf − inf: value equals an infinite limit
  c.holds = c.margin >= 0.0;
  c.relative_margin = c.limit != 0.0 ? c.margin / std::abs(c.limit)
                                     : std::numeric_limits<double>::quiet_NaN();
  return c;
}

std::string RequirementCheck::summary() const {
  std::ostringstream os;
  os << std::showpos;
  os << requirement.metric << " = " << std::noshowpos << value << ' '
     << to_string(requirement.comparison) << ' ' << limit << ": "
     << (std::isnan(value) ? "undefined" : (holds ? "holds" : "violated")) << ", margin "
     << std::showpos << margin;
  if (!std::isnan(relative_margin)) os << " (" << std::setprecision(3) << 100.0 * relative_margin << " %)";
  return os.str();
}

bool RequirementReport::all_hold() const {
  for (const auto& c : checks) {
    if (!c.holds) return false;
  }
  return true;
}

double RequirementReport::worst_relative_margin() const {
  double w = std::numeric_limits<double>::quiet_NaN();
  for (const auto& c : checks) {
    if (std::isnan(c.relative_margin)) continue;
    w = std::isnan(w) ? c.relative_margin : std::min(w, c.relative_margin);
  }
  return w;
}

std::string RequirementReport::summary() const {
  std::size_t held = 0;
  for (const auto& c : checks) held += c.holds ? 1U : 0U;
  std::ostringstream os;
  os << held << "/" << checks.size() << " requirements hold";
  for (const auto& c : checks) {
    if (!c.holds) os << "; " << c.summary();
  }
  return os.str();
}

RequirementReport check_requirements(const std::vector<Requirement>& requirements,
                                     const MetricTable& metrics, MissingMetric missing) {
  RequirementReport report;
  for (const auto& r : requirements) {
    r.validate();
    if (metrics.contains(r.metric) || missing == MissingMetric::error) {
      report.checks.push_back(check_requirement(r, metrics.value(r.metric)));
    } else if (missing == MissingMetric::fail) {
      report.checks.push_back(check_requirement(r, std::numeric_limits<double>::quiet_NaN()));
    }
  }
  return report;
}

}  // namespace smc::verify
