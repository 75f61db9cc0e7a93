// RecipeOutcome (recipes/outcome.hpp).
#include "smc/synth/recipes/outcome.hpp"

#include <sstream>

#include "../design/toml_reader.hpp"

namespace smc::synth::recipes {

std::string RecipeOutcome::summary() const {
  std::ostringstream os;
  os << (pass ? "pass" : "fail") << ": " << report.certificates.size() << " certificates, " << report.scenarios.size()
     << " scenarios";
  if (!failures.empty()) os << "; first failure: " << failures.front();
  return os.str();
}

std::string design_file_recipe(const std::string& path) {
  const design::TomlDocument doc = design::read_toml(path);
  return doc.root().require_table("design").choice("recipe", {"spray_boom", "eha", "friction_drive", "hydraulic_exciter", "electropneumatic"});
}

}  // namespace smc::synth::recipes
