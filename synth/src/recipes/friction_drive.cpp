// The friction-drive recipe (recipes/friction_drive.hpp): gain conditions, disturbance
// regime, stick linearisation (continuous and sampled), tuning, gain set and report.
// Closed-loop verification is in friction_drive_verification.cpp.
#include "smc/synth/recipes/friction_drive.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../format_number.hpp"
#include "friction_drive_internal.hpp"
#include "recipe_common.hpp"
#include "smc/models/friction_drive/disturbance_regime.hpp"
#include "smc/synth/riccati/discretize.hpp"

namespace smc::synth::recipes {
namespace {

std::string num(double v) { return synth::detail::format_number(v); }

constexpr int kKappaGrid = 9;   // κ samples over [κ_min, κ_max]
constexpr int kTuningGrid = 25;  // per tuned gain, log-spaced


/// Stick linearisation at contact gain κ (header, step 3), deviation coordinates.
/// Full plant: x = (e, e1, z), u = master torque; kinematic: x = (e, z), u = master speed.
struct StickModel {
  Eigen::MatrixXd A, B;
  Eigen::RowVectorXd Kx;  ///< u = Kx x + Keta η
  double Keta = 0.0;
};

StickModel stick_model(const models::FrictionDriveParameters& p, const runtime::FrictionDriveGains& g, double kappa) {
  const double s0k = p.contact_stiffness * kappa, s1 = p.contact_damping, r = p.slave_radius, rho = p.master_radius,
               I = p.slave_inertia, J = p.master_inertia;
  StickModel m;
  if (g.law == runtime::FrictionDriveLaw::kinematic) {
    // ż = σ0κ (r e − ρ u),  I ė = −r (z + σ1 ż);  u = ((r − k) e − kI η)/ρ.
    m.A.resize(2, 2);
    m.B.resize(2, 1);
    m.A << -r * s1 * s0k * r / I, -r / I, s0k * r, 0.0;
    m.B << r * s1 * s0k * rho / I, -s0k * rho;
    m.Kx.resize(2);
    m.Kx << (r - g.k) / rho, 0.0;
    m.Keta = -g.ki / rho;
  } else {
    // ż = σ0κ (r e − ρ e1),  I ė = −r (z + σ1 ż),  J ė1 = ρ (z + σ1 ż) + u;  u = −kP e − k e1 − kI η.
    m.A.resize(3, 3);
    m.B.resize(3, 1);
    m.A << -r * s1 * s0k * r / I, r * s1 * s0k * rho / I, -r / I,  //
        rho * s1 * s0k * r / J, -rho * s1 * s0k * rho / J, rho / J,  //
        s0k * r, -s0k * rho, 0.0;
    m.B << 0.0, 1.0 / J, 0.0;
    m.Kx.resize(3);
    m.Kx << -g.kp, -g.k, 0.0;
    m.Keta = -g.ki;
  }
  return m;
}

/// The closed stick loop at κ: continuous A_c and sampled A_d (ZOH plant, the controller's
/// samples and forward-Euler integral), and the continuous input of a slave torque.
struct StickLoop {
  Eigen::MatrixXd Ac, Ad;
  Eigen::VectorXd Bw;
};

StickLoop stick_loop(const models::FrictionDriveParameters& p, const runtime::FrictionDriveGains& g, double kappa) {
  const StickModel m = stick_model(p, g, kappa);
  const Eigen::Index n = m.A.rows();
  const bool integral = g.ki > 0.0;
  const Eigen::Index N = integral ? n + 1 : n;
  StickLoop l;
  l.Ac = Eigen::MatrixXd::Zero(N, N);
  l.Ad = Eigen::MatrixXd::Zero(N, N);
  l.Bw = Eigen::VectorXd::Zero(N);
  l.Bw(0) = -1.0 / p.slave_inertia;  // I ė = … − τ (the sign does not matter to a quadratic cost)
  l.Ac.topLeftCorner(n, n) = m.A + m.B * m.Kx;
  const auto zoh = riccati::discretize_zoh(m.A, m.B, g.ts);
  l.Ad.topLeftCorner(n, n) = zoh.Phi + zoh.Gamma * m.Kx;
  if (integral) {
    l.Ac.block(0, n, n, 1) = m.B * m.Keta;
    l.Ac(n, 0) = 1.0;  // η̇ = e
    l.Ad.block(0, n, n, 1) = zoh.Gamma * m.Keta;
    l.Ad(n, 0) = g.ts;  // η(k+1) = η(k) + Ts e(k)
    l.Ad(n, n) = 1.0;
  }
  return l;
}

/// (continuous decay −max Re λ, sampled spectral radius) of the closed loop at κ.
std::pair<double, double> stick_spectra(const models::FrictionDriveParameters& p, const runtime::FrictionDriveGains& g,
                                        double kappa) {
  const StickLoop l = stick_loop(p, g, kappa);
  const Eigen::VectorXcd lc = l.Ac.eigenvalues(), ld = l.Ad.eigenvalues();
  return {-lc.real().maxCoeff(), ld.cwiseAbs().maxCoeff()};
}

double spectral_radius(const Eigen::MatrixXd& A) { return A.eigenvalues().cwiseAbs().maxCoeff(); }

/// P of the discrete Lyapunov equation Aᵀ P A − P + Q = 0 (A Schur), by the Kronecker form
/// (I − Aᵀ ⊗ Aᵀ) vec P = vec Q (column-major vec).
Eigen::MatrixXd discrete_lyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q) {
  const Eigen::Index N = A.rows();
  Eigen::MatrixXd M = Eigen::MatrixXd::Identity(N * N, N * N);
  for (Eigen::Index i = 0; i < N; ++i) {
    for (Eigen::Index j = 0; j < N; ++j) M.block(i * N, j * N, N, N) -= A(j, i) * A.transpose();
  }
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(Q.data(), N * N);
  const Eigen::VectorXd v = M.partialPivLu().solve(q);
  Eigen::MatrixXd P = Eigen::Map<const Eigen::MatrixXd>(v.data(), N, N);
  return 0.5 * (P + P.transpose());
}

/// The κ grid of step 3.
std::vector<double> kappa_grid(const FrictionDriveDesignSpec& spec, const models::FrictionDriveParameters& p) {
  const double spread = spec.torque_bound / (p.slave_radius * p.static_level);
  const int points = spread > 0.0 ? kKappaGrid : 1;
  std::vector<double> k;
  for (int i = 0; i < points; ++i) {
    const double lo = 1.0 - spread, hi = 1.0 + spread;
    k.push_back(points == 1 ? 1.0 : lo + (hi - lo) * i / (points - 1));
  }
  return k;
}

/// J_κ of friction_drive_stick_cost (+inf if A_κ is not Schur).
double stick_cost_at(const models::FrictionDriveParameters& p, const runtime::FrictionDriveGains& g, double kappa,
                     double torque) {
  const StickLoop l = stick_loop(p, g, kappa);
  if (!(spectral_radius(l.Ad) < 1.0)) return std::numeric_limits<double>::infinity();
  const Eigen::Index N = l.Ad.rows();
  // The equilibrium a constant torque moves the loop to (the sampled loop has the same one).
  const Eigen::VectorXd x0 = -l.Ac.fullPivLu().solve(l.Bw * torque);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, N);
  C(0, 0) = 1.0;                                    // e
  C(1, 1) = p.master_radius / p.slave_radius;       // (ρ/r) e1
  const Eigen::MatrixXd P = discrete_lyapunov(l.Ad, C.transpose() * C);
  return g.ts * x0.dot(P * x0);
}

/// log10 tr P̄ with (A/r̄)ᵀ P̄ (A/r̄) − P̄ + I = 0 (NaN where A/r̄ is not Schur).
double margin_log_trace(const models::FrictionDriveParameters& p, const runtime::FrictionDriveGains& g, double kappa,
                        double radius) {
  const StickLoop l = stick_loop(p, g, kappa);
  const Eigen::MatrixXd A = l.Ad / radius;
  if (!(spectral_radius(A) < 1.0)) return std::numeric_limits<double>::quiet_NaN();
  const Eigen::MatrixXd P = discrete_lyapunov(A, Eigen::MatrixXd::Identity(A.rows(), A.cols()));
  if (P.selfadjointView<Eigen::Lower>().ldlt().info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return std::log10(P.trace());
}

constexpr double kMarginLogTrace = 6.0;  // log10 tr P̄ ≤ 6: ‖(A/r̄)^k‖₂ ≤ 1000

}  // namespace

double FrictionDriveStickAnalysis::sampled_decay() const {
  return sampled_radius > 0.0 && sampled_radius < 1.0 ? -std::log(sampled_radius) : -std::numeric_limits<double>::infinity();
}

FrictionDriveStickAnalysis analyse_friction_drive_stick(const FrictionDriveDesignSpec& spec,
                                                        const runtime::FrictionDriveGains& gains) {
  const models::FrictionDriveParameters p = friction_drive_parameters(spec);
  FrictionDriveStickAnalysis a;
  const double spread = spec.torque_bound / (p.slave_radius * p.static_level);
  a.kappa_min = 1.0 - spread;
  a.kappa_max = 1.0 + spread;
  a.continuous_decay = std::numeric_limits<double>::infinity();
  a.sampled_radius = 0.0;
  for (double kappa : kappa_grid(spec, p)) {
    const auto [decay, radius] = stick_spectra(p, gains, kappa);
    a.continuous_decay = std::min(a.continuous_decay, decay);
    a.sampled_radius = std::max(a.sampled_radius, radius);
  }
  return a;
}

runtime::FrictionDriveGains friction_drive_gains(const emit::GainSet& gs) {
  runtime::FrictionDriveGains g;
  const double law = gs.value("law");
  if (law != 0.0 && law != 1.0 && law != 2.0) {
    throw std::invalid_argument("gain set: law = " + num(law) + " is not 0 (kinematic), 1 (master_slave) or 2 (robust)");
  }
  g.law = static_cast<runtime::FrictionDriveLaw>(static_cast<int>(law));
  g.k = gs.value("k");
  g.kp = gs.value("kp");
  g.ki = gs.value("ki");
  g.master_radius = gs.value("master_radius");
  g.slave_radius = gs.value("slave_radius");
  g.ts = gs.value("ts");
  g.u_max = gs.value("u_max");
  return g;
}

namespace detail {

runtime::FrictionDriveGains friction_drive_runtime_gains(const FrictionDriveDesignSpec& spec, double kp, double ki) {
  const models::FrictionDriveParameters p = friction_drive_parameters(spec);
  runtime::FrictionDriveGains g;
  g.law = spec.law;
  g.k = spec.k;
  g.kp = spec.law == runtime::FrictionDriveLaw::robust ? kp : 0.0;
  g.ki = spec.law == runtime::FrictionDriveLaw::master_slave ? 0.0 : ki;
  g.master_radius = p.master_radius;
  g.slave_radius = p.slave_radius;
  g.ts = spec.sample_period;
  g.u_max = spec.u_max;
  return g;
}

}  // namespace detail

double friction_drive_stick_cost(const FrictionDriveDesignSpec& spec, const runtime::FrictionDriveGains& gains) {
  const models::FrictionDriveParameters p = friction_drive_parameters(spec);
  const double torque = spec.torque_bound > 0.0 ? spec.torque_bound : 1.0;
  double worst = 0.0;
  for (double kappa : kappa_grid(spec, p)) worst = std::max(worst, stick_cost_at(p, gains, kappa, torque));
  return worst;
}

FrictionDriveStickTuning tune_friction_drive_stick(const FrictionDriveDesignSpec& spec) {
  if (spec.law != runtime::FrictionDriveLaw::robust) {
    throw std::invalid_argument("tune_friction_drive_stick: only the robust law (31)-(33) has kP/kI to tune");
  }
  FrictionDriveStickTuning t;
  t.free_kp = !spec.kp;
  t.free_ki = !spec.ki;
  const models::FrictionDriveParameters p = friction_drive_parameters(spec);
  const std::vector<double> kappas = kappa_grid(spec, p);
  const double torque = spec.torque_bound > 0.0 ? spec.torque_bound : 1.0;
  const auto gains = [&](double kp, double ki) { return detail::friction_drive_runtime_gains(spec, kp, ki); };

  // The coarse grid: worst decay (fixes r̄) and worst cost of every point.
  struct Point {
    double kp, ki, radius, cost;
  };
  std::vector<Point> grid;
  const auto level = [&](int i) {
    return spec.tuning_min * std::pow(spec.tuning_max / spec.tuning_min, static_cast<double>(i) / (kTuningGrid - 1));
  };
  double best_radius = 1.0;
  for (int i = 0; i < (t.free_kp ? kTuningGrid : 1); ++i) {
    for (int j = 0; j < (t.free_ki ? kTuningGrid : 1); ++j) {
      const double kp = t.free_kp ? level(i) : *spec.kp, ki = t.free_ki ? level(j) : *spec.ki;
      const auto g = gains(kp, ki);
      const auto a = analyse_friction_drive_stick(spec, g);
      grid.push_back({kp, ki, a.sampled_radius, friction_drive_stick_cost(spec, g)});
      ++t.grid_evaluations;
      best_radius = std::min(best_radius, a.sampled_radius);
    }
  }
  t.margin_radius = std::sqrt(best_radius);  // exp(−λ/2) with λ = −ln(best radius)
  const auto margin_holds = [&](double kp, double ki) {
    for (double kappa : kappas) {
      const double v = margin_log_trace(p, gains(kp, ki), kappa, t.margin_radius);
      if (!(v <= kMarginLogTrace)) return false;
    }
    return true;
  };
  std::stable_sort(grid.begin(), grid.end(), [](const Point& x, const Point& y) { return x.cost < y.cost; });
  const Point* start = nullptr;
  for (const Point& pt : grid) {
    if (std::isfinite(pt.cost) && margin_holds(pt.kp, pt.ki)) {
      start = &pt;
      break;
    }
  }
  if (start == nullptr) {
    // No grid point is Schur with the margin: keep the fastest one and say so.
    const auto fastest = std::min_element(grid.begin(), grid.end(), [](const Point& x, const Point& y) { return x.radius < y.radius; });
    t.kp = t.grid_kp = fastest->kp;
    t.ki = t.grid_ki = fastest->ki;
    t.cost = t.grid_cost = fastest->cost;
    t.reason = "no grid point satisfies the Schur-margin constraint; the fastest grid point is kept and Ipopt is not run";
    return t;
  }
  t.kp = t.grid_kp = start->kp;
  t.ki = t.grid_ki = start->ki;
  t.cost = t.grid_cost = start->cost;

  // Ipopt on y = (log10 of the free gains, t): min t s.t. J_κ/J_start − t ≤ 0, log10 tr P̄_κ − 6 ≤ 0.
  const std::size_t nfree = (t.free_kp ? 1u : 0u) + (t.free_ki ? 1u : 0u);
  const std::size_t nk = kappas.size();
  const auto decode = [&](const std::vector<double>& y) {
    std::size_t i = 0;
    const double kp = t.free_kp ? std::pow(10.0, y[i++]) : *spec.kp;
    const double ki = t.free_ki ? std::pow(10.0, y[i]) : *spec.ki;
    return std::make_pair(kp, ki);
  };
  tune::SmoothProblem nlp;
  for (std::size_t i = 0; i < nfree; ++i) {
    nlp.lower.push_back(std::log10(spec.tuning_min));
    nlp.upper.push_back(std::log10(spec.tuning_max));
  }
  nlp.lower.push_back(0.0);
  nlp.upper.push_back(HUGE_VAL);
  nlp.objective = [nfree](const std::vector<double>& y) { return y[nfree]; };
  nlp.gradient = [nfree](const std::vector<double>&, std::vector<double>& grad) {
    std::fill(grad.begin(), grad.end(), 0.0);
    grad[nfree] = 1.0;
  };
  nlp.constraints = 2 * nk;
  const double scale = t.grid_cost;
  nlp.constraint_values = [&, nfree, nk, scale](const std::vector<double>& y, std::vector<double>& g) {
    const auto [kp, ki] = decode(y);
    const auto gs = gains(kp, ki);
    for (std::size_t k = 0; k < nk; ++k) {
      const double cost = stick_cost_at(p, gs, kappas[k], torque);
      g[k] = std::isfinite(cost) ? cost / scale - y[nfree] : std::numeric_limits<double>::quiet_NaN();
      g[nk + k] = margin_log_trace(p, gs, kappas[k], t.margin_radius) - kMarginLogTrace;
    }
  };
  std::vector<double> y0;
  if (t.free_kp) y0.push_back(std::log10(t.grid_kp));
  if (t.free_ki) y0.push_back(std::log10(t.grid_ki));
  y0.push_back(1.0);  // J_start / J_start
  tune::SmoothOptions options;
  options.tolerance = 1e-8;
  options.acceptable_tolerance = 1e-6;
  options.constraint_tolerance = 1e-8;
  options.max_iterations = 200;
  options.max_seconds = 60.0;
  t.ipopt = tune::minimize_smooth(nlp, y0, options);
  if (!t.ipopt.success()) {
    t.reason = std::string("Ipopt did not converge (") + tune::to_string(t.ipopt.status) + "); the grid point is kept";
    return t;
  }
  const auto [kp, ki] = decode(t.ipopt.x);
  const double cost = friction_drive_stick_cost(spec, gains(kp, ki));
  if (!(cost <= t.grid_cost) || !margin_holds(kp, ki)) {
    t.reason = "Ipopt's point (cost " + num(cost) + ") is not better than the grid point or misses the margin; the grid point is kept";
    return t;
  }
  t.used_ipopt = true;
  t.kp = kp;
  t.ki = ki;
  t.cost = cost;
  return t;
}

namespace {

using detail::Cert;

RecipeOutcome run(const FrictionDriveDesignSpec& spec, const std::optional<emit::GainSet>& given, bool closed_loop) {
  RecipeOutcome out;
  const models::FrictionDriveParameters p = friction_drive_parameters(spec);
  emit::Report& rep = out.report;
  std::vector<Cert> certs;
  const bool robust = spec.law == runtime::FrictionDriveLaw::robust;

  // Gains: given (verify), from the design, or tuned where the design leaves them free.
  std::optional<FrictionDriveStickTuning> tuning;
  double kp = spec.kp.value_or(0.0), ki = spec.ki.value_or(0.0);
  if (robust && (!spec.kp || !spec.ki) && !given) {
    tuning = tune_friction_drive_stick(spec);
    kp = tuning->kp;
    ki = tuning->ki;
  }
  runtime::FrictionDriveGains g = detail::friction_drive_runtime_gains(spec, kp, ki);
  if (given) {
    g = friction_drive_gains(*given);
    if (g.law != spec.law) out.failures.push_back(std::string("the gain file's law ") + runtime::to_string(g.law) +
                                                  " differs from controller.law = " + runtime::to_string(spec.law));
    if (g.ts != spec.sample_period) out.failures.push_back("the gain file's ts differs from controller.sample_period");
    if (g.u_max > spec.u_max) out.failures.push_back("the gain file's u_max exceeds controller.u_max");
    if (g.master_radius != p.master_radius || g.slave_radius != p.slave_radius) {
      out.failures.push_back("the gain file's radii differ from the design's plant");
    }
    detail::reject_failing_recorded_certificates(out, *given);
  }

  // 1. Gain conditions (the runtime's validation is exactly k > 0, kP ≥ 0, kI > 0 (robust)).
  const auto setup = runtime::validate(g);
  {
    Cert c;
    c.name = std::string("gain conditions of the ") + runtime::to_string(g.law) + " law";
    c.method = g.law == runtime::FrictionDriveLaw::kinematic ? "Thm 1: k > 0 (kI >= 0)"
               : g.law == runtime::FrictionDriveLaw::master_slave ? "Thm 2: k > 0"
                                                                  : "(31)-(33): k > 0, kP >= 0, kI > 0";
    c.holds = setup == runtime::FrictionDriveStatus::ok;
    c.margin = c.holds ? std::min(g.k, robust ? g.ki : g.k) : -1.0;
    c.detail = std::string("runtime::validate: ") + runtime::to_string(setup) + "; k = " + num(g.k) + ", kP = " + num(g.kp) +
               ", kI = " + num(g.ki);
    certs.push_back(c);
  }

  // 2. The disturbance regime of the bound.
  const models::FrictionDriveRegime regime = models::friction_drive_regime(p, spec.torque_bound);
  const double rfc = p.slave_radius * p.coulomb_level, rfs = p.slave_radius * p.static_level;
  {
    Cert c;
    c.name = "disturbance regime of |tau| <= " + num(spec.torque_bound) + " N m";
    c.method = "equilibria of the LuGre contact: r F_C = " + num(rfc) + ", r F_S = " + num(rfs) + " N m";
    c.unit = "N m";
    switch (regime) {
      case models::FrictionDriveRegime::recovering:
        c.holds = true;
        c.margin = rfc - spec.torque_bound;
        c.detail = "recovering: a stick equilibrium exists (F = tau/r < F_S) and gross slip recovers (F_C > |tau|/r)";
        break;
      case models::FrictionDriveRegime::bistable:
        c.holds = !spec.recover_from_slip;
        c.margin = spec.recover_from_slip ? rfc - spec.torque_bound : rfs - spec.torque_bound;
        c.detail = "BISTABLE: a stick equilibrium exists (|tau| < r F_S) but once the contact slips it cannot recover "
                   "(|tau| >= r F_C); " +
                   std::string(spec.recover_from_slip ? "requirements.recover_from_slip = true asks for recovery: refused"
                                                      : "accepted because requirements.recover_from_slip = false");
        break;
      case models::FrictionDriveRegime::no_equilibrium:
        c.holds = false;
        c.margin = rfs - spec.torque_bound;
        c.detail = "NO EQUILIBRIUM: |tau| >= r F_S, the contact cannot hold the torque and the slave runs away";
        break;
    }
    certs.push_back(c);
  }
  // The steady state the law reaches under the bound.
  {
    Cert c;
    c.name = "zero steady-state speed error under the disturbance bound";
    c.unit = "rad/s";
    if (g.law == runtime::FrictionDriveLaw::master_slave && spec.torque_bound > 0.0) {
      const double stall = p.master_radius * p.master_radius * spec.torque_bound / (p.slave_radius * p.slave_radius * g.k);
      c.method = "stick equilibrium of Thm 2's P law: k e1 = rho tau / r";
      c.holds = false;
      c.margin = -stall;
      c.detail = "the P law settles at omega = omega_d + rho^2 tau/(r^2 k) = omega_d + " + num(stall) +
                 " rad/s at the bound; use law = \"robust\" (integral action)";
    } else {
      c.method = g.law == runtime::FrictionDriveLaw::master_slave ? "no disturbance (Thm 2)"
                 : g.law == runtime::FrictionDriveLaw::kinematic ? "stick equilibrium of Thm 1: v~ = k e = 0 <=> e = 0"
                                                                 : "integral action: eta settles where e = 0";
      c.holds = true;
      c.margin = 0.0;
      c.detail = "e -> 0 at every stick equilibrium";
    }
    certs.push_back(c);
  }
  // Command range.
  {
    Cert c;
    c.name = "command range covers the steady state";
    if (g.law == runtime::FrictionDriveLaw::kinematic) {
      double speed = 0.0;
      for (const auto& sc : spec.scenarios) speed = std::max(speed, std::abs(sc.desired_speed));
      const double need = p.slave_radius * speed / p.master_radius;
      c.method = "master speed r omega_d / rho <= u_max";
      c.unit = "rad/s";
      c.holds = need < g.u_max;
      c.margin = g.u_max - need;
      c.detail = "needs " + num(need) + " rad/s, u_max = " + num(g.u_max);
    } else {
      const double need = p.master_radius * spec.torque_bound / p.slave_radius;
      c.method = "master torque rho tau / r <= u_max (also the integral's limit u_max / kI)";
      c.unit = "N m";
      c.holds = need < g.u_max;
      c.margin = g.u_max - need;
      c.detail = "needs " + num(need) + " N m, u_max = " + num(g.u_max);
    }
    certs.push_back(c);
  }

  // 3. Stick linearisation.
  FrictionDriveStickAnalysis stick;
  if (setup == runtime::FrictionDriveStatus::ok) stick = analyse_friction_drive_stick(spec, g);
  {
    Cert c;
    c.name = "stick equilibrium asymptotically stable (linearised, every kappa)";
    c.method = "max Re eig of the closed loop, kappa in [" + num(stick.kappa_min) + ", " + num(stick.kappa_max) + "]";
    c.unit = "1/s";
    c.holds = setup == runtime::FrictionDriveStatus::ok && stick.continuous_decay > 0.0 && stick.kappa_min > 0.0;
    c.margin = stick.continuous_decay;
    c.detail = "slowest decay " + num(stick.continuous_decay) + " 1/s (time constant " +
               num(1.0 / stick.continuous_decay) + " s)";
    certs.push_back(c);
  }
  {
    Cert c;
    c.name = "sampled stick loop Schur stable at Ts";
    c.method = "zero-order hold of the linearisation at Ts = " + num(g.ts) + " s" +
               std::string(g.ki > 0.0 ? ", forward-Euler integral" : "");
    c.holds = setup == runtime::FrictionDriveStatus::ok && stick.sampled_radius < 1.0 && stick.kappa_min > 0.0;
    c.margin = 1.0 - stick.sampled_radius;
    c.detail = "spectral radius " + num(stick.sampled_radius);
    certs.push_back(c);
  }

  // The gain set (struct order of smc_friction_drive_gains).
  emit::GainSet& gs = out.gains;
  gs.controller = "friction_drive";
  gs.recipe = "friction_drive";
  gs.system = spec.name;
  const bool kin = g.law == runtime::FrictionDriveLaw::kinematic;
  gs.gains = {{"law", static_cast<double>(static_cast<int>(g.law)), "", "SMC_FRICTION_DRIVE_LAW_* (0 kinematic, 1 master_slave, 2 robust)"},
              {"k", g.k, kin ? "m" : "N m s/rad", "speed-error gain"},
              {"kp", g.kp, "N m s/rad", "slave speed-error gain (robust law)"},
              {"ki", g.ki, kin ? "m/s" : "N m/rad", "integral gain"},
              {"master_radius", g.master_radius, "m", "rho"},
              {"slave_radius", g.slave_radius, "m", "r"},
              {"ts", g.ts, "s", "sample period"},
              {"u_max", g.u_max, kin ? "rad/s" : "N m", "command limit"}};
  detail::stamp_provenance(out, spec.path, spec.design_sha256, spec.name,
                           std::string("friction_drive: ") + runtime::to_string(g.law) +
                               " speed law through a LuGre contact (seed 002)");
  rep.notes.push_back("Contact: sigma0 = " + num(p.contact_stiffness) + " N/m, sigma1 = " + num(p.contact_damping) +
                      " s (critical " + num(p.critical_contact_damping()) + " s), contact mode " +
                      num(p.contact_frequency()) + " rad/s; the bristle state is integrated by TR-BDF2 (L-stable).");
  if (tuning) {
    const FrictionDriveStickTuning& t = *tuning;
    std::string note = "Stick-loop tuning of the omitted " +
                       std::string(t.free_kp && t.free_ki ? "kP, kI" : t.free_kp ? "kP" : "kI") +
                       ": minimise the worst over kappa quadratic cost J = Ts sum(e^2 + (rho/r)^2 e1^2) of the sampled "
                       "loop after a step of " + num(spec.torque_bound > 0.0 ? spec.torque_bound : 1.0) +
                       " N m, subject to log10 tr P(A/rbar) <= 6 for every kappa (Schur margin rbar = " +
                       num(t.margin_radius) + ", half the grid's best decay). Start: the best of a " +
                       std::to_string(kTuningGrid) + "-point log grid in [" + num(spec.tuning_min) + ", " +
                       num(spec.tuning_max) + "] (" + std::to_string(t.grid_evaluations) + " points): (kP, kI) = (" +
                       num(t.grid_kp) + ", " + num(t.grid_ki) + "), J = " + num(t.grid_cost) + ". ";
    if (t.used_ipopt) {
      note += "Ipopt (interior point, limited-memory Hessian, finite-difference Jacobian): " +
              std::string(tune::to_string(t.ipopt.status)) + " after " + std::to_string(t.ipopt.iterations) +
              " iterations, optimum (kP, kI) = (" + num(t.kp) + ", " + num(t.ki) + "), J = " + num(t.cost) + ".";
    } else {
      note += "FALLBACK to the grid point: " + t.reason +
              (t.ipopt.objective_evaluations > 0 ? " [" + t.ipopt.summary() + "]" : std::string()) + ".";
    }
    note += " Worst sampled decay of the chosen gains " + num(stick.sampled_decay() / g.ts) + " 1/s over kappa.";
    rep.notes.push_back(note);
  }
  for (const auto& c : certs) detail::add_certificate(out, c);

  if (closed_loop && setup == runtime::FrictionDriveStatus::ok) detail::verify_friction_drive_scenarios(spec, g, rep, out.failures);
  if (closed_loop && setup == runtime::FrictionDriveStatus::ok && out.failures.empty() && spec.campaign.present) {
    detail::run_design_campaign(spec.campaign, detail::friction_drive_evaluator(spec, g, spec.campaign.scenario), rep,
                                out.failures);
  }
  detail::conclude(out);
  return out;
}

}  // namespace

const std::vector<std::string>& friction_drive_tunable() {
  static const std::vector<std::string> names = {"controller.k", "controller.kp", "controller.ki"};
  return names;
}

double friction_drive_design_value(const FrictionDriveDesignSpec& spec, const std::string& name) {
  if (name == "controller.k") return spec.k;
  if (name == "controller.kp") return spec.kp.value_or(std::numeric_limits<double>::quiet_NaN());
  if (name == "controller.ki") return spec.ki.value_or(std::numeric_limits<double>::quiet_NaN());
  throw std::invalid_argument("tuning: '" + name + "' is not a tunable friction_drive design value");
}

void set_friction_drive_design_value(FrictionDriveDesignSpec& spec, const std::string& name, double value) {
  if (name == "controller.k") {
    spec.k = value;
  } else if (name == "controller.kp") {
    spec.kp = value;
  } else if (name == "controller.ki") {
    spec.ki = value;
  } else {
    throw std::invalid_argument("tuning: '" + name + "' is not a tunable friction_drive design value");
  }
}

FrictionDriveTuning tune_friction_drive(const FrictionDriveDesignSpec& spec) {
  FrictionDriveDesignSpec base = spec;
  base.campaign = CampaignSpec{};
  base.tuning = TuningSpec{};
  auto [result, tuned] = tune_design(
      base, spec.tuning, spec.campaign.set, &set_friction_drive_design_value,
      [](const FrictionDriveDesignSpec& s) { return run(s, std::nullopt, false); }, &friction_drive_sample_evaluator);
  tuned.campaign = spec.campaign;
  return {std::move(result), std::move(tuned)};
}

RecipeOutcome design_friction_drive(const FrictionDriveDesignSpec& spec) {
  return design_with_tuning(spec, spec.tuning, &tune_friction_drive,
                            [](const FrictionDriveDesignSpec& s) { return run(s, std::nullopt, true); });
}

RecipeOutcome choose_friction_drive_gains(const FrictionDriveDesignSpec& spec) { return run(spec, std::nullopt, false); }

RecipeOutcome verify_friction_drive(const FrictionDriveDesignSpec& spec, const emit::GainSet& gains) {
  if (gains.controller != "friction_drive" || gains.recipe != "friction_drive") {
    throw std::invalid_argument("gain set: expected controller friction_drive of recipe friction_drive, got " +
                                gains.controller + " / " + gains.recipe);
  }
  return run(spec, gains, true);
}

}  // namespace smc::synth::recipes
