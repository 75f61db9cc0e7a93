#include "smc/verify/streaming_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace smc::verify {

namespace {

/// Insertion sort of the first n ≤ 5 values (std::sort on a partial range of the array trips
/// GCC 12's -Warray-bounds false positive in the sanitizer build).
void sort_first(std::array<double, 5>& a, std::size_t n) {
  for (std::size_t i = 1; i < n; ++i) {
    const double v = a[i];
    std::size_t k = i;
    for (; k > 0 && a[k - 1] > v; --k) a[k] = a[k - 1];
    a[k] = v;
  }
}

}  // namespace
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

void RunningMoments::add(double x) {
  if (count_ == 0) {
    min_ = max_ = x;
  } else {
    min_ = std::min(min_, x);
    max_ = std::max(max_, x);
  }
  ++count_;
  const double delta = x - mean_;
  mean_ += delta / static_cast<double>(count_);
  m2_ += delta * (x - mean_);
}

double RunningMoments::mean() const { return count_ == 0 ? kNaN : mean_; }
double RunningMoments::variance() const {
  return count_ < 2 ? kNaN : std::max(0.0, m2_) / static_cast<double>(count_ - 1);
}
double RunningMoments::std_dev() const { return std::sqrt(variance()); }
double RunningMoments::min() const { return count_ == 0 ? kNaN : min_; }
double RunningMoments::max() const { return count_ == 0 ? kNaN : max_; }

P2Quantile::P2Quantile(double p) : p_(p) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("P2Quantile.p: must lie in (0, 1), got " + std::to_string(p));
  }
  desired_ = {1.0, 1.0 + 2.0 * p, 1.0 + 4.0 * p, 3.0 + 2.0 * p, 5.0};
  increment_ = {0.0, 0.5 * p, p, 0.5 * (1.0 + p), 1.0};
  position_ = {1.0, 2.0, 3.0, 4.0, 5.0};
}

void P2Quantile::add(double x) {
  if (count_ < 5) {
    height_[count_] = x;
    ++count_;
    if (count_ == 5) sort_first(height_, 5);
    return;
  }
  ++count_;
  auto& q = height_;
  auto& n = position_;
  // The cell k with q_k ≤ x < q_{k+1}; the extreme markers follow new extremes.
  std::size_t k = 0;
  if (x < q[0]) {
    q[0] = x;
    k = 0;
  } else if (x >= q[4]) {
    q[4] = std::max(q[4], x);
    k = 3;
  } else {
    k = 0;
    while (k < 3 && x >= q[k + 1]) ++k;
  }
  for (std::size_t i = k + 1; i < 5; ++i) n[i] += 1.0;
  for (std::size_t i = 0; i < 5; ++i) desired_[i] += increment_[i];
  for (std::size_t i = 1; i <= 3; ++i) {
    const double d = desired_[i] - n[i];
    if ((d >= 1.0 && n[i + 1] - n[i] > 1.0) || (d <= -1.0 && n[i - 1] - n[i] < -1.0)) {
      const double s = d > 0.0 ? 1.0 : -1.0;
      // Piecewise-parabolic prediction (Jain & Chlamtac, eq. for q_i').
      const double parabolic =
          q[i] + s / (n[i + 1] - n[i - 1]) *
                     ((n[i] - n[i - 1] + s) * (q[i + 1] - q[i]) / (n[i + 1] - n[i]) +
                      (n[i + 1] - n[i] - s) * (q[i] - q[i - 1]) / (n[i] - n[i - 1]));
      if (q[i - 1] < parabolic && parabolic < q[i + 1]) {
        q[i] = parabolic;
      } else {
        const std::size_t j = s > 0.0 ? i + 1 : i - 1;
        q[i] = q[i] + s * (q[j] - q[i]) / (n[j] - n[i]);
      }
      n[i] += s;
    }
  }
}

double P2Quantile::value() const {
  if (count_ == 0) return kNaN;
  if (count_ > 5) return height_[2];
  std::array<double, 5> sorted = height_;
  sort_first(sorted, count_);
  const double h = static_cast<double>(count_ - 1) * p_;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, count_ - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

}  // namespace smc::verify
