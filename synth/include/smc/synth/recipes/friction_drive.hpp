#pragma once
// The friction-drive recipe (seed 002, C. Canudas de Wit, "Control of friction-driven
// systems"): from a design file to a validated gain set for the runtime's speed laws
// (runtime/friction_drive_control.hpp).
//
// Steps (docs/recipes/friction_drive.md):
//  1. Gain conditions of the theorems: k > 0 (Thm 1, Thm 2), kP ≥ 0 and kI > 0 for (31)-(33);
//     the law matches the plant variant (kinematic law ⇔ master speed is the input).
//  2. The disturbance regime of the bound |τ| ≤ τ̄ (models/friction_drive/disturbance_regime.hpp):
//     recovering (τ̄ < r F_C) passes; bistable (r F_C ≤ τ̄ < r F_S) is said so and passes only if
//     requirements.recover_from_slip = false; no equilibrium (τ̄ ≥ r F_S) is refused with the
//     reason. A disturbance the law cannot reject is refused too: the master–slave P law of
//     Thm 2 settles at ω = ω_d + ρ² τ / (r² k) (predicted and reported).
//  3. Stick linearisation: at the stick equilibrium (ṽ = 0, z = τ/r) LuGre acts as
//     ż = σ0 κ ṽ with κ = 1 ∓ z/F_S on the two sides of ṽ = 0. The closed loop must be
//     Hurwitz for every κ in [1 − τ̄/(r F_S), 1 + τ̄/(r F_S)] (a grid), and its sampled version
//     (zero-order hold at Ts, the runtime's forward-Euler integral) Schur. Omitted kP/kI of
//     the robust law are tuned (tune_friction_drive_stick): the worst-case over κ quadratic
//     cost of the sampled loop after a step of the bound torque is minimised by Ipopt
//     (tune/smooth_nlp.hpp) under smooth Lyapunov Schur-margin constraints, started from the
//     best point of a coarse log grid (also the fallback, reported as such).
//  4. Verification: every scenario on the evaluation plant (stiff LuGre contact, TR-BDF2),
//     the Lyapunov functions of Thm 1/2 checked non-increasing where they apply, the laws of
//     Thm 1 and Thm 2 side by side on the ideal case, and the regime study: each torque of
//     [regimes].torques predicted and simulated from rest and after a kick; a simulation that
//     contradicts the prediction is a failure.
//  Gains are emitted only if every certificate holds and every requirement is met.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smc/models/friction_drive/parameters.hpp"
#include "smc/runtime/friction_drive_control.hpp"
#include "smc/synth/emit/gain_set.hpp"
#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/recipes/tuning.hpp"
#include "smc/synth/tune/smooth_nlp.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/requirement.hpp"

namespace smc::synth::recipes {

struct FrictionDriveScenarioSpec {
  std::string name;
  std::string description;
  double duration = 0.0;                   ///< [s]
  double desired_speed = 2.0;              ///< ω_d [rad/s]
  double torque = 0.0;                     ///< constant slave disturbance τ [N m]
  std::optional<double> kick_time;         ///< a torque pulse (the bistability probe) [s]
  double kick_duration = 0.5;              ///< [s]
  double kick_torque = 5.0;                ///< added torque during the pulse [N m]
  std::map<std::string, double> overrides; ///< plant overrides (verify::FrictionDrivePlantBase keys)
  bool has_checks = false;
  std::vector<verify::Requirement> checks;
};

struct FrictionDriveDesignSpec {
  std::string path;
  std::string design_sha256;
  std::string name;
  std::string parameter_set = "seed-002";
  std::map<std::string, double> plant_overrides;
  // controller
  runtime::FrictionDriveLaw law = runtime::FrictionDriveLaw::robust;
  double k = 0.1;
  std::optional<double> kp;  ///< robust law: given (checked) or tuned
  std::optional<double> ki;  ///< robust law: given (checked) or tuned; kinematic: optional
  double sample_period = 1e-3;  ///< Ts [s]
  double u_max = 20.0;          ///< [N m] (torque laws) or [rad/s] (kinematic)
  double tuning_min = 0.01;     ///< log grid of the tuned kP, kI
  double tuning_max = 10.0;
  // disturbance
  double torque_bound = 0.0;    ///< τ̄ [N m]
  // requirements
  bool recover_from_slip = true;
  double settling_band = 1e-3;  ///< |ω − ω_d| band [rad/s]
  std::vector<verify::Requirement> requirements;
  double lyapunov_tolerance = 1e-6;  ///< relative rise of V allowed (sampling)
  // verification
  std::vector<FrictionDriveScenarioSpec> scenarios;
  std::vector<double> regime_torques;  ///< the regime study (robust law); empty = none
  double regime_duration = 80.0;       ///< [s] each run of the study; the kick at half of it
  bool compare_laws = true;            ///< Thm 1 and Thm 2 laws on the first scenario without τ
  double integrator_tolerance = 1e-6;  ///< relative tolerance of TR-BDF2
  // robustness campaign ([campaign], recipes/campaign.hpp)
  CampaignSpec campaign;
  // gain tuning ([tuning], recipes/tuning.hpp): design values by name, see friction_drive_tunable()
  TuningSpec tuning;
};

/// Reads and validates a design file (recipe = "friction_drive"). Throws
/// std::invalid_argument ("file:line:col: key: …") for any usage error, including unknown keys.
FrictionDriveDesignSpec read_friction_drive_design(const std::string& path);

/// The plant parameters of the design with `overrides` on top of [plant.overrides].
models::FrictionDriveParameters friction_drive_parameters(const FrictionDriveDesignSpec& spec,
                                                          const std::map<std::string, double>& overrides = {});

/// The stick linearisation of step 3 for a gain set: the worst decay rates over κ.
struct FrictionDriveStickAnalysis {
  double continuous_decay = 0.0;   ///< min over κ of −max Re λ (> 0: Hurwitz)
  double sampled_radius = 0.0;     ///< max over κ of the spectral radius of the sampled loop (< 1: Schur)
  double kappa_min = 1.0, kappa_max = 1.0;
  double sampled_decay() const;    ///< −ln(radius), per sample (−inf if not Schur)
};
FrictionDriveStickAnalysis analyse_friction_drive_stick(const FrictionDriveDesignSpec& spec,
                                                        const runtime::FrictionDriveGains& gains);

/// The quadratic cost of step 3's tuning for a gain set: the ZOH-sampled stick loop at contact
/// gain κ, x(k+1) = A_κ x(k), from the deviation x0_κ a step of the bound torque τ̄ (1 N m if
/// τ̄ = 0) causes, costs J_κ = Ts Σ_k (e_k² + (ρ/r)² e1_k²) = Ts x0ᵀ P x0 with
/// A_κᵀ P A_κ − P + CᵀC = 0 (discrete Lyapunov equation; smooth in the gains where A_κ is
/// Schur). Returns max over the κ grid of J_κ [(rad/s)² s], +inf where some A_κ is not Schur.
double friction_drive_stick_cost(const FrictionDriveDesignSpec& spec, const runtime::FrictionDriveGains& gains);

/// Step 3's tuning of the omitted robust gains (kP and/or kI) on log10 coordinates:
///   minimise max_κ J_κ  s.t.  log10 tr P̄_κ ≤ 6 for every κ, tuning_min ≤ kP, kI ≤ tuning_max,
/// where P̄_κ solves (A_κ/r̄)ᵀ P̄ (A_κ/r̄) − P̄ + I = 0: finite and ≻ 0 iff A_κ/r̄ is Schur, and then
/// ‖A_κ^k‖₂ ≤ √(tr P̄) r̄^k (a transient bound). r̄ = exp(−λ/2 Ts) keeps at least half the worst
/// sampled decay λ of the grid start. The max over κ is an epigraph variable (smooth).
struct FrictionDriveStickTuning {
  bool free_kp = false, free_ki = false;
  double grid_kp = 0.0, grid_ki = 0.0;   ///< the coarse grid's best feasible point (the start)
  double grid_cost = 0.0;                ///< its max_κ J_κ
  int grid_evaluations = 0;
  double margin_radius = 1.0;            ///< r̄
  tune::SmoothResult ipopt;              ///< the Ipopt run (x = log10 of the free gains, then t)
  bool used_ipopt = false;               ///< false: fell back to the grid point (`reason`)
  std::string reason;
  double kp = 0.0, ki = 0.0, cost = 0.0;  ///< the chosen gains and their max_κ J_κ
};
FrictionDriveStickTuning tune_friction_drive_stick(const FrictionDriveDesignSpec& spec);

/// The design values [tuning] may free: "controller.k", "controller.kp", "controller.ki"
/// (the robust law's kp/ki must be given in [controller]: they are the start).
const std::vector<std::string>& friction_drive_tunable();
/// Reads / sets one of them (throws std::invalid_argument for another name).
double friction_drive_design_value(const FrictionDriveDesignSpec& spec, const std::string& name);
void set_friction_drive_design_value(FrictionDriveDesignSpec& spec, const std::string& name, double value);
/// The [tuning] search (recipes/tuning.hpp) and the spec with the tuned values.
struct FrictionDriveTuning {
  tune::TuningResult result;
  FrictionDriveDesignSpec tuned;
};
FrictionDriveTuning tune_friction_drive(const FrictionDriveDesignSpec& spec);

/// Runs the recipe (steps 1–4 of the header; with a [tuning] table, on the tuned values).
RecipeOutcome design_friction_drive(const FrictionDriveDesignSpec& spec);
/// Steps 1–3 only (what `synth simulate` runs without a gain file). Never emitted as such.
RecipeOutcome choose_friction_drive_gains(const FrictionDriveDesignSpec& spec);
/// Re-checks a friction_drive gain set against the design (as `synth verify` does).
RecipeOutcome verify_friction_drive(const FrictionDriveDesignSpec& spec, const emit::GainSet& gains);
/// One closed-loop run of the named scenario with the gains, and a campaign sample's
/// parameters (recipes/campaign.hpp; e.g. a worst.json) applied if given.
verify::SimulationResult simulate_friction_drive(const FrictionDriveDesignSpec& spec, const emit::GainSet& gains,
                                                 const std::string& scenario,
    const std::map<std::string, double>& parameters = {});
/// The runtime gains of a friction_drive gain set (throws std::invalid_argument naming a missing one).
runtime::FrictionDriveGains friction_drive_gains(const emit::GainSet& gains);

/// The campaign sample of `scenario` with the gains (recipes/campaign.hpp): thread-safe; `spec`
/// must outlive the evaluator. Throws std::invalid_argument for an unknown scenario.
verify::SampleEvaluator friction_drive_sample_evaluator(const FrictionDriveDesignSpec& spec, const emit::GainSet& gains,
                                               const std::string& scenario);

}  // namespace smc::synth::recipes
