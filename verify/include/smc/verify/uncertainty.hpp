#pragma once
// Uncertainty sets for robustness campaigns: named plant/controller parameters that are
// uniform on a box side, (optionally truncated) normal, or fixed, plus an explicit list of
// vertices; and the deterministic sampler that draws parameter sets from them.
//
// Determinism (docs/campaigns.md): sample(set, seed, index) depends only on (seed, index)
// and the set itself, never on which other indices were drawn, in which order or on which
// thread. The key of a sample is  key = mix64(mix64(seed + γ) + (index + 1) γ)  (mod 2⁶⁴;
// mix64 = the SplitMix64 finaliser, γ = 0x9e3779b97f4a7c15, Steele, Lea & Flood 2014; for a
// fixed seed distinct indices give distinct keys); every parameter gets its own xoshiro256** stream
// (Blackman & Vigna 2018) seeded by SplitMix64 from  key ^ fnv1a64(parameter name), so
// adding, removing or reordering other parameters does not change its values. Uniform doubles
// take the top 53 bits of a 64-bit draw, u = (x >> 11) · 2⁻⁵³ ∈ [0, 1); normals come from the
// Box–Muller transform z = √(−2 ln(1 − u₁)) · cos(2π u₂); a truncated normal is redrawn up to
// 1000 times until it falls inside [low, high] and then clamped (validate() requires the
// interval to hold at least 1 % of the probability, so clamping has probability < 5·10⁻⁵).
// No std::*_distribution is used (their output is implementation-defined); the values are
// bit-identical on platforms whose std::log/std::cos/std::sqrt agree (same libm).
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace smc::verify {

/// One uncertain parameter. Build it with uniform(), normal() or fixed().
struct UncertainParameter {
  std::string name;  ///< key in the parameter maps handed to the evaluator; unique in a set
  enum class Distribution { uniform, normal, fixed };
  Distribution distribution = Distribution::fixed;
  /// uniform: the interval [low, high] (finite, low ≤ high).
  /// normal: truncation interval [low, high] (low < high; ±inf = untruncated side).
  double low = -std::numeric_limits<double>::infinity();
  double high = std::numeric_limits<double>::infinity();
  double mean = 0.0;     ///< normal: mean (finite)
  double std_dev = 0.0;  ///< normal: standard deviation (finite, > 0)
  double value = 0.0;    ///< fixed: the value (finite)

  /// Throws std::invalid_argument "UncertainParameter.<field>: …" naming the parameter:
  /// empty name, non-finite or reversed uniform bounds, non-finite mean, std_dev ≤ 0,
  /// low ≥ high or a truncation interval holding < 1 % of the normal's probability,
  /// non-finite fixed value.
  void validate() const;
  /// Midpoint (uniform), mean clamped into [low, high] (normal), value (fixed).
  double nominal() const;

  static UncertainParameter uniform(std::string name, double low, double high);
  static UncertainParameter normal(std::string name, double mean, double std_dev,
                                   double low = -std::numeric_limits<double>::infinity(),
                                   double high = std::numeric_limits<double>::infinity());
  static UncertainParameter fixed(std::string name, double value);
};

const char* to_string(UncertainParameter::Distribution distribution);  ///< "uniform", …

/// A set of uncertain parameters and, optionally, explicit vertices to check one by one.
struct UncertaintySet {
  std::vector<UncertainParameter> parameters;
  /// Explicit vertex list; each map gives values for some parameters (name → value), the
  /// others take their nominal value (see complete()).
  std::vector<std::map<std::string, double>> vertices;

  /// Throws std::invalid_argument: a parameter's validate() message, duplicate names
  /// ("UncertaintySet.parameters: …"), a vertex naming an unknown parameter, a non-finite
  /// vertex value, or one outside the parameter's range ("UncertaintySet.vertices[i]: …";
  /// uniform: [low, high]; normal: its truncation interval; fixed: must equal the value).
  void validate() const;
  /// The nominal point: every parameter at UncertainParameter::nominal().
  std::map<std::string, double> nominal() const;
  /// All 2^k corners of the k uniform parameters (the others at their nominal value), in
  /// binary order: bit j of the corner number picks `high` for the j-th uniform parameter in
  /// declaration order. k = 0 gives the nominal point alone. Throws std::invalid_argument
  /// for k > 16 (65 536 corners) or an invalid set.
  std::vector<std::map<std::string, double>> box_vertices() const;
  /// `partial` with the missing parameters at their nominal value. Throws
  /// std::invalid_argument for a name that is not a parameter of the set.
  std::map<std::string, double> complete(const std::map<std::string, double>& partial) const;
  /// Number of non-fixed parameters: the dimension of the unit cube of unit_sample()/from_unit().
  std::size_t dimension() const;
};

/// The parameter set number `index` of the stream `seed` (see the header comment). Throws
/// std::invalid_argument for an invalid set.
std::map<std::string, double> sample(const UncertaintySet& set, std::uint64_t seed,
                                     std::uint64_t index);

/// A point of [0, 1)^dimension() for (seed, index), one coordinate per non-fixed parameter in
/// declaration order (a stream independent of sample()'s). Throws for an invalid set.
std::vector<double> unit_sample(const UncertaintySet& set, std::uint64_t seed, std::uint64_t index);

/// Maps a point u ∈ [0, 1]^dimension() to parameter values, non-fixed parameters in declaration
/// order: uniform  low + u (high − low);  normal  the inverse CDF of the normal truncated to
/// [max(low, mean − 6σ), min(high, mean + 6σ)] at u (so u = 0 and 1 give finite values);
/// fixed parameters take their value. Throws std::invalid_argument for a wrong size, a
/// coordinate outside [0, 1] or an invalid set.
std::map<std::string, double> from_unit(const UncertaintySet& set, const std::vector<double>& u);

}  // namespace smc::verify
