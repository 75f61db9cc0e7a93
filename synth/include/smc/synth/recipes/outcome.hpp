#pragma once
// What every recipe returns: the verdict, the failures, the gain set and the report.
#include <string>
#include <vector>

#include "smc/synth/emit/gain_set.hpp"
#include "smc/synth/emit/report.hpp"

namespace smc::synth::recipes {

struct RecipeOutcome {
  bool pass = false;
  std::vector<std::string> failures;  ///< one line each
  emit::GainSet gains;                ///< filled even on failure (for the report), emitted only on pass
  emit::Report report;
  std::string summary() const;        ///< "pass|fail: N certificates, M scenarios; first failure: …"
};

/// The recipe a design file names in [design].recipe ("spray_boom", "eha", "friction_drive", "hydraulic_exciter" or
/// "electropneumatic"). Throws
/// std::invalid_argument ("file:line:col: design.recipe: …") when the file cannot be read,
/// has no [design] table or names another recipe.
std::string design_file_recipe(const std::string& path);

}  // namespace smc::synth::recipes
