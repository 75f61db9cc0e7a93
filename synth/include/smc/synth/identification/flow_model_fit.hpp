#pragma once
// Identification of the control model's servo-distributor flow map (paper (41)) from the static
// characteristic of the evaluation valve:
//
//   q_m(u, p) ≈ φ(p) + ψ(p, sign u) u,   φ, ψ_fill, ψ_exhaust polynomials of degree ≤ 5 in
//   ξ = (p − center)/half_range   (models::FlowPolynomialModel)
//
// The paper fits the polynomials to static measurements of its servo-distributors (≤ 10 %
// error). Here the "measurement" is models::servo_distributor_mass_flow sampled on a grid of
// pressures × openings; the 3 (degree + 1) coefficients solve one linear least-squares problem
// min Σ (φ(ξ_k) + ψ_±(ξ_k) u_k − q_k)² (φ from every sample including u = 0, ψ_fill from the
// u > 0 samples, ψ_exhaust from the u < 0 ones) on the Vandermonde matrix in ξ ∈ [−1, 1]
// (already scaled), solved by a bidiagonal-divide-and-conquer SVD (Eigen::BDCSVD), which also
// gives its condition number.
// Errors are stated relative to the full-scale flow |q(u = 1, p = P_exh)| (the spec's
// convention). With an ISO 6358 valve ψ_fill → 0 at P_S and ψ_exhaust → 0 at P_exh with
// infinite slope, so the fit is worst at the ends of the fit range; the operating band is where
// the controller runs, and where ψ > 0 is required (G of (48)-(51) must not flip sign).
// Source: paper (41), ../shared/spec/seed-004-electropneumatic.md, docs/models/electropneumatic.md.
#include <cstddef>
#include <string>
#include <vector>

#include "smc/models/electropneumatic/flow_polynomial.hpp"
#include "smc/models/electropneumatic/parameters.hpp"

namespace smc::synth {

struct FlowFitOptions {
  /// Fit range [Pa abs]: pressures sampled uniformly in [pressure_min, pressure_max]; also the
  /// normalisation of ξ (center = mid-range, half_range = half the width). Wider: more of the
  /// infinite-slope ends, larger worst-case error.
  double pressure_min = 1e5;
  double pressure_max = 7e5;
  /// Operating band [Pa abs] ⊂ fit range, where the error is reported separately and ψ > 0 is
  /// checked (the chamber pressures the controller actually visits).
  double operating_min = 2e5;
  double operating_max = 5.5e5;
  /// Number of pressures in the fit range (≥ degree + 1; endpoints included).
  std::size_t pressure_samples = 121;
  /// Openings per side, u = ±j/opening_samples, j = 1..opening_samples (plus u = 0), ≥ 1.
  std::size_t opening_samples = 21;
  /// Polynomial degree 0 … 5 (the paper's 5; coefficients above it stay 0).
  int degree = 5;

  /// Throws std::invalid_argument "FlowFitOptions.<field>: …".
  void validate() const;
};

enum class FlowFitStatus {
  not_solved = 0,
  success,            ///< operating-band error ≤ tolerance and ψ > 0 over the operating band
  inaccurate,         ///< max relative error over the operating band above the tolerance
  psi_not_positive,   ///< fitted ψ ≤ 0 somewhere in the operating band: a G entry would flip sign
  numerical_failure,  ///< rank-deficient or non-finite least-squares problem
};
const char* to_string(FlowFitStatus status) noexcept;

struct FlowFitResult {
  FlowFitStatus status = FlowFitStatus::not_solved;
  models::FlowPolynomialModel model;
  double full_scale_flow = 0.0;               ///< |q(u = 1, p = P_exh)| [kg/s], the error normaliser
  double max_relative_error = 0.0;            ///< max |q_fit − q| / full scale over the fit range
  double max_relative_error_operating = 0.0;  ///< the same over the operating band
  double rms_relative_error = 0.0;            ///< RMS over every sample / full scale
  double min_psi_operating = 0.0;             ///< min of ψ_fill, ψ_exhaust over the operating band [kg/s]
  std::size_t samples = 0;                    ///< least-squares rows
  double condition_number = 0.0;              ///< σ_max/σ_min of the least-squares matrix
  std::string message;

  /// status == success.
  bool is_usable() const noexcept;
  /// One line: status, errors in %, min ψ, samples, condition number.
  std::string summary() const;
};

/// One static measurement of the characteristic: opening u, chamber pressure p, flow q.
struct FlowSample {
  double opening = 0.0;    ///< u ∈ [−1, 1]
  double pressure = 0.0;   ///< p [Pa abs]
  double mass_flow = 0.0;  ///< q [kg/s] into the chamber
};

/// The least-squares core of fit_flow_model, exposed for testing.
struct AffineFlowLeastSquares {
  models::FlowPolynomialModel model;  ///< the fitted coefficients (pressure_center, half_range as given)
  double condition_number = 0.0;      ///< of the (rows × 3(degree+1)) matrix; +inf if rank-deficient
  bool full_rank = false;             ///< every column identifiable and the solution finite
};

/// Fits φ, ψ_fill, ψ_exhaust of degree `degree` to `samples` (see the file comment) with
/// ξ = (p − pressure_center)/pressure_half_range. Throws std::invalid_argument naming the
/// argument if degree ∉ [0, 5], pressure_half_range ≤ 0 or a sample is not finite;
/// rank deficiency (e.g. no u > 0 samples) is reported through full_rank = false.
AffineFlowLeastSquares fit_affine_flow_samples(const std::vector<FlowSample>& samples, double pressure_center,
                                               double pressure_half_range, int degree);

/// Samples models::servo_distributor_mass_flow(plant, u, p) on the options' grid, fits the
/// flow polynomials and grades the fit: success iff max_relative_error_operating ≤ tolerance
/// and min_psi_operating > 0. Throws std::invalid_argument for invalid plant (plant.validate()),
/// options (options.validate()) or a tolerance that is not finite and positive.
FlowFitResult fit_flow_model(const models::ElectropneumaticParameters& plant, const FlowFitOptions& options = {},
                             double tolerance = 0.1);

}  // namespace smc::synth
