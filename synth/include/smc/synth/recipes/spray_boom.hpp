#pragma once
// The spray-boom recipe (seed 000): from a design file to a validated gain set for the
// delay-compensating sliding-mode controller (runtime/delay_smc.hpp).
//
// Steps (docs/recipes/spray_boom.md):
//  1. Bounds on the observer gain E, on the sliding surface, for the plant's delay class
//     (the seed's delay switches with the direction of motion: a time-varying-delay
//     certificate is required; constant-delay bounds are shown but do not certify it):
//     analytic (π/(2h) constant, 3/2 theorem any variation) and the LMI ladder.
//  2. The same with the measurement lag: the angle is read through the pressure, so the
//     accumulator and duct dynamics (linearised from the evaluation model at the operating
//     point) sit between x1(t−h) and the predictor (delay/lagged_observer.hpp).
//  3. ĥ: given, or h_max + the lag's mean delay; then the predictor condition E ĥ < π/2
//     and the linear loop with ĥ ≠ h (delay/predictor_loop.hpp).
//  4. E = gain_margin × the smallest bound valid for the plant (unless E is fixed, in
//     which case it is checked); reaching gains a, m1 and the dead-zone levels c0, c1
//     (c1 must not be below the plant's stiction voltage); Theorem 4's ultimate bound.
//  5. Verification: every scenario simulated on the evaluation model
//     (verify/spray_boom_plant.hpp) with requirement margins, the PID baseline, and the
//     E-boundary of the evaluation model found by simulation.
//  Gains are emitted only if every certificate holds and every requirement is met.
//  With a [tuning] table (docs/tuning.md), gain_margin, a, m1 or a fixed E are first tuned
//  against an objective of the scenario metrics, the certificates of steps 1–4 and the
//  requirements being hard constraints; steps 1–5 then run on the tuned values.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "smc/runtime/pid.hpp"
#include "smc/synth/delay/delay_lmi.hpp"
#include "smc/synth/emit/gain_set.hpp"
#include "smc/synth/emit/report.hpp"
#include "smc/synth/recipes/campaign.hpp"
#include "smc/synth/recipes/outcome.hpp"
#include "smc/synth/recipes/tuning.hpp"
#include "smc/verify/closed_loop.hpp"
#include "smc/verify/requirement.hpp"

namespace smc::synth::recipes {

struct SprayBoomScenarioSpec {
  std::string name;
  std::string description;
  double duration = 0.0;                              ///< [s]
  std::vector<std::pair<double, double>> setpoints;   ///< (time [s], pressure [bar]); first at t = 0
  double noise_std = 0.0;                             ///< sensor noise σ [bar]
  double quantization = 0.0;                          ///< sensor quantum [bar]
  std::uint64_t seed = 1;
  std::map<std::string, double> overrides;            ///< plant overrides for this scenario
};

struct SprayBoomDesignSpec {
  std::string path;           ///< design file as given
  std::string design_sha256;  ///< of its bytes
  std::string name;
  std::string parameter_set = "seed-000";
  std::map<std::string, double> plant_overrides;  ///< verify::SprayBoomPlant override keys
  // delay
  double h_min = 0.0, h_max = 0.0;  ///< [s] the plant's delay interval
  std::optional<double> paper_h_max;  ///< the paper's h_max, to flag a plant delay beyond it
  delay::DelayClassSpec delay_class;
  // controller
  double sample_period = 1e-3;  ///< [s]
  double u_max = 12.0;          ///< [V]
  std::optional<double> h_hat;  ///< [s]; default h_max + lag mean delay
  std::optional<double> E;      ///< fixed observer gain [1/s] (checked, not chosen)
  double gain_margin = 0.8;     ///< E = gain_margin × smallest valid bound, in (0, 1)
  double a = 10.0;              ///< reaching rate [°/s]
  double m1 = 5.0;              ///< linear reaching gain [V/°]
  std::optional<double> c0, c1;  ///< controller's dead-zone levels [V]; default: the plant's
  // certificates
  std::string lmi_method = "jensen-rc";  ///< LMI method for the plant's delay class
  double tolerance = 1e-4;               ///< relative bisection tolerance
  bool evaluation_boundary = true;       ///< search the E boundary on the evaluation model
  // verification
  std::vector<verify::Requirement> requirements;
  double settling_band = 0.05;  ///< [bar] band of the settling-time metric
  std::vector<SprayBoomScenarioSpec> scenarios;
  std::optional<runtime::PidGains> pid;  ///< baseline for comparison (not emitted)
  // robustness campaign ([campaign], recipes/campaign.hpp)
  CampaignSpec campaign;
  // gain tuning ([tuning], recipes/tuning.hpp): design values by name, see spray_boom_tunable()
  TuningSpec tuning;
};

/// Reads and validates a design file. Throws std::invalid_argument ("file:line:col: key:
/// …") for any usage error, including unknown keys (with a suggestion).
SprayBoomDesignSpec read_spray_boom_design(const std::string& path);

using SprayBoomOutcome = RecipeOutcome;

/// The design values [tuning] may free: "controller.gain_margin" (E = margin × the smallest
/// certified bound, margin in (0, 1): the observer-gain certificates hold by construction),
/// "controller.a" [°/s], "controller.m1" [V/°] and "controller.E" [1/s] (only when E is fixed
/// in [controller]; then checked against the bounds like any fixed E).
const std::vector<std::string>& spray_boom_tunable();
/// Reads / sets one of them (throws std::invalid_argument for another name).
double spray_boom_design_value(const SprayBoomDesignSpec& spec, const std::string& name);
void set_spray_boom_design_value(SprayBoomDesignSpec& spec, const std::string& name, double value);
/// The [tuning] search (recipes/tuning.hpp) and the spec with the tuned values.
struct SprayBoomTuning {
  tune::TuningResult result;
  SprayBoomDesignSpec tuned;
};
SprayBoomTuning tune_spray_boom(const SprayBoomDesignSpec& spec);

/// Runs the recipe (steps 1–5 of the header; with a [tuning] table, on the tuned values, and
/// failing with "tuning: no feasible point (…)" when the search finds none).
SprayBoomOutcome design_spray_boom(const SprayBoomDesignSpec& spec);

/// Steps 1–4 only (certificates and the gain set, no closed-loop verification): what
/// `synth simulate` runs when no gain file is given. Never emitted as such.
SprayBoomOutcome choose_spray_boom_gains(const SprayBoomDesignSpec& spec);

/// One closed-loop run of the named scenario on the evaluation model with `gains`.
/// Throws std::invalid_argument naming the scenario if the design has none of that name.
verify::SimulationResult simulate_spray_boom(const SprayBoomDesignSpec& spec, const emit::GainSet& gains,
                                             const std::string& scenario,
    const std::map<std::string, double>& parameters = {});

/// Re-checks a given gain set against the design (certificates and scenarios), as
/// `synth verify` does. Throws std::invalid_argument if the gain set is not a delay_smc set.
SprayBoomOutcome verify_spray_boom(const SprayBoomDesignSpec& spec, const emit::GainSet& gains);

/// The campaign sample of `scenario` with the gains (recipes/campaign.hpp): thread-safe; `spec`
/// must outlive the evaluator. Throws std::invalid_argument for an unknown scenario.
verify::SampleEvaluator spray_boom_sample_evaluator(const SprayBoomDesignSpec& spec, const emit::GainSet& gains,
                                               const std::string& scenario);

}  // namespace smc::synth::recipes
