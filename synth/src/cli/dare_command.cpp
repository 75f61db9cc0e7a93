// `synth dare --A M --B M --Q M --R M [--S M] [--method auto|schur|doubling] [--json]`
#include "dare_command.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "cli_common.hpp"
#include "smc/runtime/version.hpp"
#include "smc/synth/matrix_parse.hpp"
#include "smc/synth/riccati/riccati.hpp"

namespace smc::synth::cli {

CLI::App* add_dare_command(CLI::App& app, DareArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "dare", "stabilising solution X and gain K of the discrete-time algebraic Riccati equation");
  const char* syntax = ": MATLAB '[1 0; 0 1]' or JSON '[[1,0],[0,1]]'";
  cmd->add_option("--A", args.A, std::string("state matrix, n x n") + syntax)->required()->type_name("MATRIX");
  cmd->add_option("--B", args.B, std::string("input matrix, n x m") + syntax)->required()->type_name("MATRIX");
  cmd->add_option("--Q", args.Q, "state weight, n x n symmetric (need not be definite)")
      ->required()
      ->type_name("MATRIX");
  cmd->add_option("--R", args.R, "input weight, m x m symmetric (may be singular)")->required()->type_name("MATRIX");
  cmd->add_option("--S", args.S, "cross weight, n x m (default: zero)")
      ->type_name("MATRIX")
      ->each([&args](const std::string&) { args.S_given = true; });
  cmd->add_flag("--json", args.json, "print one JSON document on stdout instead of the report")
      ->disable_flag_override();
  cmd->add_option("--repeat", args.repeat,
                  "solve N times for timing: solve_seconds is the median of the runs after the first "
                  "(a warm-up) when N > 1")
      ->type_name("N")
      ->capture_default_str();
  cmd->add_option("--method", args.method,
                  "auto: structure-preserving doubling, SB02OD when doubling fails a check or R is "
                  "ill-conditioned; schur: SB02OD only; doubling: doubling only")
      ->check(CLI::IsMember({"auto", "schur", "doubling"}))
      ->capture_default_str();
  cmd->footer(
      "Equation: X = A'XA - (A'XB + S)(R + B'XB)^-1 (B'XA + S') + Q, K = (R + B'XB)^-1 (B'XA + S'),\n"
      "u = -K x. Methods: structure-preserving doubling (auto, when R is well conditioned) and\n"
      "SLICOT SB02OD (ordered QZ on the extended pencil); Newton refinement, then independent\n"
      "checks: eig(A - BK) inside the unit circle, residual, symmetry.\n\n" +
      exit_code_help());
  return cmd;
}

namespace {

using riccati::RiccatiResult;
using riccati::RiccatiStatus;

std::string count(Eigen::Index k, const char* what) {
  return std::to_string(k) + " " + what + (k == 1 ? "" : "s");
}

nlohmann::json json_eigs(const Eigen::VectorXcd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index k = 0; k < v.size(); ++k) a.push_back({json_number(v(k).real()), json_number(v(k).imag())});
  return a;
}

std::string format_eig(const std::complex<double>& z) {
  if (z.imag() == 0.0) return fmt(z.real());
  return fmt(z.real()) + (z.imag() < 0 ? " - " : " + ") + fmt(std::abs(z.imag())) + "i";
}

struct Timing {
  double median = 0.0;  ///< s, median of the timed runs
  double first = 0.0;   ///< s, the first run (includes one-time library initialisation)
  int runs = 1;
};

nlohmann::json to_json(const RiccatiResult& r, Eigen::Index n, Eigen::Index m, bool has_s, const Timing& timing) {
  nlohmann::json j;
  j["command"] = "dare";
  j["version"] = smc::runtime::kVersionString;
  j["n"] = n;
  j["m"] = m;
  j["cross_term"] = has_s;
  j["status"] = std::string(riccati::to_string(r.status));
  j["solved"] = r.status == RiccatiStatus::Solved;
  j["message"] = r.message;
  j["summary"] = r.summary();
  j["X"] = json_matrix(r.X);
  j["K"] = json_matrix(r.K);
  j["closed_loop_eigs"] = json_eigs(r.closed_loop_eigs);
  j["spectral_radius"] = json_number(r.closed_loop_margin());
  j["residual"] = json_number(r.residual);
  j["residual_unrefined"] = json_number(r.residual_unrefined);
  j["newton_steps"] = r.newton_steps;
  j["rcond"] = json_number(r.rcond);
  j["pencil_rcond"] = json_number(r.pencil_rcond);
  j["asymmetry"] = json_number(r.asymmetry);
  j["pencil_eigs"] = json_eigs(r.pencil_eigs);
  j["slicot_info"] = r.slicot_info;
  j["method"] = r.method;
  j["doubling_steps"] = r.doubling_steps;
  j["doubling_fallback_reason"] = r.doubling_fallback_reason;
  j["solve_seconds"] = json_number(timing.median);
  j["solve_seconds_first"] = json_number(timing.first);
  j["solve_runs"] = timing.runs;
  return j;
}

void print_report(std::ostream& out, const RiccatiResult& r, const Timing& timing) {
  out << "status: " << riccati::to_string(r.status) << '\n';
  if (!r.message.empty()) out << "reason: " << one_line(r.message) << '\n';
  if (r.X.size() > 0) {
    out << "X (stabilising solution):\n" << format_matrix(r.X);
    out << "K (u = -K x):\n" << format_matrix(r.K);
    out << "closed-loop eigenvalues of A - BK:";
    for (Eigen::Index k = 0; k < r.closed_loop_eigs.size(); ++k) out << (k ? ", " : " ") << format_eig(r.closed_loop_eigs(k));
    out << "\n  max |lambda| = " << fmt(r.closed_loop_margin()) << '\n';
    out << "relative residual: " << fmt(r.residual) << " (" << fmt(r.residual_unrefined) << " before "
        << r.newton_steps << " Newton step" << (r.newton_steps == 1 ? "" : "s") << ")\n";
  }
  out << "rcond (U11): " << fmt(r.rcond) << ", pencil compression rcond: " << fmt(r.pencil_rcond) << '\n';
  out << "method: " << r.method;
  if (r.doubling_steps > 0) out << " (" << r.doubling_steps << " doubling steps)";
  if (!r.doubling_fallback_reason.empty()) out << "; doubling abandoned: " << one_line(r.doubling_fallback_reason);
  out << '\n';
  out << "solve time: " << fmt(timing.median) << " s";
  if (timing.runs > 1) out << " (median of " << timing.runs - 1 << " runs after a warm-up of " << fmt(timing.first) << " s)";
  out << '\n';
}

/// The library names its arguments "A", "Q", …; on the command line they are "--A", "--Q", ….
std::string as_option_message(const std::string& what) {
  for (const char* name : {"A:", "B:", "Q:", "R:", "S:"}) {
    if (what.rfind(name, 0) == 0) return "--" + what;
  }
  return what;
}

}  // namespace

int run_dare(const DareArgs& args) {
  const Eigen::MatrixXd A = parse_matrix(args.A, "--A");
  if (A.rows() != A.cols()) throw std::invalid_argument("--A: must be square (n x n), got " + shape(A));
  const Eigen::Index n = A.rows();
  const Eigen::MatrixXd B = parse_matrix(args.B, "--B");
  if (B.rows() != n) {
    throw std::invalid_argument("--B: must have " + count(n, "row") + " (n x m), got " + shape(B));
  }
  const Eigen::Index m = B.cols();
  const Eigen::MatrixXd Q = parse_matrix(args.Q, "--Q");
  if (Q.rows() != n || Q.cols() != n) {
    throw std::invalid_argument("--Q: must be " + std::to_string(n) + "x" + std::to_string(n) + ", got " + shape(Q));
  }
  const Eigen::MatrixXd R = parse_matrix(args.R, "--R");
  if (R.rows() != m || R.cols() != m) {
    throw std::invalid_argument("--R: must be " + std::to_string(m) + "x" + std::to_string(m) + ", got " + shape(R));
  }
  Eigen::MatrixXd S;
  if (args.S_given) {
    S = parse_matrix(args.S, "--S");
    if (S.rows() != n || S.cols() != m) {
      throw std::invalid_argument("--S: must be " + std::to_string(n) + "x" + std::to_string(m) + ", got " + shape(S));
    }
  }

  if (args.repeat < 1 || args.repeat > 100000) {
    throw std::invalid_argument("--repeat: expected an integer in [1, 100000], got " + std::to_string(args.repeat));
  }

  riccati::RiccatiOptions options;
  if (args.method == "schur") options.method = riccati::RiccatiMethod::Schur;
  else if (args.method == "doubling") options.method = riccati::RiccatiMethod::Doubling;
  else if (args.method == "auto") options.method = riccati::RiccatiMethod::Automatic;
  else throw std::invalid_argument("--method: expected auto, schur or doubling, got '" + args.method + "'");

  RiccatiResult result;
  Timing timing;
  timing.runs = args.repeat;
  try {
    StdoutToStderr guard;  // nothing a backend prints may reach our stdout
    std::vector<double> seconds;
    for (int k = 0; k < args.repeat; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      result = riccati::solve_dare(A, B, Q, R, S, options);
      seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    timing.first = seconds.front();
    if (seconds.size() > 1) seconds.erase(seconds.begin());
    std::sort(seconds.begin(), seconds.end());
    const std::size_t h = seconds.size() / 2;
    timing.median = seconds.size() % 2 == 1 ? seconds[h] : 0.5 * (seconds[h - 1] + seconds[h]);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(as_option_message(e.what()));
  }

  if (args.json) {
    write_json(std::cout, to_json(result, n, m, args.S_given, timing));
  } else {
    print_report(std::cout, result, timing);
    std::cout.flush();
  }
  return result.status == RiccatiStatus::Solved ? kExitCertified : kExitNegative;
}

}  // namespace smc::synth::cli
