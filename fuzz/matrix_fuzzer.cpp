// libFuzzer target: the matrix-literal parser (synth/matrix_parse.hpp; JSON-style
// [[1,2],[3,4]] and MATLAB-style [1 2; 3 4]). An accepted literal must give a non-empty
// matrix of finite entries; anything else must be std::invalid_argument naming "--A".
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "fuzz_common.hpp"
#include "smc/synth/matrix_parse.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = smc::fuzz::as_text(data, size);
  try {
    const Eigen::MatrixXd m = smc::synth::parse_matrix(text, "--A");
    if (m.size() == 0 || !m.allFinite()) std::abort();  // the parser's promise is broken
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind("--A", 0) != 0) std::abort();  // must name the argument
  }
  return 0;
}
