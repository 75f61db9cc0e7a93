// Synthesis cost against problem size (issue 12, "Growth"): times smcsynth's own solvers on
// problems read from a file, so that the peer (bench/synthesis_growth_bench.py: CVXOPT for the
// LMIs, SciPy for the DARE) solves exactly the same doubles.
//
//   synthesis_growth_bench PROBLEMS [--repeat R]
//
// PROBLEMS, whitespace-separated numbers after each header line:
//   lyapunov ID n N   then N matrices A_i (n×n, row-major): find P ≻ 0 with A_iᵀP + PA_i ≺ 0
//                     for every i (a common quadratic Lyapunov function of the polytope's
//                     vertices; N = 1 is plain Lyapunov stability)
//   dare ID n m       then A (n×n), B (n×m), Q (n×n), R (m×m): the stabilising DARE solution
// Prints one JSON object per problem and line: the verdict, its evidence and the median wall
// time over R runs of building and solving (after one warm-up run), in-process, with the
// allocator settings of the synth command (smc/synth/memory_tuning.hpp).
#include <Eigen/Dense>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "smc/synth/lmi/problem.hpp"
#include "smc/synth/memory_tuning.hpp"
#include "smc/synth/lmi/status.hpp"
#include "smc/synth/riccati/riccati.hpp"

namespace {

Eigen::MatrixXd read_matrix(std::istream& in, Eigen::Index rows, Eigen::Index cols, const std::string& what) {
  Eigen::MatrixXd M(rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      if (!(in >> M(i, j))) throw std::runtime_error("problems file: " + what + ": expected " +
                                                     std::to_string(rows * cols) + " numbers");
    }
  }
  return M;
}

template <class F>
double median_seconds(int repeat, F&& run) {
  run();  // warm-up: first-touch allocations, BLAS thread start
  std::vector<double> t;
  for (int r = 0; r < repeat; ++r) {
    const auto start = std::chrono::steady_clock::now();
    run();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void lyapunov(std::istream& in, const std::string& id, Eigen::Index n, int vertices, int repeat) {
  std::vector<Eigen::MatrixXd> A;
  for (int i = 0; i < vertices; ++i) A.push_back(read_matrix(in, n, n, id + " A_" + std::to_string(i)));
  smc::synth::lmi::Result result;
  const double seconds = median_seconds(repeat, [&] {
    smc::synth::lmi::Problem p;
    const auto P = p.symmetric(n, "P");
    p.add(P > 0.0, "P > 0");
    for (int i = 0; i < vertices; ++i) {
      p.add(A[static_cast<std::size_t>(i)].transpose() * P + P * A[static_cast<std::size_t>(i)] < 0.0,
            "A_" + std::to_string(i) + "'P + PA_" + std::to_string(i) + " < 0");
    }
    result = p.solve();
  });
  std::printf(
      "{\"kind\": \"lyapunov\", \"id\": \"%s\", \"n\": %ld, \"vertices\": %d, \"status\": \"%s\", \"certified\": %s, "
      "\"min_margin\": %.6e, \"iterations\": %d, \"backend\": \"%s\", \"solver_seconds\": %.6e, \"seconds\": %.6e}\n",
      id.c_str(), static_cast<long>(n), vertices, std::string(smc::synth::lmi::to_string(result.status)).c_str(),
      result.certified ? "true" : "false", result.min_relative_margin, result.solver.iterations,
      result.solver.backend.c_str(), result.solver.seconds, seconds);
}

void dare(std::istream& in, const std::string& id, Eigen::Index n, Eigen::Index m, int repeat) {
  const Eigen::MatrixXd A = read_matrix(in, n, n, id + " A");
  const Eigen::MatrixXd B = read_matrix(in, n, m, id + " B");
  const Eigen::MatrixXd Q = read_matrix(in, n, n, id + " Q");
  const Eigen::MatrixXd R = read_matrix(in, m, m, id + " R");
  smc::synth::riccati::RiccatiResult result;
  const double seconds = median_seconds(repeat, [&] { result = smc::synth::riccati::solve_dare(A, B, Q, R); });
  std::printf(
      "{\"kind\": \"dare\", \"id\": \"%s\", \"n\": %ld, \"m\": %ld, \"status\": \"%s\", \"residual\": %.3e, "
      "\"method\": \"%s\", \"seconds\": %.6e}\n",
      id.c_str(), static_cast<long>(n), static_cast<long>(m), std::string(smc::synth::riccati::to_string(result.status)).c_str(),
      result.residual, result.method.c_str(), seconds);
}

}  // namespace

int main(int argc, char** argv) {
  // The allocator settings of the synth command (memory_tuning.hpp), so the figures are synth's.
  (void)smc::synth::keep_freed_memory_for_reuse();
  if (argc < 2) {
    std::cerr << "usage: synthesis_growth_bench PROBLEMS [--repeat R]\n";
    return 2;
  }
  int repeat = 5;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::max(1, std::atoi(argv[++i]));
    } else {
      std::cerr << "synthesis_growth_bench: unknown argument '" << a << "'\n";
      return 2;
    }
  }
  std::ifstream in(argv[1]);
  if (!in) {
    std::cerr << "synthesis_growth_bench: cannot read '" << argv[1] << "'\n";
    return 2;
  }
  try {
    std::string kind, id;
    while (in >> kind >> id) {
      long a = 0, b = 0;
      if (!(in >> a >> b) || a <= 0 || b <= 0) throw std::runtime_error("problems file: " + id + ": bad header");
      if (kind == "lyapunov") {
        lyapunov(in, id, a, static_cast<int>(b), repeat);
      } else if (kind == "dare") {
        dare(in, id, a, b, repeat);
      } else {
        throw std::runtime_error("problems file: unknown problem kind '" + kind + "'");
      }
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::cerr << "synthesis_growth_bench: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
