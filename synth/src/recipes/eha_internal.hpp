#pragma once
// Pieces of the EHA recipe shared by its translation units.
#include <map>
#include <string>
#include <vector>

#include "smc/models/eha/parameters.hpp"
#include "smc/runtime/discrete_smc.hpp"
#include "smc/synth/emit/report.hpp"
#include "smc/synth/recipes/eha.hpp"

namespace smc::synth::recipes::detail {

/// `base` with `overrides` applied and validated (through the plant adapter, so that both
/// read the keys the same way; initial_position is ignored here).
models::EhaParameters with_overrides(const models::EhaParameters& base, const std::map<std::string, double>& overrides);
/// Coordinates of the box (EhaUncertaintySet order) with a non-zero half-width.
std::vector<std::size_t> boxed_dimensions(const EhaUncertaintyBox& box);
/// Every vertex of the box around p over its non-zero dimensions (2^k of them; 1 when
/// nothing is boxed), by EhaUncertaintySet::parameters_at.
std::vector<models::EhaParameters> box_vertices(const models::EhaParameters& p, const EhaUncertaintyBox& box);
/// The controller's g for the design (exact chain-of-integrators value or Ts b̂3).
double surface_input_gain(const EhaDesignSpec& spec, const models::EhaParameters& p, double c1, double c2);

/// Δb = (exact one-sample gain of S on a vertex) / g, over the box.
struct InputGainRange {
  double min = 1.0, max = 1.0;
  double nominal_ratio = 1.0;  ///< at the nominal parameters (the discretisation alone)
  double covering_beta = 1.0;  ///< max(1, max, 1/min)
};
InputGainRange input_gain_range(const EhaDesignSpec& spec, double c1, double c2);

/// Every scenario on its plant with the SMC and the SPC baseline, the box's vertices and
/// random samples; fills the report's scenarios, comparisons and plots; appends failures.
void verify_eha_scenarios(const EhaDesignSpec& spec, const runtime::DiscreteSmcGains& gains, emit::Report& report,
                          std::vector<std::string>& failures);

/// The campaign sample evaluator of a scenario with runtime gains (eha_verification.cpp).
verify::SampleEvaluator eha_evaluator(const EhaDesignSpec& spec, const runtime::DiscreteSmcGains& gains,
                                      const std::string& scenario);

}  // namespace smc::synth::recipes::detail
