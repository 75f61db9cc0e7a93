#pragma once
// Pieces of the spray-boom recipe shared by its translation units.
#include <string>
#include <vector>

#include "smc/models/spray_boom/parameters.hpp"
#include "smc/runtime/delay_smc.hpp"
#include "smc/synth/delay/lagged_observer.hpp"
#include "smc/synth/recipes/spray_boom.hpp"

namespace smc::synth::recipes::detail {

/// The plant parameters of the design (parameter set + [plant.overrides]), via the
/// simulation adapter so that both read the overrides the same way.
models::SprayBoomParameters plant_parameters(const SprayBoomDesignSpec& spec);
/// The same with `overrides` applied on top of [plant.overrides] (a scenario's plant).
models::SprayBoomParameters plant_parameters(const SprayBoomDesignSpec& spec,
                                             const std::map<std::string, double>& overrides);

/// The measurement lag from the delayed angle x1(t−h) [°] to the angle read through the
/// pressure [°], linearised from the evaluation model at rest at `angle_deg` (pump ripple
/// off; central differences), normalised to unit DC gain (the static map's inverse).
delay::MeasurementLag measurement_lag(const models::SprayBoomParameters& p, double angle_deg);

/// The runtime gains of a delay_smc gain set (throws std::invalid_argument naming a
/// missing gain).
runtime::DelaySmcGains delay_smc_gains(const emit::GainSet& gains);

/// Closed-loop verification of a gain set: every scenario on the evaluation model (and the
/// PID baseline if the design has one), the E boundary of the evaluation model; fills the
/// report's scenarios, comparisons and plots; appends failures.
void verify_scenarios(const SprayBoomDesignSpec& spec, const runtime::DelaySmcGains& gains, emit::Report& report,
                      std::vector<std::string>& failures);

/// The campaign sample evaluator of a scenario with runtime gains (spray_boom_verification.cpp).
verify::SampleEvaluator spray_boom_evaluator(const SprayBoomDesignSpec& spec, const runtime::DelaySmcGains& gains,
                                             const std::string& scenario);

}  // namespace smc::synth::recipes::detail
