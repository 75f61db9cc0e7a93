#include "smc/synth/identification/flow_model_fit.hpp"

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "smc/models/electropneumatic/iso6358_valve.hpp"

namespace smc::synth {

namespace {

[[noreturn]] void fail_option(const char* field, const char* why, double value) {
  std::ostringstream os;
  os << "FlowFitOptions." << field << ": " << why << " (got " << value << ")";
  throw std::invalid_argument(os.str());
}

std::string percent(double fraction) {
  std::ostringstream os;
  os.precision(3);
  os << 100.0 * fraction << " %";
  return os.str();
}

/// Pressure k of n uniformly spaced in [lo, hi], endpoints exact.
double grid_pressure(double lo, double hi, std::size_t k, std::size_t n) {
  if (k + 1 == n) return hi;
  return lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(n - 1);
}

/// Openings 0, ±1/n, …, ±1.
std::vector<double> grid_openings(std::size_t n) {
  std::vector<double> u{0.0};
  for (std::size_t j = 1; j <= n; ++j) {
    const double a = static_cast<double>(j) / static_cast<double>(n);
    u.push_back(a);
    u.push_back(-a);
  }
  return u;
}

}  // namespace

void FlowFitOptions::validate() const {
  if (!std::isfinite(pressure_min) || !(pressure_min > 0.0)) {
    fail_option("pressure_min", "must be finite and positive [Pa abs]", pressure_min);
  }
  if (!std::isfinite(pressure_max) || !(pressure_max > pressure_min)) {
    fail_option("pressure_max", "must be finite and above pressure_min [Pa abs]", pressure_max);
  }
  if (!std::isfinite(operating_min) || operating_min < pressure_min || operating_min >= pressure_max) {
    fail_option("operating_min", "must lie in [pressure_min, pressure_max) [Pa abs]", operating_min);
  }
  if (!std::isfinite(operating_max) || !(operating_max > operating_min) || operating_max > pressure_max) {
    fail_option("operating_max", "must lie in (operating_min, pressure_max] [Pa abs]", operating_max);
  }
  if (degree < 0 || degree > 5) fail_option("degree", "must lie in 0 … 5", degree);
  if (pressure_samples < static_cast<std::size_t>(degree) + 1 || pressure_samples < 2) {
    fail_option("pressure_samples", "must be ≥ max(2, degree + 1)", static_cast<double>(pressure_samples));
  }
  if (opening_samples < 1) fail_option("opening_samples", "must be ≥ 1", static_cast<double>(opening_samples));
}

const char* to_string(FlowFitStatus status) noexcept {
  switch (status) {
    case FlowFitStatus::not_solved: return "not_solved";
    case FlowFitStatus::success: return "success";
    case FlowFitStatus::inaccurate: return "inaccurate";
    case FlowFitStatus::psi_not_positive: return "psi_not_positive";
    case FlowFitStatus::numerical_failure: return "numerical_failure";
  }
  return "unknown";
}

bool FlowFitResult::is_usable() const noexcept { return status == FlowFitStatus::success; }

std::string FlowFitResult::summary() const {
  std::ostringstream os;
  os.precision(4);
  os << "flow fit " << to_string(status) << ": max error " << percent(max_relative_error) << " (fit range), "
     << percent(max_relative_error_operating) << " (operating band), rms " << percent(rms_relative_error)
     << " of full scale " << full_scale_flow << " kg/s, min psi " << min_psi_operating << " kg/s, " << samples
     << " samples, cond " << condition_number;
  if (!message.empty()) os << " (" << message << ")";
  return os.str();
}

AffineFlowLeastSquares fit_affine_flow_samples(const std::vector<FlowSample>& samples, double center,
                                               double half_range, int degree) {
  if (degree < 0 || degree > 5) {
    throw std::invalid_argument("fit_affine_flow_samples.degree: must lie in 0 … 5 (got " + std::to_string(degree) + ")");
  }
  if (!std::isfinite(center) || !std::isfinite(half_range) || !(half_range > 0.0)) {
    throw std::invalid_argument("fit_affine_flow_samples.pressure_half_range: must be finite and positive, with a finite center");
  }
  for (const FlowSample& s : samples) {
    if (!std::isfinite(s.opening) || !std::isfinite(s.pressure) || !std::isfinite(s.mass_flow)) {
      throw std::invalid_argument("fit_affine_flow_samples.samples: every opening, pressure and mass_flow must be finite");
    }
  }
  AffineFlowLeastSquares out;
  out.model.pressure_center = center;
  out.model.pressure_half_range = half_range;
  out.condition_number = std::numeric_limits<double>::infinity();
  const Eigen::Index terms = degree + 1;
  const Eigen::Index cols = 3 * terms;
  const auto rows = static_cast<Eigen::Index>(samples.size());
  if (rows < cols) return out;  // under-determined: not full rank

  // Columns: [φ: ξ^j | ψ_fill: ξ^j u (u > 0) | ψ_exhaust: ξ^j u (u < 0)], j = 0 … degree.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, cols);
  Eigen::VectorXd q(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    const FlowSample& s = samples[static_cast<std::size_t>(i)];
    const double xi = (s.pressure - center) / half_range;
    double power = 1.0;
    for (Eigen::Index j = 0; j < terms; ++j, power *= xi) {
      a(i, j) = power;
      if (s.opening > 0.0) a(i, terms + j) = power * s.opening;
      if (s.opening < 0.0) a(i, 2 * terms + j) = power * s.opening;
    }
    q(i) = s.mass_flow;
  }
  const Eigen::BDCSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& sv = svd.singularValues();
  const double smax = sv(0), smin = sv(cols - 1);
  const double threshold = static_cast<double>(std::max(rows, cols)) * std::numeric_limits<double>::epsilon() * smax;
  if (!(smax > 0.0) || !(smin > threshold)) return out;
  const Eigen::VectorXd c = svd.solve(q);
  if (!c.allFinite()) return out;
  out.condition_number = smax / smin;
  out.full_rank = true;
  for (Eigen::Index j = 0; j < terms; ++j) {
    const auto k = static_cast<std::size_t>(j);
    out.model.phi[k] = c(j);
    out.model.psi_fill[k] = c(terms + j);
    out.model.psi_exhaust[k] = c(2 * terms + j);
  }
  return out;
}

FlowFitResult fit_flow_model(const models::ElectropneumaticParameters& plant, const FlowFitOptions& options,
                             double tolerance) {
  plant.validate();
  options.validate();
  if (!std::isfinite(tolerance) || !(tolerance > 0.0)) {
    throw std::invalid_argument("fit_flow_model.tolerance: must be finite and positive (got " +
                                std::to_string(tolerance) + ")");
  }
  FlowFitResult r;
  r.full_scale_flow = std::abs(models::servo_distributor_mass_flow(plant, 1.0, plant.exhaust_pressure));
  const std::vector<double> openings = grid_openings(options.opening_samples);

  std::vector<FlowSample> samples;
  samples.reserve(options.pressure_samples * openings.size());
  for (std::size_t k = 0; k < options.pressure_samples; ++k) {
    const double p = grid_pressure(options.pressure_min, options.pressure_max, k, options.pressure_samples);
    for (const double u : openings) samples.push_back({u, p, models::servo_distributor_mass_flow(plant, u, p)});
  }
  r.samples = samples.size();
  const double center = 0.5 * (options.pressure_min + options.pressure_max);
  const double half = 0.5 * (options.pressure_max - options.pressure_min);
  const AffineFlowLeastSquares ls = fit_affine_flow_samples(samples, center, half, options.degree);
  r.model = ls.model;
  r.condition_number = ls.condition_number;
  if (!ls.full_rank || !(r.full_scale_flow > 0.0)) {
    r.status = FlowFitStatus::numerical_failure;
    r.message = !ls.full_rank ? "least-squares matrix is rank-deficient" : "zero full-scale flow";
    return r;
  }

  // Errors over the fit grid.
  double sum2 = 0.0;
  for (const FlowSample& s : samples) {
    const double e = std::abs(r.model.mass_flow(s.opening, s.pressure) - s.mass_flow) / r.full_scale_flow;
    r.max_relative_error = std::max(r.max_relative_error, e);
    sum2 += e * e;
  }
  r.rms_relative_error = std::sqrt(sum2 / static_cast<double>(samples.size()));

  // Operating band: the grid pressures inside it plus its two ends.
  std::vector<double> band{options.operating_min, options.operating_max};
  for (std::size_t k = 0; k < options.pressure_samples; ++k) {
    const double p = grid_pressure(options.pressure_min, options.pressure_max, k, options.pressure_samples);
    if (p >= options.operating_min && p <= options.operating_max) band.push_back(p);
  }
  for (const double p : band) {
    for (const double u : openings) {
      const double e = std::abs(r.model.mass_flow(u, p) - models::servo_distributor_mass_flow(plant, u, p));
      r.max_relative_error_operating = std::max(r.max_relative_error_operating, e / r.full_scale_flow);
    }
  }
  // ψ over a dense grid of the band (1001 points, ends included).
  constexpr std::size_t kPsiPoints = 1001;
  r.min_psi_operating = std::numeric_limits<double>::infinity();
  double at = options.operating_min;
  for (std::size_t k = 0; k < kPsiPoints; ++k) {
    const double p = grid_pressure(options.operating_min, options.operating_max, k, kPsiPoints);
    const double psi = std::min(r.model.psi_at(p, 1.0), r.model.psi_at(p, -1.0));
    if (psi < r.min_psi_operating) {
      r.min_psi_operating = psi;
      at = p;
    }
  }

  if (!std::isfinite(r.max_relative_error) || !std::isfinite(r.min_psi_operating)) {
    r.status = FlowFitStatus::numerical_failure;
    r.message = "non-finite fitted flow";
  } else if (!(r.min_psi_operating > 0.0)) {
    r.status = FlowFitStatus::psi_not_positive;
    std::ostringstream os;
    os << "fitted psi = " << r.min_psi_operating << " kg/s at p = " << at << " Pa: a G entry would flip sign";
    r.message = os.str();
  } else if (r.max_relative_error_operating > tolerance) {
    r.status = FlowFitStatus::inaccurate;
    r.message = "operating-band error " + percent(r.max_relative_error_operating) + " above the tolerance " +
                percent(tolerance);
  } else {
    r.status = FlowFitStatus::success;
  }
  return r;
}

}  // namespace smc::synth
