// Names, parsing and the environment hook of the Riccati fault injection (the faults
// themselves are applied in riccati.cpp, where the solver's checks live).
#include "smc/synth/riccati/fault_injection.hpp"

#include <cstdlib>
#include <stdexcept>

namespace smc::synth::riccati {

std::string_view to_string(RiccatiFault f) {
  switch (f) {
    case RiccatiFault::Nan: return "nan";
    case RiccatiFault::NoStabilizing: return "no_stabilizing";
    case RiccatiFault::Inaccurate: return "inaccurate";
  }
  return "unknown";
}

const std::vector<RiccatiFault>& all_riccati_faults() {
  static const std::vector<RiccatiFault> all = {RiccatiFault::Nan, RiccatiFault::NoStabilizing,
                                                RiccatiFault::Inaccurate};
  return all;
}

RiccatiFault parse_riccati_fault(std::string_view text, const std::string& what) {
  std::string accepted;
  for (RiccatiFault f : all_riccati_faults()) {
    if (text == to_string(f)) return f;
    accepted += (accepted.empty() ? "" : ", ") + std::string(to_string(f));
  }
  throw std::invalid_argument(what + ": unknown Riccati fault '" + std::string(text) + "'; expected one of " + accepted);
}

std::optional<RiccatiFault> riccati_fault_from_environment() {
  static const std::optional<RiccatiFault> fault = []() -> std::optional<RiccatiFault> {
    const char* v = std::getenv(kInjectRiccatiFailureVariable);
    if (v == nullptr || *v == '\0') return std::nullopt;
    return parse_riccati_fault(v, kInjectRiccatiFailureVariable);
  }();
  return fault;
}

}  // namespace smc::synth::riccati
