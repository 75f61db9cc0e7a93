#pragma once
// Constant-memory statistics of a stream of values, for Monte Carlo campaigns: running
// moments (Welford) and single quantiles by the P² algorithm. Both are deterministic
// functions of the sequence of values fed (same order ⇒ bit-identical results).
#include <array>
#include <cstddef>

namespace smc::verify {

/// Count, mean, standard deviation, min and max of finite values by Welford's update
/// (Welford 1962, Technometrics 4(3):419–420):
///   n ← n + 1,  δ = x − m,  m ← m + δ/n,  M₂ ← M₂ + δ (x − m),  s² = M₂/(n − 1).
/// mean, min, max are NaN with no value; std_dev (the sample standard deviation, n − 1) is
/// NaN with fewer than two.
class RunningMoments {
 public:
  void add(double x);  ///< x must be finite (not checked in the hot path)
  std::size_t count() const { return count_; }
  double mean() const;
  double variance() const;
  double std_dev() const;
  double min() const;
  double max() const;

 private:
  std::size_t count_ = 0;
  double mean_ = 0.0;
  double m2_ = 0.0;
  double min_ = 0.0;
  double max_ = 0.0;
};

/// The p-quantile of a stream in O(1) memory by the P² algorithm (Jain & Chlamtac 1985,
/// "The P² algorithm for dynamic calculation of quantiles and histograms without storing
/// observations", Comm. ACM 28(10):1076–1085): five markers at the minimum, p/2, p,
/// (1 + p)/2 and the maximum whose heights are moved by the piecewise-parabolic (P²)
/// formula, or linearly when the parabola would break the ordering. The estimate is the
/// middle marker's height. While count() ≤ 5 the value is exact: the type-7 (linear
/// interpolation, numpy's default) quantile of the values seen, sorted[h] interpolated at
/// h = (count − 1) p. NaN with no value. Values must be finite (not checked).
class P2Quantile {
 public:
  /// Throws std::invalid_argument "P2Quantile.p: …" unless 0 < p < 1.
  explicit P2Quantile(double p);
  void add(double x);
  double value() const;
  double probability() const { return p_; }
  std::size_t count() const { return count_; }

 private:
  double p_;
  std::size_t count_ = 0;
  std::array<double, 5> height_{};   ///< q_i (the first five values while count ≤ 5)
  std::array<double, 5> position_{}; ///< n_i (1-based marker positions)
  std::array<double, 5> desired_{};  ///< n'_i
  std::array<double, 5> increment_{};///< dn'_i
};

}  // namespace smc::verify
