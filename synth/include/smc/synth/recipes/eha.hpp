#pragma once
// The EHA recipe (seed 001, Wang, Habibi, Burton, Sampson, ACC 2006): from a design file to
// a validated gain set for Misawa's discrete sliding-mode controller (runtime/discrete_smc.hpp).
//
// Steps (docs/recipes/eha.md):
//  1. Design model: the forward-difference model (12)-(13) of (11) at Ts, linearised at rest
//     (the sign(ẋ) terms left to the switching gain); or a zero-order hold for comparison.
//  2. LQ sliding surface from the design file's weight Q (synth/riccati/lq_surface.hpp):
//     the discrete-time optimum; the paper's printed (33)-(34) variant is always computed
//     alongside and shown (its sliding eigenvalues), and refused if selected.
//  3. β from the uncertainty set: the input gain b ∝ A Dp βe / M of the box gives
//     Δb ∈ [Δb_min, Δb_max]; the smallest covering β is max(Δb_max, 1/Δb_min). The law
//     needs β < √3: a set whose range no admissible β covers is refused, with the reason
//     (the paper's full ±20 % box of Case III needs β ≈ 2.34).
//  4. Σ ≥ |d(k)|, the per-sample error of S the controller must absorb: the disturbance
//     bound (Ts C Wmax), the drift uncertainty of the box over the operating envelope, the
//     Coulomb jump and the forward-difference error of the drift (docs/recipes/eha.md);
//     K = Σ + 2ε; φ from (39). Certificates: Schur sliding dynamics, β < √3, the Δb range
//     covered, the boundary layer invariant (γ = 1, or the second term of (39) covering the
//     worst case), Σ at least the estimate, and the runtime's own gain check.
//  5. Verification: every scenario on its evaluation plant (P1 = (11), P2 = stick-slip),
//     the SPC baseline side by side, the box's vertices and random samples (Case III); the
//     report plots position vs reference, error, command, S with ±φ, friction force.
//  Gains are emitted only if every certificate holds and every requirement is met.
//  With a [tuning] table (docs/tuning.md), the diagonal of Q, ε, β_margin (or a fixed β) and
//  γ are first tuned against an objective of the scenario metrics, the certificates of steps
//  2–4 and the requirements being hard constraints; steps 1–5 then run on the tuned values.
#include <Eigen/Dense>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smc/models/eha/parameters.hpp"
#include "smc/models/eha/uncertainty.hpp"
#include "smc/runtime/discrete_smc.hpp"
#include "smc/runtime/scheduled_proportional.hpp"
#include "smc/synth/emit/gain_set.hpp"
#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/recipes/tuning.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/requirement.hpp"

namespace smc::synth::recipes {

/// The uncertainty set of the design (models/eha/uncertainty.hpp: the box of relative
/// parameter deviations and the disturbance bound Wmax) and how it is sampled.
struct EhaUncertaintyBox {
  /// Default: the nominal plant, no disturbance (the design file states what it wants).
  models::EhaUncertaintySet set = nominal_set();
  int random_samples = 0;     ///< random parameter vectors simulated besides the vertices
  std::uint64_t seed = 1;     ///< their seed
  bool vertices = false;      ///< simulate every vertex of the box (first scenario)
  static models::EhaUncertaintySet nominal_set();
};

struct EhaScenarioSpec {
  std::string name;
  std::string description;
  std::string plant = "P1";                    ///< "P1" (paper's (11)) or "P2" (stick-slip)
  double duration = 0.0;                       ///< [s]
  std::vector<std::pair<double, double>> steps;  ///< (time [s], position [m]) moves, first at 0
  double sine_amplitude = 0.0;                 ///< [m] sinusoidal reference (Case II)
  double sine_frequency = 0.0;                 ///< [Hz]
  double disturbance_amplitude = 0.0;          ///< [m/s³ on P1, m/s² on P2] sine on the top state
  double disturbance_frequency = 0.0;          ///< [Hz]
  std::map<std::string, double> overrides;     ///< plant overrides (verify::EhaPlantBase keys)
  bool baseline = true;                        ///< also run the SPC baseline
  bool has_checks = false;                     ///< `checks` given: they replace the global ones
  std::vector<verify::Requirement> checks;
};

struct EhaDesignSpec {
  std::string path;
  std::string design_sha256;
  std::string name;
  std::string parameter_set = "seed-001";
  std::map<std::string, double> plant_overrides;
  double sample_period = 1e-3;  ///< Ts [s]
  // surface
  Eigen::Matrix3d Q = Eigen::Matrix3d::Identity();
  std::string surface_variant = "discrete";  ///< "discrete" or "paper"
  std::string discretization = "euler";      ///< "euler" (the paper's (12)) or "zoh"
  // controller
  std::optional<double> beta;    ///< given (checked) or chosen from the box
  double beta_margin = 1.0;      ///< chosen β = beta_margin × the covering β (≥ 1)
  double epsilon = 0.05;         ///< ε [m/s²]
  double gamma = 1.0;            ///< layer factor (1 = invariant layer)
  double u_max = 1000.0;         ///< pump speed limit [rad/s] (assumed)
  std::optional<double> sigma;   ///< Σ given (checked against the estimate) or the estimate
  bool exact_input_gain = true;  ///< g of the chain of integrators (else Ts b̂3)
  double max_velocity = 0.05;    ///< operating envelope |ẋ| ≤ … [m/s] for the Σ estimate
  double max_acceleration = 5.0;  ///< |ẍ| ≤ … [m/s²]
  // uncertainty
  EhaUncertaintyBox uncertainty;
  // verification
  std::vector<verify::Requirement> requirements;
  double settling_band = 5e-5;  ///< [m]
  std::vector<EhaScenarioSpec> scenarios;
  std::optional<runtime::ScheduledProportionalGains> spc;  ///< baseline (never emitted)
  std::optional<runtime::ScheduledProportionalGains> spc_case2;  ///< the ×100 variant (reported)
  // robustness campaign ([campaign], recipes/campaign.hpp)
  CampaignSpec campaign;
  // gain tuning ([tuning], recipes/tuning.hpp): design values by name, see eha_tunable()
  TuningSpec tuning;
};

/// Reads and validates a design file (recipe = "eha"). Throws std::invalid_argument
/// ("file:line:col: key: …") for any usage error, including unknown keys.
EhaDesignSpec read_eha_design(const std::string& path);

/// The plant parameters of the design with `overrides` on top of [plant.overrides].
models::EhaParameters eha_plant_parameters(const EhaDesignSpec& spec,
                                           const std::map<std::string, double>& overrides = {});

/// The per-sample error bound Σ of S for the design (step 4), with its parts.
struct EhaSigmaEstimate {
  double disturbance = 0.0;    ///< Ts (c1 W1 + c2 W2 + W3), Wmax of the uncertainty set
  double drift = 0.0;          ///< Ts max |C (f − f̂)| over the box and the envelope
  double coulomb_jump = 0.0;   ///< 2 Ts βe CT a3/(M V0) (sign(ẋ) flipping inside a sample)
  double discretization = 0.0; ///< (Ts²/2) max |C J_f f| over the envelope (forward difference)
  double total() const { return disturbance + drift + coulomb_jump + discretization; }
};
EhaSigmaEstimate estimate_eha_sigma(const EhaDesignSpec& spec, double c1, double c2);

/// The design values [tuning] may free: "surface.Q11", "surface.Q22", "surface.Q33" (the
/// diagonal of the LQ weight Q, > 0), "controller.epsilon" [m/s²], "controller.beta_margin"
/// (in [1, 1.5]), "controller.gamma" (in (0, 1]) and "controller.beta" (only when β is fixed
/// in [controller]; in [1, √3)).
const std::vector<std::string>& eha_tunable();
/// Reads / sets one of them (throws std::invalid_argument for another name or an
/// inadmissible value).
double eha_design_value(const EhaDesignSpec& spec, const std::string& name);
void set_eha_design_value(EhaDesignSpec& spec, const std::string& name, double value);
/// The [tuning] search (recipes/tuning.hpp) and the spec with the tuned values.
struct EhaTuning {
  tune::TuningResult result;
  EhaDesignSpec tuned;
};
EhaTuning tune_eha(const EhaDesignSpec& spec);

/// Runs the recipe (steps 1–5 of the header; with a [tuning] table, on the tuned values, and
/// failing with "tuning: no feasible point (…)" when the search finds none).
RecipeOutcome design_eha(const EhaDesignSpec& spec);
/// Steps 1–4 only (what `synth simulate` runs without a gain file). Never emitted as such.
RecipeOutcome choose_eha_gains(const EhaDesignSpec& spec);
/// Re-checks a discrete_smc / eha gain set against the design (as `synth verify` does).
RecipeOutcome verify_eha(const EhaDesignSpec& spec, const emit::GainSet& gains);
/// One closed-loop run of the named scenario with the gains (on the scenario's plant).
verify::SimulationResult simulate_eha(const EhaDesignSpec& spec, const emit::GainSet& gains,
                                      const std::string& scenario,
    const std::map<std::string, double>& parameters = {});
/// The runtime gains of a discrete_smc gain set (throws std::invalid_argument naming a missing one).
runtime::DiscreteSmcGains eha_smc_gains(const emit::GainSet& gains);

/// The campaign sample of `scenario` with the gains (recipes/campaign.hpp): thread-safe; `spec`
/// must outlive the evaluator. Throws std::invalid_argument for an unknown scenario.
verify::SampleEvaluator eha_sample_evaluator(const EhaDesignSpec& spec, const emit::GainSet& gains,
                                               const std::string& scenario);

}  // namespace smc::synth::recipes
