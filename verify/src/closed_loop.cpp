#include "smc/verify/closed_loop.hpp"

#include "smc/verify/implicit_integrator.hpp"
#include "smc/verify/sensor_noise.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace smc::verify {

namespace {

inline Eigen::Index idx(std::size_t i) { return static_cast<Eigen::Index>(i); }

/// Output samples y(t) at every accepted step, for the sensor delay.
class OutputHistory {
 public:
  explicit OutputHistory(double retention) : retention_(retention) {}

  void add(double t, const Eigen::VectorXd& y) {
    if (!entries_.empty() && t < entries_.back().first) return;
    entries_.emplace_back(t, y);
    const double cutoff = t - retention_ - 1e-9 * std::max(1.0, std::abs(t));
    while (entries_.size() > 2 && entries_[1].first < cutoff) entries_.pop_front();
  }

  /// y(t) by linear interpolation; before the first sample, the first sample.
  Eigen::VectorXd at(double t) const {
    if (t <= entries_.front().first) return entries_.front().second;
    if (t >= entries_.back().first) return entries_.back().second;
    auto it = std::upper_bound(entries_.begin(), entries_.end(), t,
                               [](double v, const auto& e) { return v < e.first; });
    const auto& hi = *it;
    const auto& lo = *(it - 1);
    const double span = hi.first - lo.first;
    if (span <= 0.0) return hi.second;
    const double w = (t - lo.first) / span;
    return (1.0 - w) * lo.second + w * hi.second;
  }

 private:
  double retention_;
  std::deque<std::pair<double, Eigen::VectorXd>> entries_;
};

bool due(double event_time, double t) {
  return event_time <= t + 1e-12 * std::max(1.0, std::abs(t));
}

}  // namespace

const char* to_string(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::not_started: return "not_started";
    case SimulationStatus::success: return "success";
    case SimulationStatus::integration_failed: return "integration_failed";
    case SimulationStatus::non_finite_command: return "non_finite_command";
  }
  return "unknown";
}

void ClosedLoopOptions::validate() const {
  integrator.validate();
  if (initial_command.size() > 0 && !initial_command.allFinite()) {
    throw std::invalid_argument("initial_command: must be finite");
  }
}

std::string SimulationResult::summary() const {
  std::ostringstream os;
  os << "scenario '" << scenario << "': " << to_string(status) << " at t = " << end_time << ", "
     << samples << " controller samples, " << series.size() << " recorded points; "
     << integration.summary();
  if (!message.empty()) os << "; " << message;
  return os.str();
}

namespace {

/// The sampled loop of the header with either integrator.
template <class Integrator>
SimulationResult run_loop(Integrator& integrator, Plant& plant, SampledController& controller,
                          const Scenario& scenario, const ClosedLoopOptions& options) {
  const double Ts = controller.sample_period();
  const std::size_t n = plant.state_size();
  const std::size_t m = plant.input_size();
  const std::size_t p = plant.output_size();
  std::vector<std::size_t> recorded = options.recorded_states;
  if (recorded.empty()) {
    for (std::size_t j = 0; j < n; ++j) recorded.push_back(j);
  }
  const std::vector<std::string> signal_names = controller.signal_names();

  SimulationResult result;
  result.scenario = scenario.name;
  TimeSeries& series = result.series;
  for (std::size_t c = 0; c < m; ++c) series.command_names.push_back(m == 1 ? "u" : "u" + std::to_string(c));
  for (std::size_t j : recorded) series.state_names.push_back(plant.state_name(j));
  series.signal_names = signal_names;
  series.command.assign(m, {});
  series.states.assign(recorded.size(), {});
  series.signals.assign(signal_names.size(), {});

  const double t0 = scenario.start_time;
  const double t_final = scenario.end_time();
  const Signal& disturbance = scenario.disturbance;

  integrator.initialize(t0, plant.initial_state(), scenario.sensor_delay);

  Eigen::VectorXd u_applied =
      options.initial_command.size() > 0 ? options.initial_command : Eigen::VectorXd::Zero(idx(m));
  Eigen::VectorXd u_issued = u_applied;
  Eigen::VectorXd y(idx(p));
  Eigen::VectorXd measurement = Eigen::VectorXd::Constant(idx(p), std::numeric_limits<double>::quiet_NaN());
  Eigen::VectorXd signals = Eigen::VectorXd::Constant(idx(signal_names.size()),
                                                      std::numeric_limits<double>::quiet_NaN());

  const auto plant_output = [&](double t, const Eigen::VectorXd& x) {
    const PastStates past(integrator.history(), t, x);
    plant.output(t, x, u_applied, disturbance.value(t), past, y);
    return y;
  };

  OutputHistory outputs(scenario.sensor_delay);
  outputs.add(t0, plant_output(t0, integrator.state()));
  integrator.set_step_observer([&](double t, const Eigen::VectorXd& x) { outputs.add(t, plant_output(t, x)); });

  GaussianNoise noise(scenario.seed, scenario.noise_std);
  std::deque<std::pair<double, Eigen::VectorXd>> in_flight;  // commands on their way to the plant

  std::size_t sample_index = 0;
  std::size_t record_index = 0;
  const auto sample_time = [&](std::size_t k) { return t0 + static_cast<double>(k) * Ts; };
  const auto record_time = [&](std::size_t k) {
    return t0 + static_cast<double>(k) * scenario.record_interval;
  };

  result.status = SimulationStatus::success;
  for (;;) {
    const double t = integrator.time();
    // 1. Commands arriving at the plant now.
    while (!in_flight.empty() && due(in_flight.front().first, t)) {
      u_applied = in_flight.front().second;
      in_flight.pop_front();
    }
    // 2. A controller sample.
    if (due(sample_time(sample_index), t) && t < t_final) {
      const Eigen::VectorXd y_true = scenario.sensor_delay > 0.0
                                         ? outputs.at(t - scenario.sensor_delay)
                                         : plant_output(t, integrator.state());
      for (Eigen::Index i = 0; i < measurement.size(); ++i) {
        measurement(i) = quantize(y_true(i) + noise.next(), scenario.quantization_step);
      }
      const Eigen::VectorXd v = controller.step(measurement, scenario.reference.value(t), t);
      if (v.size() != idx(m) || !v.allFinite()) {
        result.status = SimulationStatus::non_finite_command;
        result.message = v.size() != idx(m) ? "controller returned a command of the wrong size"
                                            : "controller returned a non-finite command";
        break;
      }
      u_issued = v.cwiseMax(scenario.saturation_lower).cwiseMin(scenario.saturation_upper);
      if (!signal_names.empty()) {
        signals = controller.signals();
        if (signals.size() != idx(signal_names.size())) {
          throw std::invalid_argument("controller: signals() size differs from signal_names()");
        }
      }
      if (scenario.input_delay > 0.0) {
        in_flight.emplace_back(t + scenario.input_delay, u_issued);
      } else {
        u_applied = u_issued;
      }
      ++sample_index;
      ++result.samples;
    }
    // 3. Recording.
    while (due(record_time(record_index), t) && record_time(record_index) <= t_final + 1e-12) {
      series.time.push_back(t);
      series.reference.push_back(scenario.reference.value(t));
      series.measurement.push_back(measurement(0));
      series.output.push_back(plant_output(t, integrator.state())(0));
      for (std::size_t c = 0; c < m; ++c) series.command[c].push_back(u_issued(idx(c)));
      for (std::size_t k = 0; k < recorded.size(); ++k) {
        series.states[k].push_back(integrator.state()(idx(recorded[k])));
      }
      for (std::size_t k = 0; k < signal_names.size(); ++k) {
        series.signals[k].push_back(signals(idx(k)));
      }
      ++record_index;
    }
    if (t >= t_final) break;
    // 4. Next stop.
    double t_next = std::min({t_final, sample_time(sample_index), record_time(record_index),
                              disturbance.next_breakpoint(t)});
    if (!in_flight.empty()) t_next = std::min(t_next, in_flight.front().first);
    if (!(t_next > t)) t_next = std::min(t_final, std::nextafter(t, t_final));
    const IntegrationStatus status = integrator.advance_to(t_next, u_applied, disturbance);
    if (!is_usable(status)) {
      result.status = SimulationStatus::integration_failed;
      result.message = std::string("integrator: ") + to_string(status);
      break;
    }
  }
  result.end_time = integrator.time();
  result.integration = integrator.stats();
  result.events = integrator.events();
  return result;
}

}  // namespace

SimulationResult simulate(Plant& plant, SampledController& controller, const Scenario& scenario,
                          const ClosedLoopOptions& options) {
  scenario.validate();
  options.validate();
  const double Ts = controller.sample_period();
  if (!(Ts > 0.0) || !std::isfinite(Ts)) {
    throw std::invalid_argument("controller: sample_period() must be finite and > 0");
  }
  const std::size_t n = plant.state_size();
  const std::size_t m = plant.input_size();
  const std::size_t p = plant.output_size();
  if (controller.command_size() != m) {
    throw std::invalid_argument("controller: command_size() " +
                                std::to_string(controller.command_size()) +
                                " differs from the plant's input_size() " + std::to_string(m));
  }
  if (p == 0) throw std::invalid_argument("plant: output_size() must be > 0");
  for (std::size_t j : options.recorded_states) {
    if (j >= n) {
      throw std::invalid_argument("recorded_states: index " + std::to_string(j) +
                                  " out of range (n = " + std::to_string(n) + ")");
    }
  }
  if (options.initial_command.size() > 0 && options.initial_command.size() != idx(m)) {
    throw std::invalid_argument("initial_command: expected " + std::to_string(m) + " entries");
  }

  plant.configure(scenario.parameter_set, scenario.parameter_overrides);
  plant.reset();
  controller.reset();

  if (options.integrator.method == IntegrationMethod::tr_bdf2) {
    TrBdf2Integrator integrator(plant, options.integrator);
    return run_loop(integrator, plant, controller, scenario, options);
  }
  DormandPrinceIntegrator integrator(plant, options.integrator);
  return run_loop(integrator, plant, controller, scenario, options);
}

}  // namespace smc::verify
