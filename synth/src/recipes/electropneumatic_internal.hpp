#pragma once
// Pieces of the electropneumatic recipe shared by its translation units.
#include <string>
#include <vector>

#include "smc/runtime/electropneumatic_smc.hpp"
#include "smc/synth/emit/report.hpp"
#include "smc/synth/recipes/electropneumatic.hpp"

namespace smc::synth::recipes::detail {

/// The disturbance bounds D1 [m/s³], D2 [Pa/s] of the two channels (step 4), used by the
/// Lyapunov check of the verification too.
struct PneumaticDisturbance {
  double d1 = 0.0, d2 = 0.0;
};

/// Scenarios with the designed law and the other one, the projection bounds, det G along the
/// trajectories and the Lyapunov function (24) (step 6); fills the report and appends
/// failures. `studies` = false skips the comparisons (a design already refused).
void verify_pneumatic_scenarios(const PneumaticDesignSpec& spec, const runtime::ElectropneumaticSmcGains& gains,
                                const PneumaticDisturbance& bounds, emit::Report& report,
                                std::vector<std::string>& failures, bool studies);

/// The campaign sample evaluator of a scenario with runtime gains.
verify::SampleEvaluator electropneumatic_evaluator(const PneumaticDesignSpec& spec,
                                                   const runtime::ElectropneumaticSmcGains& gains,
                                                   const PneumaticDisturbance& bounds, const std::string& scenario);

}  // namespace smc::synth::recipes::detail
