#pragma once
// `synth dare`: stabilising solution of the discrete-time algebraic Riccati equation
// (riccati/riccati.hpp), its gain and the independent checks of the answer.
#include <string>

namespace CLI {
class App;
}

namespace smc::synth::cli {

struct DareArgs {
  std::string A, B, Q, R, S;  ///< matrix texts (matrix_parse.hpp syntax); S may be empty (= 0)
  bool S_given = false;       ///< --S was on the command line (an empty --S '' is an error)
  bool json = false;          ///< one JSON document on stdout instead of the text report
  std::string method = "auto";  ///< auto | schur | doubling (riccati::RiccatiMethod)
  int repeat = 1;             ///< solve this many times (timing); the first is a warm-up when > 1
};

/// Registers the subcommand on `app`; the parsed values land in `args`.
CLI::App* add_dare_command(CLI::App& app, DareArgs& args);

/// Solves and prints the report. Returns the exit code (cli_common.hpp): 0 when the
/// status is `solved`, 1 otherwise (the reason is printed). Throws std::invalid_argument
/// (one line, naming the option) for bad input.
int run_dare(const DareArgs& args);

}  // namespace smc::synth::cli
