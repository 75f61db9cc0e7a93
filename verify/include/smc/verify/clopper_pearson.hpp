#pragma once
// Exact (Clopper–Pearson) binomial confidence limits for a failure probability, and the
// regularized incomplete beta function they need.
//
// With k failures in n independent trials and α = 1 − confidence, the two-sided interval
// (Clopper & Pearson 1934, Biometrika 26(4):404–413) is
//   lower = B⁻¹(α/2; k, n − k + 1)          (= 0 for k = 0)
//   upper = B⁻¹(1 − α/2; k + 1, n − k)      (= 1 for k = n)
// where B⁻¹(p; a, b) is the p-quantile of the Beta(a, b) distribution, i.e. the x with
// I_x(a, b) = p. Closed forms used at the edges: upper(0, n) = 1 − (α/2)^{1/n},
// lower(n, n) = (α/2)^{1/n}. The same convention as scipy.stats.binomtest(...).proportion_ci
// (method "exact") and R's binom.test. n = 0 gives the uninformative [0, 1].
#include <cstddef>

namespace smc::verify {

/// I_x(a, b) = B(x; a, b) / B(a, b) for a, b > 0, x ∈ [0, 1], evaluated by the continued
/// fraction of the incomplete beta function (Abramowitz & Stegun 26.5.8) with the modified
/// Lentz algorithm (Lentz 1976; Thompson & Barnett 1986), on the side x < (a + 1)/(a + b + 2)
/// where it converges fast (else through I_x(a, b) = 1 − I_{1−x}(b, a)); the prefactor
/// x^a (1 − x)^b / (a B(a, b)) in logarithms, ln B(a, b) by std::lgamma for small shapes and
/// by Stirling's series with the large terms combined analytically when max(a, b) ≥ 10
/// (DiDonato & Morris 1992, ACM TOMS 708), so that the accuracy does not degrade with a + b.
/// Relative accuracy ~1e-14 for moderate shapes (checked against SciPy up to a + b = 1e5).
/// Throws std::invalid_argument for a ≤ 0, b ≤ 0 (or non-finite) or x outside [0, 1].
double regularized_incomplete_beta(double a, double b, double x);

/// The x ∈ [0, 1] with I_x(a, b) = p (the Beta(a, b) p-quantile), by bisection on the
/// monotone I_x until the bracket is below 1e-15 relative to x (well inside the 1e-12 the
/// limits are tested to; 1e-300 absolute), at most 200 steps. Throws std::invalid_argument for invalid a, b or p outside [0, 1].
double inverse_regularized_incomplete_beta(double a, double b, double p);

/// Upper Clopper–Pearson limit of the failure probability (formula above). Throws
/// std::invalid_argument for failures > n or confidence outside (0, 1).
double clopper_pearson_upper(std::size_t failures, std::size_t n, double confidence);

/// Lower Clopper–Pearson limit of the failure probability (formula above). Throws
/// std::invalid_argument for failures > n or confidence outside (0, 1).
double clopper_pearson_lower(std::size_t failures, std::size_t n, double confidence);

}  // namespace smc::verify
