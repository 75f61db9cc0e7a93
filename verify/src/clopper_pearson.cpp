#include "smc/verify/clopper_pearson.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace smc::verify {
namespace {

void check_shape(double a, double b, const char* who) {
  if (!std::isfinite(a) || !(a > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": a must be finite and > 0, got " + std::to_string(a));
  }
  if (!std::isfinite(b) || !(b > 0.0)) {
    throw std::invalid_argument(std::string(who) + ": b must be finite and > 0, got " + std::to_string(b));
  }
}

/// The continued fraction 1 + d₁/(1 + d₂/(1 + …)) of I_x(a, b) (A&S 26.5.8) by modified Lentz:
///   d_{2m+1} = −(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)),
///   d_{2m}   =  m (b − m) x / ((a + 2m − 1)(a + 2m)).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  constexpr double eps = 1e-16;
  double f = 1.0;
  double c = 1.0;
  double d = 0.0;
  for (int j = 1; j <= 10000; ++j) {
    const double m = static_cast<double>(j / 2);
    const double dj = (j % 2 == 1) ? -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0))
                                   : m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    d = 1.0 + dj * d;
    if (std::abs(d) < tiny) d = tiny;
    c = 1.0 + dj / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = c * d;
    f *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return f;
}

/// Stirling remainder Δ(x) = ln Γ(x) − [(x − ½) ln x − x + ½ ln 2π] for x ≥ 10 by its
/// asymptotic series Σ B₂ₖ / (2k (2k − 1) x^{2k−1}) (A&S 6.1.41), to k = 7 (error < 1e-16).
double stirling_remainder(double x) {
  const double r = 1.0 / (x * x);
  return (1.0 / 12.0 +
          r * (-1.0 / 360.0 +
               r * (1.0 / 1260.0 + r * (-1.0 / 1680.0 + r * (1.0 / 1188.0 + r * (-691.0 / 360360.0 + r / 156.0)))))) /
         x;
}

/// ln B(a, b) = ln Γ(a) + ln Γ(b) − ln Γ(a + b). The plain lgamma sum loses ~|ln Γ(a + b)|·ε
/// when a + b is large (1e-10 relative in B at a + b = 1e5), so for max(a, b) ≥ 10 the large
/// terms are combined analytically with Stirling's formula first (the idea of DiDonato &
/// Morris 1992, ACM TOMS 708, algdiv/betaln):
///   both ≥ 10:  ½ ln 2π − ½ ln b + (a − ½) ln(a/(a + b)) + b ln1p(−a/(a + b)), a ≤ b + Δ(a) + Δ(b) − Δ(a + b)
///   b ≥ 10 > a: ln Γ(a) − (b − ½) ln1p(a/b) − a ln(a + b) + a + Δ(b) − Δ(a + b)
double log_beta(double a, double b) {
  const double small = std::min(a, b);
  const double big = std::max(a, b);
  const double sum = a + b;
  if (small >= 10.0) {
    return 0.5 * std::log(2.0 * 3.14159265358979323846) - 0.5 * std::log(big) +
           (small - 0.5) * std::log(small / sum) + big * std::log1p(-small / sum) + stirling_remainder(small) +
           stirling_remainder(big) - stirling_remainder(sum);
  }
  if (big >= 10.0) {
    return std::lgamma(small) - (big - 0.5) * std::log1p(small / big) - small * std::log(sum) + small +
           stirling_remainder(big) - stirling_remainder(sum);
  }
  return std::lgamma(a) + std::lgamma(b) - std::lgamma(sum);
}

void check_confidence(std::size_t failures, std::size_t n, double confidence, const char* who) {
  if (!(confidence > 0.0 && confidence < 1.0)) {
    throw std::invalid_argument(std::string(who) + ": confidence must lie in (0, 1), got " +
                                std::to_string(confidence));
  }
  if (failures > n) {
    throw std::invalid_argument(std::string(who) + ": failures (" + std::to_string(failures) +
                                ") must not exceed n (" + std::to_string(n) + ")");
  }
}

}  // namespace

double regularized_incomplete_beta(double a, double b, double x) {
  check_shape(a, b, "regularized_incomplete_beta");
  if (!(x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument("regularized_incomplete_beta: x must lie in [0, 1], got " + std::to_string(x));
  }
  if (x == 0.0) return 0.0;
  if (x == 1.0) return 1.0;
  // log of x^a (1 − x)^b / B(a, b)
  const double log_front = a * std::log(x) + b * std::log1p(-x) - log_beta(a, b);
  if (x < (a + 1.0) / (a + b + 2.0)) {
    return std::exp(log_front) / (a * beta_continued_fraction(a, b, x));
  }
  return 1.0 - std::exp(log_front) / (b * beta_continued_fraction(b, a, 1.0 - x));
}

double inverse_regularized_incomplete_beta(double a, double b, double p) {
  check_shape(a, b, "inverse_regularized_incomplete_beta");
  if (!(p >= 0.0 && p <= 1.0)) {
    throw std::invalid_argument("inverse_regularized_incomplete_beta: p must lie in [0, 1], got " +
                                std::to_string(p));
  }
  if (p == 0.0) return 0.0;
  if (p == 1.0) return 1.0;
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (hi - lo <= 1e-15 * mid || hi - lo <= 1e-300 || mid <= lo || mid >= hi) break;
    if (regularized_incomplete_beta(a, b, mid) < p) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

double clopper_pearson_upper(std::size_t failures, std::size_t n, double confidence) {
  check_confidence(failures, n, confidence, "clopper_pearson_upper");
  if (failures == n) return 1.0;  // includes n = 0
  const double half_alpha = 0.5 * (1.0 - confidence);
  if (failures == 0) return -std::expm1(std::log(half_alpha) / static_cast<double>(n));
  return inverse_regularized_incomplete_beta(static_cast<double>(failures) + 1.0,
                                             static_cast<double>(n - failures), 1.0 - half_alpha);
}

double clopper_pearson_lower(std::size_t failures, std::size_t n, double confidence) {
  check_confidence(failures, n, confidence, "clopper_pearson_lower");
  if (failures == 0) return 0.0;  // includes n = 0
  const double half_alpha = 0.5 * (1.0 - confidence);
  if (failures == n) return std::exp(std::log(half_alpha) / static_cast<double>(n));
  return inverse_regularized_incomplete_beta(static_cast<double>(failures),
                                             static_cast<double>(n - failures) + 1.0, half_alpha);
}

}  // namespace smc::verify
