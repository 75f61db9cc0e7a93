// libFuzzer target: the gains.json loader (synth/emit/gain_set.hpp), schema and both
// digests. A file that loads must survive a round trip (written again and re-loaded, it
// gives the same gain hash); anything else must be std::invalid_argument.
#include <cstdlib>
#include <stdexcept>

#include "fuzz_common.hpp"
#include "smc/synth/emit/gain_set.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace e = smc::synth::emit;
  try {
    const e::GainSet g = e::load_gains_json(smc::fuzz::as_text(data, size), "fuzz.json");
    const e::GainSet back = e::load_gains_json(e::to_gains_json(g), "round-trip.json");
    if (e::to_gains_json(back) != e::to_gains_json(g)) std::abort();  // the round trip must be exact
  } catch (const std::invalid_argument&) {
    // rejected: schema, digest or syntax
  }
  return 0;
}
