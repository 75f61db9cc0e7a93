#pragma once
// The hydraulic-exciter recipe (seed 003: Flayyih, Hamzah, Hassan 2020, road simulator):
// from a design file to a validated gain set for ISMC + nonstandard backstepping
// (runtime/ismc_backstepping.hpp).
//
// Steps (docs/recipes/hydraulic_exciter.md):
//  1. n1, n2 of the nominal error dynamics ë + n2 ė + n1 e = 0 from requested closed-loop
//     poles, or from an LQ weight (the CARE of the double integrator, solved by SB02OD).
//  2. The operating envelope: the scenarios' reference profiles (xr … x⁗r), the ideal force
//     u_n = m(g + ẍr) + c ẋr and its rates, the chamber volumes along the stroke.
//  3. ρ from the uncertainty box (m, c, β, A relative half-widths; a disturbance force bound):
//     ṡ = a1 u_s + δ with δ = (κ − 1) a1 u + (a2 − a2') x2 + D/m' + κ a1 ee, κ = A' m/(A m'),
//     so ρ (1 − |κ − 1|) > |κ − 1| U_n + (|Δa2| V + D/m')/a1 + κ φ0 (|ee| ≤ φ0); ρ = margin × that.
//  4. K0 from the force-rate perturbation d = Ḟ_meas − (−a3 x2 + a4 uh) of the box:
//     |d| ≤ |β'A'/(βA) − 1| a3 |ẋ| + |β'/β − 1| (a3 |ẋ| + |u̇|) + the leakage rate + the
//     differentiator's error bound, maximised along the envelope; K0 = k0 + margin × d̄.
//  5. Differentiator: the paper's atan SMD bound τ sup|ü| + sup|ü|/(α γ cos²(h/α)) with
//     h = sup|u̇| < απ/2, or Levant's L > sup|ü| (L = margin × sup|ü| when not given).
//  6. Checks: Hurwitz error dynamics; the sampled layers (a1 ρ/φ)·Ts < 1 and
//     (k_e + K0/φ0)·Ts < 1; the valve lag τv k_e ≤ 0.2; the s-layer loop (gain a1 ρ/φ)
//     slower than the valve by `bandwidth_separation` (2: with φ = 5 mm/s
//     and ρ from a ±10 % box the loops interact and s oscillates); the feed-forward valve opening along
//     the profiles within u_max (saturation voids the ISMC guarantee); the chamber volumes
//     stay positive along the stroke.
//  7. Verification: every scenario on the evaluation plant (valve lag, leakage, flow law),
//     the conventional SMC with the same gains for the reaching-phase comparison, both
//     differentiators side by side, the box's vertices. Emission only if everything holds.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smc/models/hydraulic_exciter/parameters.hpp"
#include "smc/models/hydraulic_exciter/road_profile.hpp"
#include "smc/runtime/ismc_backstepping.hpp"
#include "smc/synth/emit/gain_set.hpp"
#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/recipes/tuning.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/requirement.hpp"

namespace smc::synth::recipes {

struct ExciterScenarioSpec {
  std::string name;
  std::string description;
  std::string profile = "bump";  ///< "bump", "paper_random" or "iso8608"
  double duration = 0.0;         ///< [s]
  double amplitude = 0.0;        ///< bump d0 / paper_random a [m] (0: the paper's)
  char road_class = 'B';         ///< iso8608
  double speed = 20.0;           ///< iso8608 [m/s]
  std::uint64_t seed = 1;        ///< iso8608
  double band_min = 0.5, band_max = 10.0;  ///< iso8608 [Hz]
  double initial_offset = 0.0;   ///< z(0) − xr(0) [m]
  double disturbance_force = 0.0;  ///< constant external force [N]
  std::map<std::string, double> overrides;
  bool compare_conventional = false;  ///< also run the conventional SMC (reaching phase)
  bool has_checks = false;
  std::vector<verify::Requirement> checks;
  models::RoadProfile make_profile() const;
};

struct ExciterDesignSpec {
  std::string path;
  std::string design_sha256;
  std::string name;
  std::string parameter_set = "seed-003";
  std::map<std::string, double> plant_overrides;
  // surface
  std::optional<std::pair<double, double>> poles;  ///< requested real poles (< 0)
  std::optional<std::pair<double, double>> lq_weights;  ///< (q1, q2) with lq_r
  double lq_r = 1.0;
  std::optional<double> conventional_slope;  ///< λ of the comparison surface (default n2/2)
  // controller
  double sample_period = 1e-4;
  double u_max = 1.0;
  double phi = 5e-3;               ///< [m/s]
  std::optional<double> rho;       ///< given (checked) or from the box
  double rho_margin = 1.2;
  double k_e = 200.0;              ///< [1/s]
  double k0 = 1e4;                 ///< base of K0 [N/s]
  std::optional<double> k0_total;  ///< K0 given (checked) or k0 + margin × d̄
  double phi0 = 300.0;             ///< [N]
  double k0_margin = 1.2;
  runtime::ExciterDifferentiator differentiator = runtime::ExciterDifferentiator::atan_smd;
  double alpha = 3e4, gamma = 0.05, tau_d = 2e-3;
  std::optional<double> levant_l;
  double levant_margin = 2.0;
  // uncertainty (relative half-widths) and disturbance
  double mass_uncertainty = 0.0, damping_uncertainty = 0.0, bulk_modulus_uncertainty = 0.0, area_uncertainty = 0.0;
  double disturbance_bound = 0.0;  ///< [N]
  bool vertices = false;           ///< simulate the box's vertices (first scenario)
  // requirements
  std::vector<verify::Requirement> requirements;
  double transient_window = 0.1;   ///< [s] around profile breakpoints excluded from force-error metrics
  double valve_lag_ratio_max = 0.2;  ///< τv k_e ≤ this
  double bandwidth_separation = 2.0;  ///< a1 ρ/φ × this ≤ 1/τv
  // verification
  std::vector<ExciterScenarioSpec> scenarios;
  // robustness campaign ([campaign], recipes/campaign.hpp)
  CampaignSpec campaign;
  // gain tuning ([tuning], recipes/tuning.hpp): design values by name, see exciter_tunable()
  TuningSpec tuning;
};

/// Reads and validates a design file (recipe = "hydraulic_exciter"). Throws
/// std::invalid_argument ("file:line:col: key: …") for any usage error, including unknown keys.
ExciterDesignSpec read_hydraulic_exciter_design(const std::string& path);

/// The plant parameters of the design with `overrides` on top of [plant.overrides].
models::HydraulicExciterParameters hydraulic_exciter_parameters(const ExciterDesignSpec& spec,
                                                                const std::map<std::string, double>& overrides = {});

/// The design values [tuning] may free: "surface.pole" (both poles, < 0), "controller.phi",
/// "controller.rho_margin", "controller.k_e", "controller.k0", "controller.phi0".
const std::vector<std::string>& exciter_tunable();
double exciter_design_value(const ExciterDesignSpec& spec, const std::string& name);
void set_exciter_design_value(ExciterDesignSpec& spec, const std::string& name, double value);
/// The [tuning] search and the spec with the tuned values.
std::pair<tune::TuningResult, ExciterDesignSpec> tune_hydraulic_exciter(const ExciterDesignSpec& spec);

/// Runs the recipe (steps 1–7 of the header; with a [tuning] table, on the tuned values).
RecipeOutcome design_hydraulic_exciter(const ExciterDesignSpec& spec);
/// Steps 1–6 only (what `synth simulate` runs without a gain file). Never emitted as such.
RecipeOutcome choose_hydraulic_exciter_gains(const ExciterDesignSpec& spec);
/// Re-checks an ismc_backstepping gain set against the design (as `synth verify` does).
RecipeOutcome verify_hydraulic_exciter(const ExciterDesignSpec& spec, const emit::GainSet& gains);
/// One closed-loop run of the named scenario with the gains, and a campaign sample's
/// parameters (recipes/campaign.hpp; e.g. a worst.json) applied if given.
verify::SimulationResult simulate_hydraulic_exciter(const ExciterDesignSpec& spec, const emit::GainSet& gains,
                                                    const std::string& scenario,
    const std::map<std::string, double>& parameters = {});
/// The runtime gains of an ismc_backstepping gain set (throws std::invalid_argument naming a missing one).
runtime::IsmcBacksteppingGains hydraulic_exciter_gains(const emit::GainSet& gains);

/// The campaign sample of `scenario` with the gains (recipes/campaign.hpp): thread-safe; `spec`
/// must outlive the evaluator. Throws std::invalid_argument for an unknown scenario.
verify::SampleEvaluator hydraulic_exciter_sample_evaluator(const ExciterDesignSpec& spec, const emit::GainSet& gains,
                                               const std::string& scenario);

}  // namespace smc::synth::recipes
