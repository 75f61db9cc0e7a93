#pragma once
// The electropneumatic recipe (seed 004: Ayadi et al., Mech. Syst. Signal Process. 109 (2018),
// MIMO position/pressure control of a double-acting cylinder with two servo-distributors):
// from a design file to a validated gain set for the classic MIMO SMC or the adaptive SMC with
// moving surface (runtime/electropneumatic_smc.hpp).
//
// Steps (docs/recipes/electropneumatic.md):
//  1. Identification: the degree-5 affine flow model q = φ(p) + ψ(p, sign u) u (41) fitted by
//     least squares to the evaluation valve's static characteristic (synth/identification);
//     max relative error (to full-scale flow) over the operating band ≤ the tolerance, ψ > 0.
//  2. Surface s1 = c1 e + c2 ė + ë from requested poles (c1 = p1 p2, c2 = −(p1 + p2)),
//     s2 = p_P − p_Pd; Hurwitz, and for the ASMC Hurwitz over the whole projection box.
//  3. Envelope: along every scenario's reference (nominal plant, e = 0): the chamber pressures
//     (p_N from the force balance with friction), the feed-forward flows and openings, G(x)
//     and its determinant, the flow-model error at those points.
//  4. Disturbance bounds of the two channels (5): D1 = c2 F_S/M (the controller's a has no
//     friction; with the ASMC c2 → c2_max) + the flow errors through G, + the force bound;
//     D2 = (k r T/V_P) |δq_P|. η_i given (checked η_i > D_i, (6)) or margin × D_i.
//  5. Checks: G invertible along the envelope (P_E < p < P_S, ψ > 0, det G > 0); feed-forward
//     openings within u_max; the projection bounds contain the initial parameters.
//  6. Verification: every scenario with the designed law and, for comparison, the other law
//     (chattering index, position and pressure errors, adapted parameters), the projection
//     bounds along the run, det G along the trajectory, and the Lyapunov function (24).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smc/models/electropneumatic/parameters.hpp"
#include "smc/runtime/electropneumatic_smc.hpp"
#include "smc/synth/emit/gain_set.hpp"
#include "smc/synth/identification/flow_model_fit.hpp"
#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/recipes/tuning.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/electropneumatic_controllers.hpp"
#include "smc/verify/requirement.hpp"

namespace smc::synth::recipes {

struct PneumaticScenarioSpec {
  std::string name;
  std::string description;
  double duration = 10.0;              ///< [s]
  verify::PneumaticTarget target;      ///< raw references and their lag bandwidths
  double settle_time = 5.0;            ///< [s] metrics exclude t < settle_time (adaptation, reaching)
  double disturbance_force = 0.0;      ///< constant external force on the load [N]
  double pressure_noise = 0.0;         ///< σ of the pressure sensors' noise [Pa] (0: none)
  std::uint64_t seed = 1;
  std::map<std::string, double> overrides;  ///< plant overrides (e.g. opening_exponent = 1.3)
  std::string parameter_set;           ///< "" = the design's
  bool compare = true;                 ///< also run the other law
  bool has_checks = false;
  std::vector<verify::Requirement> checks;
};

struct PneumaticDesignSpec {
  std::string path;
  std::string design_sha256;
  std::string name;
  std::string parameter_set = "seed-004";
  std::map<std::string, double> plant_overrides;
  // identification
  FlowFitOptions fit;
  double fit_tolerance = 0.1;          ///< max relative error over the operating band
  // surface
  std::pair<double, double> poles{-20.0, -20.0};
  // controller
  runtime::PneumaticLaw law = runtime::PneumaticLaw::adaptive_smc;
  double sample_period = 1e-3;
  double u_max = 1.0;
  std::optional<double> eta1, eta2;    ///< given (checked) or margin × D_i
  double eta_margin = 1.2;
  double layer1 = 0.0, layer2 = 0.0;   ///< classic SMC boundary layers (0: sign, the paper's)
  double psi_floor = 0.05;             ///< ψ floor as a fraction of ψ_fill at the band centre
  // adaptation (ASMC)
  double kp1 = 10.0, kd1 = 0.1, kp2 = 50.0, kd2 = 0.0;
  double gamma_kp1 = 100.0, gamma_kd1 = 0.01, gamma_kp2 = 1e-6, gamma_kd2 = 0.0;
  double theta_bound1 = 300.0, theta_bound2 = 200.0;
  double gamma_c1 = 1e5, gamma_c2 = 0.0;
  std::pair<double, double> c1_range{100.0, 2500.0}, c2_range{20.0, 80.0};
  double sdot_filter = 5e-3;
  // uncertainty
  double disturbance_bound = 0.0;      ///< external force bound [N]
  // requirements
  std::vector<verify::Requirement> requirements;
  double lyapunov_tolerance = 0.05;    ///< allowed increase of (24) net of the disturbance, × max V
  // verification
  std::vector<PneumaticScenarioSpec> scenarios;
  // robustness campaign ([campaign], recipes/campaign.hpp)
  CampaignSpec campaign;
  // gain tuning ([tuning], recipes/tuning.hpp): design values by name, see pneumatic_tunable()
  TuningSpec tuning;
};

/// Reads and validates a design file (recipe = "electropneumatic"). Throws
/// std::invalid_argument ("file:line:col: key: …") for any usage error, including unknown keys.
PneumaticDesignSpec read_electropneumatic_design(const std::string& path);

/// The plant parameters of the design with `overrides` on top of [plant.overrides].
models::ElectropneumaticParameters electropneumatic_parameters(const PneumaticDesignSpec& spec,
                                                               const std::map<std::string, double>& overrides = {},
                                                               const std::string& parameter_set = "");

/// The design values [tuning] may free: "surface.pole" (both poles, < 0), "controller.eta1",
/// "controller.eta2", "adaptation.<gamma_kp1|gamma_kd1|gamma_kp2|theta_bound1|theta_bound2|
/// gamma_c1|gamma_c2|sdot_filter>".
const std::vector<std::string>& pneumatic_tunable();
/// Reads / sets one of them (throws std::invalid_argument for another name).
double pneumatic_design_value(const PneumaticDesignSpec& spec, const std::string& name);
void set_pneumatic_design_value(PneumaticDesignSpec& spec, const std::string& name, double value);
/// The [tuning] search (recipes/tuning.hpp) and the spec with the tuned values.
struct PneumaticTuning {
  tune::TuningResult result;
  PneumaticDesignSpec tuned;
};
PneumaticTuning tune_electropneumatic(const PneumaticDesignSpec& spec);

/// Runs the recipe (steps 1–6 of the header; with a [tuning] table, on the tuned values).
RecipeOutcome design_electropneumatic(const PneumaticDesignSpec& spec);
/// Steps 1–5 only (what `synth simulate` runs without a gain file). Never emitted as such.
RecipeOutcome choose_electropneumatic_gains(const PneumaticDesignSpec& spec);
/// Re-checks an electropneumatic gain set against the design (as `synth verify` does).
RecipeOutcome verify_electropneumatic(const PneumaticDesignSpec& spec, const emit::GainSet& gains);
/// One closed-loop run of the named scenario with the gains, and a campaign sample's
/// parameters (recipes/campaign.hpp; e.g. a worst.json) applied if given.
verify::SimulationResult simulate_electropneumatic(const PneumaticDesignSpec& spec, const emit::GainSet& gains,
                                                   const std::string& scenario,
    const std::map<std::string, double>& parameters = {});
/// The runtime gains of an electropneumatic gain set (throws std::invalid_argument naming a missing one).
runtime::ElectropneumaticSmcGains electropneumatic_gains(const emit::GainSet& gains);

/// The campaign sample of `scenario` with the gains (recipes/campaign.hpp): thread-safe; `spec`
/// must outlive the evaluator. Throws std::invalid_argument for an unknown scenario.
verify::SampleEvaluator electropneumatic_sample_evaluator(const PneumaticDesignSpec& spec, const emit::GainSet& gains,
                                               const std::string& scenario);

}  // namespace smc::synth::recipes
