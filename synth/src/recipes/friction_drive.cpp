// The friction-drive recipe (recipes/friction_drive.hpp): gain conditions, disturbance
// regime, stick linearisation (continuous and sampled), tuning, gain set and report.
// Closed-loop verification is in friction_drive_verification.cpp.
#include "smc/synth/recipes/friction_drive.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

/// (continuous decay −max Re λ, sampled spectral radius) of the closed loop at κ.
std::pair<double, double> stick_spectra(const models::FrictionDriveParameters& p, const runtime::FrictionDriveGains& g,
                                        double kappa) {
  const StickModel m = stick_model(p, g, kappa);
  const Eigen::Index n = m.A.rows();
  const bool integral = g.ki > 0.0;
  const Eigen::Index N = integral ? n + 1 : n;
  Eigen::MatrixXd Ac = Eigen::MatrixXd::Zero(N, N), Ad = Eigen::MatrixXd::Zero(N, N);
  Ac.topLeftCorner(n, n) = m.A + m.B * m.Kx;
  const auto zoh = riccati::discretize_zoh(m.A, m.B, g.ts);
  Ad.topLeftCorner(n, n) = zoh.Phi + zoh.Gamma * m.Kx;
  if (integral) {
    Ac.block(0, n, n, 1) = m.B * m.Keta;
    Ac(n, 0) = 1.0;  // η̇ = e
    Ad.block(0, n, n, 1) = zoh.Gamma * m.Keta;
    Ad(n, 0) = g.ts;  // η(k+1) = η(k) + Ts e(k)
    Ad(n, n) = 1.0;
  }
  const Eigen::VectorXcd lc = Ac.eigenvalues(), ld = Ad.eigenvalues();
  return {-lc.real().maxCoeff(), ld.cwiseAbs().maxCoeff()};
}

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
  const int points = spread > 0.0 ? kKappaGrid : 1;
  for (int i = 0; i < points; ++i) {
    const double kappa = points == 1 ? 1.0 : a.kappa_min + (a.kappa_max - a.kappa_min) * i / (points - 1);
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

namespace {

using detail::Cert;

struct Tuning {
  bool tuned = false;
  double kp = 0.0, ki = 0.0;
  double decay = -std::numeric_limits<double>::infinity();  ///< sampled, per sample
  int evaluations = 0;
};

/// Step 3's tuning of the omitted robust gains: maximise the worst sampled decay over κ.
Tuning tune(const FrictionDriveDesignSpec& spec) {
  Tuning t;
  const bool free_kp = !spec.kp, free_ki = !spec.ki;
  const auto grid = [&](int i) {
    return spec.tuning_min * std::pow(spec.tuning_max / spec.tuning_min, static_cast<double>(i) / (kTuningGrid - 1));
  };
  for (int i = 0; i < (free_kp ? kTuningGrid : 1); ++i) {
    for (int j = 0; j < (free_ki ? kTuningGrid : 1); ++j) {
      const double kp = free_kp ? grid(i) : *spec.kp, ki = free_ki ? grid(j) : *spec.ki;
      const auto a = analyse_friction_drive_stick(spec, detail::friction_drive_runtime_gains(spec, kp, ki));
      ++t.evaluations;
      if (a.sampled_decay() > t.decay) {
        t.decay = a.sampled_decay();
        t.kp = kp;
        t.ki = ki;
      }
    }
  }
  t.tuned = true;
  return t;
}

RecipeOutcome run(const FrictionDriveDesignSpec& spec, const std::optional<emit::GainSet>& given, bool closed_loop) {
  RecipeOutcome out;
  const models::FrictionDriveParameters p = friction_drive_parameters(spec);
  emit::Report& rep = out.report;
  std::vector<Cert> certs;
  const bool robust = spec.law == runtime::FrictionDriveLaw::robust;

  // Gains: given (verify), from the design, or tuned where the design leaves them free.
  Tuning tuning;
  double kp = spec.kp.value_or(0.0), ki = spec.ki.value_or(0.0);
  if (robust && (!spec.kp || !spec.ki)) {
    tuning = tune(spec);
    kp = tuning.kp;
    ki = tuning.ki;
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
  if (tuning.tuned) {
    rep.notes.push_back("Tuned (kP, kI) = (" + num(tuning.kp) + ", " + num(tuning.ki) + ") on a " +
                        std::to_string(kTuningGrid) + "-point log grid in [" + num(spec.tuning_min) + ", " +
                        num(spec.tuning_max) + "] (" + std::to_string(tuning.evaluations) +
                        " evaluations): worst sampled decay " + num(tuning.decay / g.ts) + " 1/s over kappa.");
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

RecipeOutcome design_friction_drive(const FrictionDriveDesignSpec& spec) { return run(spec, std::nullopt, true); }

RecipeOutcome choose_friction_drive_gains(const FrictionDriveDesignSpec& spec) { return run(spec, std::nullopt, false); }

RecipeOutcome verify_friction_drive(const FrictionDriveDesignSpec& spec, const emit::GainSet& gains) {
  if (gains.controller != "friction_drive" || gains.recipe != "friction_drive") {
    throw std::invalid_argument("gain set: expected controller friction_drive of recipe friction_drive, got " +
                                gains.controller + " / " + gains.recipe);
  }
  return run(spec, gains, true);
}

}  // namespace smc::synth::recipes
