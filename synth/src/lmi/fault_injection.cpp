// FaultInjectionBackend and the SMCSYNTH_INJECT_SOLVER_FAILURE hook (fault_injection.hpp).
#include "smc/synth/lmi/fault_injection.hpp"

#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace smc::synth::lmi {
namespace {

/// Iterations the early-stopped kinds (inaccurate, iteration_limit) give the real backend.
constexpr int kEarlyIterations = 2;

std::string accepted_kinds() {
  std::string s;
  for (SolverFault f : all_solver_faults()) {
    if (!s.empty()) s += ", ";
    s += std::string(to_string(f));
  }
  return s;
}

std::string prefix(SolverFault f) { return "injected fault '" + std::string(to_string(f)) + "'"; }

std::vector<Eigen::MatrixXd> identity_blocks(const verify::SdpData& sdp) {
  std::vector<Eigen::MatrixXd> X;
  X.reserve(sdp.blocks.size());
  for (const auto& b : sdp.blocks) X.push_back(Eigen::MatrixXd::Identity(b.size, b.size));
  return X;
}

}  // namespace

std::string_view to_string(SolverFault f) {
  switch (f) {
    case SolverFault::InfeasibleFakeCertificate: return "infeasible_fake_certificate";
    case SolverFault::InfeasibleNoCertificate: return "infeasible_no_certificate";
    case SolverFault::Inaccurate: return "inaccurate";
    case SolverFault::IterationLimit: return "iteration_limit";
    case SolverFault::NumericalFailure: return "numerical_failure";
    case SolverFault::NanInY: return "nan_y";
    case SolverFault::NanInX: return "nan_x";
    case SolverFault::LyingSolver: return "lying_solver";
  }
  return "unknown";
}

const std::vector<SolverFault>& all_solver_faults() {
  static const std::vector<SolverFault> all = {
      SolverFault::InfeasibleFakeCertificate, SolverFault::InfeasibleNoCertificate, SolverFault::Inaccurate,
      SolverFault::IterationLimit,            SolverFault::NumericalFailure,        SolverFault::NanInY,
      SolverFault::NanInX,                    SolverFault::LyingSolver};
  return all;
}

SolverFault parse_solver_fault(std::string_view text, const std::string& what) {
  for (SolverFault f : all_solver_faults()) {
    if (text == to_string(f)) return f;
  }
  throw std::invalid_argument(what + ": unknown solver fault '" + std::string(text) + "'; expected one of " +
                              accepted_kinds());
}

std::optional<SolverFault> solver_fault_from_environment() {
  static const std::optional<SolverFault> fault = []() -> std::optional<SolverFault> {
    const char* v = std::getenv(kInjectSolverFailureVariable);
    if (v == nullptr || *v == '\0') return std::nullopt;
    return parse_solver_fault(v, kInjectSolverFailureVariable);
  }();
  return fault;
}

FaultInjectionBackend::FaultInjectionBackend(std::unique_ptr<SdpBackend> inner, SolverFault fault)
    : inner_(std::move(inner)), fault_(fault) {
  if (!inner_) throw std::invalid_argument("FaultInjectionBackend: inner backend is null");
}

std::string FaultInjectionBackend::name() const { return inner_->name() + "+inject:" + std::string(to_string(fault_)); }

SdpSolution FaultInjectionBackend::solve(const verify::SdpData& sdp, const SolverOptions& options) const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SdpSolution s;
  switch (fault_) {
    case SolverFault::InfeasibleFakeCertificate:
      s.outcome = SdpOutcome::Infeasible;
      s.code = 2;
      s.X = identity_blocks(sdp);
      s.message = prefix(fault_) + ": infeasible, with identity blocks as the claimed Farkas ray";
      return s;
    case SolverFault::InfeasibleNoCertificate:
      s.outcome = SdpOutcome::Infeasible;
      s.code = 2;
      s.message = prefix(fault_) + ": infeasible, without a certificate";
      return s;
    case SolverFault::NumericalFailure:
      s.outcome = SdpOutcome::NumericalFailure;
      s.code = 8;
      s.message = prefix(fault_) + ": breakdown (singular Schur complement), no point";
      return s;
    case SolverFault::Inaccurate:
    case SolverFault::IterationLimit: {
      SolverOptions early = options;
      early.max_iterations = kEarlyIterations;
      s = inner_->solve(sdp, early);
      const std::string real = s.message;
      if (fault_ == SolverFault::Inaccurate) {
        s.outcome = SdpOutcome::Inaccurate;
        s.code = 3;
        s.message = prefix(fault_) + ": reduced accuracy, early iterate after " + std::to_string(s.iterations) +
                    " iteration(s) (backend said: " + real + ")";
      } else {
        s.outcome = SdpOutcome::IterationLimit;
        s.code = 4;
        s.message = prefix(fault_) + ": iteration limit " + std::to_string(kEarlyIterations) +
                    " reached (backend said: " + real + ")";
      }
      return s;
    }
    case SolverFault::NanInY:
    case SolverFault::NanInX:
    case SolverFault::LyingSolver: {
      s = inner_->solve(sdp, options);
      const std::string real = s.message;
      s.outcome = SdpOutcome::Solved;
      s.code = 0;
      if (fault_ == SolverFault::NanInY) {
        if (s.y.size() == 0) s.y = Eigen::VectorXd::Zero(sdp.num_variables());
        s.y(0) = nan;
        s.message = prefix(fault_) + ": 'solved' with y(0) = NaN (backend said: " + real + ")";
      } else if (fault_ == SolverFault::NanInX) {
        if (s.X.empty()) s.X = identity_blocks(sdp);
        s.X.front()(0, 0) = nan;
        s.message = prefix(fault_) + ": 'solved' with X(0,0) = NaN in block 1 (backend said: " + real + ")";
      } else {
        if (s.y.size() == 0) s.y = Eigen::VectorXd::Zero(sdp.num_variables());
        s.y = -s.y;
        s.primal_objective = -s.primal_objective;
        s.message = prefix(fault_) + ": 'solved' with the negated optimum as its point (backend said: " + real + ")";
      }
      return s;
    }
  }
  return s;
}

}  // namespace smc::synth::lmi
