#pragma once
// Pieces of the hydraulic-exciter recipe shared by its translation units.
#include <string>
#include <vector>

#include "smc/runtime/ismc_backstepping.hpp"
#include "smc/synth/emit/report.hpp"
#include "smc/synth/recipes/hydraulic_exciter.hpp"

namespace smc::synth::recipes::detail {

/// One vertex of the uncertainty box as plant overrides (every boxed parameter at ±).
std::vector<std::map<std::string, double>> exciter_box_vertices(const ExciterDesignSpec& spec);

/// Scenarios, the conventional-SMC and differentiator comparisons, the valve-lag study and
/// the box's vertices (step 7); fills the report and appends failures. `studies` = false
/// skips the comparisons (a design already refused by a certificate).
void verify_exciter_scenarios(const ExciterDesignSpec& spec, const runtime::IsmcBacksteppingGains& gains,
                              emit::Report& report, std::vector<std::string>& failures, bool studies);

/// The campaign sample evaluator of a scenario with runtime gains.
verify::SampleEvaluator exciter_evaluator(const ExciterDesignSpec& spec, const runtime::IsmcBacksteppingGains& gains,
                                          const std::string& scenario);

}  // namespace smc::synth::recipes::detail
