#include "smc/verify/uncertainty.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace smc::verify {
namespace {

using Distribution = UncertainParameter::Distribution;

constexpr std::uint64_t kGamma = 0x9e3779b97f4a7c15ULL;       // SplitMix64 increment (2⁶⁴/φ)
constexpr std::uint64_t kUnitSalt = 0xa0761d6478bd642fULL;    // separates unit_sample()'s streams
constexpr int kTruncationRetries = 1000;
constexpr double kMinTruncatedMass = 0.01;
constexpr double kUnitSigmaRange = 6.0;  // from_unit(): untruncated sides cut at ±6σ
constexpr std::size_t kMaxBoxParameters = 16;
constexpr double kPi = 3.14159265358979323846;

/// SplitMix64 output function (a bijection of 64-bit words).
std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t splitmix_next(std::uint64_t& state) {
  state += kGamma;
  return mix64(state);
}

/// FNV-1a, 64 bit: a portable hash of a parameter name.
std::uint64_t fnv1a64(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : text) {
    h ^= static_cast<std::uint64_t>(static_cast<unsigned char>(c));
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::uint64_t sample_key(std::uint64_t seed, std::uint64_t index) {
  return mix64(mix64(seed + kGamma) + (index + 1) * kGamma);
}

std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

/// xoshiro256** with its state filled from SplitMix64, uniform doubles from 53 bits and
/// Box–Muller normals (the second value of each pair is kept for the next call).
class Generator {
 public:
  explicit Generator(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& word : s_) word = splitmix_next(z);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// u ∈ [0, 1) on the grid 2⁻⁵³.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = uniform();
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(1.0 - u1));  // 1 − u1 ∈ (0, 1]
    const double theta = 2.0 * kPi * u2;
    spare_ = r * std::sin(theta);
    has_spare_ = true;
    return r * std::cos(theta);
  }

 private:
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

std::string fmt(double v) {
  std::ostringstream os;
  os.imbue(std::locale::classic());
  os.precision(12);
  os << v;
  return os.str();
}

std::string quoted(const std::string& name) { return "'" + name + "'"; }

/// Standard normal CDF Φ(z) = erfc(−z/√2)/2.
double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

/// z in [lo, hi] with Φ(z) = p, by bisection to the last bit (Φ is monotone).
double normal_quantile_in(double p, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (normal_cdf(mid) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double draw(const UncertainParameter& p, Generator& g) {
  switch (p.distribution) {
    case Distribution::uniform:
      return p.low + g.uniform() * (p.high - p.low);
    case Distribution::normal: {
      double x = p.mean + p.std_dev * g.normal();
      for (int attempt = 1; attempt < kTruncationRetries && (x < p.low || x > p.high); ++attempt) {
        x = p.mean + p.std_dev * g.normal();
      }
      return std::clamp(x, p.low, p.high);
    }
    case Distribution::fixed:
      break;
  }
  return p.value;
}

double map_unit(const UncertainParameter& p, double u) {
  switch (p.distribution) {
    case Distribution::uniform:
      return p.low + u * (p.high - p.low);
    case Distribution::normal: {
      const double za = std::max((p.low - p.mean) / p.std_dev, -kUnitSigmaRange);
      const double zb = std::min((p.high - p.mean) / p.std_dev, kUnitSigmaRange);
      const double fa = normal_cdf(za);
      const double fb = normal_cdf(zb);
      const double z = normal_quantile_in(fa + u * (fb - fa), za, zb);
      return std::clamp(p.mean + p.std_dev * z, p.low, p.high);
    }
    case Distribution::fixed:
      break;
  }
  return p.value;
}

}  // namespace

const char* to_string(UncertainParameter::Distribution distribution) {
  switch (distribution) {
    case Distribution::uniform:
      return "uniform";
    case Distribution::normal:
      return "normal";
    case Distribution::fixed:
      break;
  }
  return "fixed";
}

void UncertainParameter::validate() const {
  if (name.empty()) throw std::invalid_argument("UncertainParameter.name: must not be empty");
  const std::string who = " (parameter " + quoted(name) + ")";
  switch (distribution) {
    case Distribution::uniform:
      if (!std::isfinite(low)) {
        throw std::invalid_argument("UncertainParameter.low: must be finite for a uniform parameter, got " +
                                    fmt(low) + who);
      }
      if (!std::isfinite(high)) {
        throw std::invalid_argument("UncertainParameter.high: must be finite for a uniform parameter, got " +
                                    fmt(high) + who);
      }
      if (high < low) {
        throw std::invalid_argument("UncertainParameter.high: must be >= low = " + fmt(low) + ", got " +
                                    fmt(high) + who);
      }
      return;
    case Distribution::normal: {
      if (!std::isfinite(mean)) {
        throw std::invalid_argument("UncertainParameter.mean: must be finite, got " + fmt(mean) + who);
      }
      if (!std::isfinite(std_dev) || !(std_dev > 0.0)) {
        throw std::invalid_argument("UncertainParameter.std_dev: must be finite and > 0 (use fixed() for a "
                                    "constant), got " + fmt(std_dev) + who);
      }
      if (std::isnan(low)) throw std::invalid_argument("UncertainParameter.low: must not be NaN" + who);
      if (std::isnan(high)) throw std::invalid_argument("UncertainParameter.high: must not be NaN" + who);
      if (!(low < high)) {
        throw std::invalid_argument("UncertainParameter.high: the truncation interval needs low < high, got [" +
                                    fmt(low) + ", " + fmt(high) + "]" + who);
      }
      const double mass = normal_cdf((high - mean) / std_dev) - normal_cdf((low - mean) / std_dev);
      if (!(mass >= kMinTruncatedMass)) {
        throw std::invalid_argument("UncertainParameter.low: the truncation interval [" + fmt(low) + ", " +
                                    fmt(high) + "] holds only " + fmt(mass) + " of the N(" + fmt(mean) + ", " +
                                    fmt(std_dev) + "²) probability, at least 0.01 is required" + who);
      }
      return;
    }
    case Distribution::fixed:
      if (!std::isfinite(value)) {
        throw std::invalid_argument("UncertainParameter.value: must be finite, got " + fmt(value) + who);
      }
      return;
  }
  throw std::invalid_argument("UncertainParameter.distribution: unknown value" + who);
}

double UncertainParameter::nominal() const {
  switch (distribution) {
    case Distribution::uniform:
      return 0.5 * (low + high);
    case Distribution::normal:
      return std::clamp(mean, low, high);
    case Distribution::fixed:
      break;
  }
  return value;
}

UncertainParameter UncertainParameter::uniform(std::string name, double low, double high) {
  UncertainParameter p;
  p.name = std::move(name);
  p.distribution = Distribution::uniform;
  p.low = low;
  p.high = high;
  p.mean = 0.5 * (low + high);
  return p;
}

UncertainParameter UncertainParameter::normal(std::string name, double mean, double std_dev, double low,
                                              double high) {
  UncertainParameter p;
  p.name = std::move(name);
  p.distribution = Distribution::normal;
  p.mean = mean;
  p.std_dev = std_dev;
  p.low = low;
  p.high = high;
  return p;
}

UncertainParameter UncertainParameter::fixed(std::string name, double value) {
  UncertainParameter p;
  p.name = std::move(name);
  p.distribution = Distribution::fixed;
  p.value = value;
  p.low = p.high = p.mean = value;
  return p;
}

void UncertaintySet::validate() const {
  std::map<std::string, std::size_t> position;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    parameters[i].validate();
    const auto [it, inserted] = position.emplace(parameters[i].name, i);
    if (!inserted) {
      throw std::invalid_argument("UncertaintySet.parameters: duplicate name " + quoted(parameters[i].name) +
                                  " (entries " + std::to_string(it->second) + " and " + std::to_string(i) + ")");
    }
  }
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    const std::string where = "UncertaintySet.vertices[" + std::to_string(v) + "]: ";
    for (const auto& [name, x] : vertices[v]) {
      const auto it = position.find(name);
      if (it == position.end()) {
        std::string known;
        for (const auto& p : parameters) known += (known.empty() ? "" : ", ") + p.name;
        throw std::invalid_argument(where + "unknown parameter " + quoted(name) + " (known: " +
                                    (known.empty() ? std::string("none") : known) + ")");
      }
      if (!std::isfinite(x)) {
        throw std::invalid_argument(where + "value of " + quoted(name) + " must be finite, got " + fmt(x));
      }
      const UncertainParameter& p = parameters[it->second];
      if (p.distribution == Distribution::fixed) {
        if (x != p.value) {
          throw std::invalid_argument(where + quoted(name) + " = " + fmt(x) + " differs from the fixed value " +
                                      fmt(p.value));
        }
      } else if (x < p.low || x > p.high) {
        throw std::invalid_argument(where + quoted(name) + " = " + fmt(x) + " lies outside [" + fmt(p.low) +
                                    ", " + fmt(p.high) + "]");
      }
    }
  }
}

std::map<std::string, double> UncertaintySet::nominal() const {
  validate();
  std::map<std::string, double> point;
  for (const auto& p : parameters) point.emplace(p.name, p.nominal());
  return point;
}

std::vector<std::map<std::string, double>> UncertaintySet::box_vertices() const {
  validate();
  std::vector<const UncertainParameter*> box;
  for (const auto& p : parameters) {
    if (p.distribution == Distribution::uniform) box.push_back(&p);
  }
  if (box.size() > kMaxBoxParameters) {
    throw std::invalid_argument("UncertaintySet.parameters: box_vertices() takes at most " +
                                std::to_string(kMaxBoxParameters) + " uniform parameters (2^16 corners), got " +
                                std::to_string(box.size()));
  }
  const std::map<std::string, double> centre = nominal();
  const std::size_t corners = std::size_t{1} << box.size();
  std::vector<std::map<std::string, double>> result;
  result.reserve(corners);
  for (std::size_t c = 0; c < corners; ++c) {
    std::map<std::string, double> corner = centre;
    for (std::size_t j = 0; j < box.size(); ++j) {
      corner[box[j]->name] = ((c >> j) & 1U) != 0 ? box[j]->high : box[j]->low;
    }
    result.push_back(std::move(corner));
  }
  return result;
}

std::map<std::string, double> UncertaintySet::complete(const std::map<std::string, double>& partial) const {
  std::map<std::string, double> point = nominal();
  for (const auto& [name, x] : partial) {
    const auto it = point.find(name);
    if (it == point.end()) {
      throw std::invalid_argument("UncertaintySet::complete: unknown parameter " + quoted(name));
    }
    it->second = x;
  }
  return point;
}

std::size_t UncertaintySet::dimension() const {
  return static_cast<std::size_t>(std::count_if(parameters.begin(), parameters.end(), [](const auto& p) {
    return p.distribution != Distribution::fixed;
  }));
}

std::map<std::string, double> sample(const UncertaintySet& set, std::uint64_t seed, std::uint64_t index) {
  set.validate();
  const std::uint64_t key = sample_key(seed, index);
  std::map<std::string, double> point;
  for (const auto& p : set.parameters) {
    Generator g(key ^ fnv1a64(p.name));
    point.emplace(p.name, draw(p, g));
  }
  return point;
}

std::vector<double> unit_sample(const UncertaintySet& set, std::uint64_t seed, std::uint64_t index) {
  set.validate();
  const std::uint64_t key = sample_key(seed, index) ^ kUnitSalt;
  std::vector<double> u;
  u.reserve(set.parameters.size());
  for (const auto& p : set.parameters) {
    if (p.distribution == Distribution::fixed) continue;
    Generator g(key ^ fnv1a64(p.name));
    u.push_back(g.uniform());
  }
  return u;
}

std::map<std::string, double> from_unit(const UncertaintySet& set, const std::vector<double>& u) {
  set.validate();
  if (u.size() != set.dimension()) {
    throw std::invalid_argument("from_unit: u has " + std::to_string(u.size()) + " coordinates, the set has " +
                                std::to_string(set.dimension()) + " non-fixed parameters");
  }
  std::map<std::string, double> point;
  std::size_t k = 0;
  for (const auto& p : set.parameters) {
    if (p.distribution == Distribution::fixed) {
      point.emplace(p.name, p.value);
      continue;
    }
    const double uk = u[k];
    if (!(uk >= 0.0 && uk <= 1.0)) {
      throw std::invalid_argument("from_unit: u[" + std::to_string(k) + "] (" + quoted(p.name) +
                                  ") must lie in [0, 1], got " + fmt(uk));
    }
    point.emplace(p.name, map_unit(p, uk));
    ++k;
  }
  return point;
}

}  // namespace smc::verify
