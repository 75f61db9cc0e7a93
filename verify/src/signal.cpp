#include "smc/verify/signal.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace smc::verify {

namespace {
constexpr double kTwoPi = 6.283185307179586476925286766559;

void require_finite(double v, const std::string& name) {
  if (!std::isfinite(v)) throw std::invalid_argument(name + ": expected a finite value");
}
}  // namespace

void Signal::validate(const std::string& what) const {
  require_finite(initial_value, what + ".initial_value");
  double previous_end = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < moves.size(); ++k) {
    const auto& m = moves[k];
    const std::string name = what + ".moves[" + std::to_string(k) + "]";
    require_finite(m.time, name + ".time");
    require_finite(m.target, name + ".target");
    require_finite(m.duration, name + ".duration");
    if (m.duration < 0.0) throw std::invalid_argument(name + ".duration: expected >= 0");
    if (m.time < previous_end) {
      throw std::invalid_argument(name + ".time: moves must be in time order and not overlap");
    }
    previous_end = m.time + m.duration;
  }
  for (std::size_t k = 0; k < sines.size(); ++k) {
    const auto& s = sines[k];
    const std::string name = what + ".sines[" + std::to_string(k) + "]";
    require_finite(s.amplitude, name + ".amplitude");
    require_finite(s.phase, name + ".phase");
    require_finite(s.start_time, name + ".start_time");
    if (!(s.frequency > 0.0) || !std::isfinite(s.frequency)) {
      throw std::invalid_argument(name + ".frequency: expected a finite value > 0");
    }
    if (!(s.end_time > s.start_time)) {
      throw std::invalid_argument(name + ".end_time: expected > start_time");
    }
  }
}

double Signal::base_value(double t) const {
  double v = initial_value;
  for (const auto& m : moves) {
    if (t < m.time) break;
    if (m.duration <= 0.0 || t >= m.time + m.duration) {
      v = m.target;
    } else {
      v += (m.target - v) * (t - m.time) / m.duration;
      break;
    }
  }
  return v;
}

double Signal::value(double t) const {
  double v = base_value(t);
  for (const auto& s : sines) {
    if (t >= s.start_time && t < s.end_time) {
      v += s.amplitude * std::sin(kTwoPi * s.frequency * (t - s.start_time) + s.phase);
    }
  }
  return v;
}

double Signal::slope(double t) const {
  double v = initial_value;
  double slope = 0.0;
  for (const auto& m : moves) {
    if (t < m.time) break;
    if (m.duration <= 0.0 || t >= m.time + m.duration) {
      v = m.target;
    } else {
      slope = (m.target - v) / m.duration;
      break;
    }
  }
  for (const auto& sn : sines) {
    if (t >= sn.start_time && t < sn.end_time) {
      const double w = kTwoPi * sn.frequency;
      slope += sn.amplitude * w * std::cos(w * (t - sn.start_time) + sn.phase);
    }
  }
  return slope;
}

double Signal::curvature(double t) const {
  double c = 0.0;
  for (const auto& sn : sines) {
    if (t >= sn.start_time && t < sn.end_time) {
      const double w = kTwoPi * sn.frequency;
      c -= sn.amplitude * w * w * std::sin(w * (t - sn.start_time) + sn.phase);
    }
  }
  return c;
}

double Signal::next_breakpoint(double t) const {
  double next = std::numeric_limits<double>::infinity();
  const auto consider = [&](double c) {
    if (c > t && c < next) next = c;
  };
  for (const auto& m : moves) {
    consider(m.time);
    consider(m.time + m.duration);
  }
  for (const auto& s : sines) {
    consider(s.start_time);
    if (std::isfinite(s.end_time)) consider(s.end_time);
  }
  return next;
}

Signal Signal::constant(double value) {
  Signal s;
  s.initial_value = value;
  s.validate("constant signal");
  return s;
}

Signal Signal::steps(double initial, const std::vector<double>& times,
                     const std::vector<double>& values) {
  if (times.size() != values.size()) {
    throw std::invalid_argument("Signal::steps: times and values must have the same length");
  }
  Signal s;
  s.initial_value = initial;
  for (std::size_t k = 0; k < times.size(); ++k) s.moves.push_back({times[k], values[k], 0.0});
  s.validate("step signal");
  return s;
}

}  // namespace smc::verify
