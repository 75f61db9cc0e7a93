#pragma once
// Pieces of the friction-drive recipe shared by its translation units.
#include <string>
#include <vector>

#include "smc/runtime/friction_drive_control.hpp"
#include "smc/synth/emit/report.hpp"
#include "smc/synth/recipes/friction_drive.hpp"

namespace smc::synth::recipes::detail {

/// The gain set of a design with the given gains (or the design's choice) as runtime gains.
runtime::FrictionDriveGains friction_drive_runtime_gains(const FrictionDriveDesignSpec& spec, double kp, double ki);

/// Scenarios, the law comparison and the regime study (step 4); fills the report and
/// appends failures.
void verify_friction_drive_scenarios(const FrictionDriveDesignSpec& spec, const runtime::FrictionDriveGains& gains,
                                     emit::Report& report, std::vector<std::string>& failures);

/// The campaign sample evaluator of a scenario with runtime gains.
verify::SampleEvaluator friction_drive_evaluator(const FrictionDriveDesignSpec& spec,
                                                 const runtime::FrictionDriveGains& gains, const std::string& scenario);

}  // namespace smc::synth::recipes::detail
