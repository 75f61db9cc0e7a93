// libFuzzer target: the design-file parser, end to end. The input is written as a design
// file and read the way `synth design` reads it: the [design].recipe dispatch, then that
// recipe's reader (TOML parse, unknown keys, types, ranges, physical checks, [campaign] and
// [tuning] tables). Accepted files and std::invalid_argument are both fine outcomes.
#include <stdexcept>

#include "fuzz_common.hpp"
#include "smc/synth/recipes/eha.hpp"
#include "smc/synth/recipes/electropneumatic.hpp"
#include "smc/synth/recipes/friction_drive.hpp"
#include "smc/synth/recipes/hydraulic_exciter.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/recipes/spray_boom.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace r = smc::synth::recipes;
  const std::string& path = smc::fuzz::scratch_path(".toml");
  smc::fuzz::write_file(path, smc::fuzz::as_text(data, size));
  try {
    const std::string recipe = r::design_file_recipe(path);
    if (recipe == "spray_boom") {
      (void)r::read_spray_boom_design(path);
    } else if (recipe == "eha") {
      (void)r::read_eha_design(path);
    } else if (recipe == "friction_drive") {
      (void)r::read_friction_drive_design(path);
    } else if (recipe == "hydraulic_exciter") {
      (void)r::read_hydraulic_exciter_design(path);
    } else if (recipe == "electropneumatic") {
      (void)r::read_electropneumatic_design(path);
    }
  } catch (const std::invalid_argument&) {
    // a rejected file: the expected outcome for most inputs
  }
  return 0;
}
