#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "smc/models/hydraulic_exciter/dynamics.hpp"
#include "smc/models/hydraulic_exciter/parameters.hpp"
#include "smc/models/hydraulic_exciter/road_profile.hpp"

namespace smc::models {

const char* to_string(ValveFlowLaw law) noexcept {
  switch (law) {
    case ValveFlowLaw::paper_linear: return "paper_linear";
    case ValveFlowLaw::orifice: return "orifice";
  }
  return "unknown";
}

HydraulicExciterParameters HydraulicExciterParameters::named(const std::string& set) {
  HydraulicExciterParameters p;
  if (set.empty() || set == "seed-003") return p;
  if (set == "seed-003-printed-volume") {
    p.volume_1 = p.volume_2 = exciter_table1::kPrintedVolume;
    return p;
  }
  if (set == "seed-003-orifice") {
    p.flow_law = ValveFlowLaw::orifice;
    return p;
  }
  throw std::invalid_argument("parameter set '" + set +
                              "': expected \"seed-003\", \"seed-003-printed-volume\" or \"seed-003-orifice\"");
}

void HydraulicExciterParameters::validate() const {
  const auto fail = [](const char* field, const char* why, double value) {
    std::ostringstream os;
    os << "HydraulicExciterParameters." << field << ": " << why << " (got " << value << ")";
    throw std::invalid_argument(os.str());
  };
  const auto positive = [&](const char* f, double v) {
    if (!std::isfinite(v) || !(v > 0.0)) fail(f, "must be finite and positive", v);
  };
  const auto non_negative = [&](const char* f, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(f, "must be finite and non-negative", v);
  };
  positive("mass", mass);
  non_negative("damping", damping);
  non_negative("gravity", gravity);
  positive("area_1", area_1);
  positive("area_2", area_2);
  positive("volume_1", volume_1);
  positive("volume_2", volume_2);
  positive("bulk_modulus", bulk_modulus);
  positive("valve_gain", valve_gain);
  non_negative("tank_pressure", tank_pressure);
  if (!std::isfinite(supply_pressure) || !(supply_pressure > tank_pressure)) {
    fail("supply_pressure", "must be finite and above tank_pressure", supply_pressure);
  }
  non_negative("valve_lag", valve_lag);
  non_negative("internal_leakage", internal_leakage);
  non_negative("external_leakage", external_leakage);
}

double HydraulicExciterParameters::orifice_gain() const noexcept {
  return valve_gain * std::sqrt((supply_pressure - tank_pressure) / 2.0);
}
double HydraulicExciterParameters::chamber_volume_1(double z) const noexcept { return volume_1 + area_1 * z; }
double HydraulicExciterParameters::chamber_volume_2(double z) const noexcept { return volume_2 - area_2 * z; }
double HydraulicExciterParameters::hydraulic_frequency() const noexcept {
  return std::sqrt(bulk_modulus * (area_1 * area_1 / volume_1 + area_2 * area_2 / volume_2) / mass);
}

namespace {

double pressure_term(const HydraulicExciterParameters& p, double dp) noexcept {
  return p.flow_law == ValveFlowLaw::paper_linear ? dp : std::copysign(std::sqrt(std::abs(dp)), dp);
}
double flow_gain(const HydraulicExciterParameters& p) noexcept {
  return p.flow_law == ValveFlowLaw::paper_linear ? p.valve_gain : p.orifice_gain();
}

}  // namespace

double exciter_force(const HydraulicExciterParameters& p, double p1, double p2) noexcept {
  return p1 * p.area_1 - p2 * p.area_2;
}

// Paper (1)-(6) with the spec's corrections (docs/models/hydraulic_exciter.md).
ExciterState exciter_derivative(const HydraulicExciterParameters& p, const ExciterState& x, double uh,
                                double d) noexcept {
  const double k = flow_gain(p);
  const double xv = p.valve_lag > 0.0 ? x.spool : uh;
  const bool open_p = xv >= 0.0;  // sg(xv)
  const double h1 = open_p ? pressure_term(p, p.supply_pressure - x.pressure_1) : pressure_term(p, x.pressure_1 - p.tank_pressure);
  const double h2 = open_p ? pressure_term(p, x.pressure_2 - p.tank_pressure) : pressure_term(p, p.supply_pressure - x.pressure_2);
  const double q1 = k * xv * h1, q2 = k * xv * h2;
  const double ql = p.internal_leakage * (x.pressure_1 - x.pressure_2);
  const double v1 = p.chamber_volume_1(x.position), v2 = p.chamber_volume_2(x.position);
  ExciterState r;
  r.position = x.velocity;
  r.velocity = (exciter_force(p, x.pressure_1, x.pressure_2) - p.mass * p.gravity - p.damping * x.velocity + d) / p.mass;
  r.pressure_1 = p.bulk_modulus / v1 * (-p.area_1 * x.velocity + q1 - ql - p.external_leakage * x.pressure_1);
  r.pressure_2 = p.bulk_modulus / v2 * (p.area_2 * x.velocity - q2 + ql - p.external_leakage * x.pressure_2);
  r.spool = p.valve_lag > 0.0 ? (uh - x.spool) / p.valve_lag : 0.0;
  return r;
}

// (9): a3 = β (A1²/V1 + A2²/V2), a4 = k β (H1 A1/V1 + H2 A2/V2).
ExciterForceGains exciter_force_gains(const HydraulicExciterParameters& p, double z, double p1, double p2,
                                      double spool_sign) noexcept {
  const double v1 = p.chamber_volume_1(z), v2 = p.chamber_volume_2(z);
  const bool open_p = spool_sign >= 0.0;
  const double h1 = open_p ? pressure_term(p, p.supply_pressure - p1) : pressure_term(p, p1 - p.tank_pressure);
  const double h2 = open_p ? pressure_term(p, p2 - p.tank_pressure) : pressure_term(p, p.supply_pressure - p2);
  ExciterForceGains g;
  g.a3 = p.bulk_modulus * (p.area_1 * p.area_1 / v1 + p.area_2 * p.area_2 / v2);
  g.a4 = flow_gain(p) * p.bulk_modulus * (h1 * p.area_1 / v1 + h2 * p.area_2 / v2);
  return g;
}

ExciterPreload exciter_preload(const HydraulicExciterParameters& p, double force) noexcept {
  // A1 P1 − A2 P2 = F, P1 + P2 = Ps.
  ExciterPreload r;
  r.pressure_1 = (force + p.area_2 * p.supply_pressure) / (p.area_1 + p.area_2);
  r.pressure_2 = p.supply_pressure - r.pressure_1;
  return r;
}

// ------------------------------------------------------------------ road profiles

RoadProfile RoadProfile::bump(double amplitude, double angular_frequency) {
  if (!(amplitude > 0.0) || !std::isfinite(amplitude)) throw std::invalid_argument("bump amplitude: expected > 0 [m]");
  if (!(angular_frequency > 0.0) || !std::isfinite(angular_frequency)) {
    throw std::invalid_argument("bump angular_frequency: expected > 0 [rad/s]");
  }
  RoadProfile r;
  r.kind_ = Kind::bump;
  r.name_ = "bump";
  r.a_ = amplitude;
  r.w_ = angular_frequency;
  r.end_ = 2.0 * M_PI / angular_frequency;
  r.breakpoints_ = {0.0, r.end_};
  return r;
}

RoadProfile RoadProfile::paper_random(double amplitude, double frequency, double envelope_frequency) {
  if (!(amplitude > 0.0) || !(frequency > 0.0) || !(envelope_frequency > 0.0)) {
    throw std::invalid_argument("paper_random: amplitude, frequency and envelope_frequency must be > 0");
  }
  RoadProfile r;
  r.kind_ = Kind::paper_random;
  r.name_ = "paper random";
  r.a_ = amplitude;
  r.w_ = 2.0 * M_PI * frequency;
  r.we_ = M_PI * envelope_frequency;
  return r;
}

RoadProfile RoadProfile::iso8608(char road_class, double speed, std::uint64_t seed, double f_min, double f_max,
                                 int components, double fade_in) {
  if (road_class < 'A' || road_class > 'H') throw std::invalid_argument("road_class: expected 'A' … 'H' (ISO 8608)");
  if (!(speed > 0.0) || !std::isfinite(speed)) throw std::invalid_argument("speed: expected > 0 [m/s]");
  if (!(f_min > 0.0) || !(f_max > f_min) || !std::isfinite(f_max)) {
    throw std::invalid_argument("band: expected 0 < f_min < f_max [Hz]");
  }
  if (components < 1 || components > 100000) throw std::invalid_argument("components: expected 1 … 100000");
  if (!(fade_in > 0.0) || !std::isfinite(fade_in)) throw std::invalid_argument("fade_in: expected > 0 [s]");
  RoadProfile r;
  r.kind_ = Kind::iso8608;
  r.name_ = std::string("ISO 8608 class ") + road_class;
  r.fade_ = fade_in;
  const double gd0 = 16e-6 * std::pow(4.0, road_class - 'A');  // Gd(n0) [m³], geometric mean of the class
  const double n0 = 0.1;                                     // [cycles/m]
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  const double df = (f_max - f_min) / components;
  for (int i = 0; i < components; ++i) {
    const double f = f_min + (i + 0.5) * df;
    const double n = f / speed, dn = df / speed;
    const double gd = gd0 * (n0 / n) * (n0 / n);
    r.amplitude_.push_back(std::sqrt(2.0 * gd * dn));
    r.omega_.push_back(2.0 * M_PI * f);
    r.phase_.push_back(phase(gen));
  }
  return r;
}

namespace {

/// n-th derivative of cos(w t + φ) is w^n cos(w t + φ + n π/2).
double cos_derivative(double w, double arg, int n) { return std::pow(w, n) * std::cos(arg + n * M_PI / 2.0); }
double sin_derivative(double w, double arg, int n) { return std::pow(w, n) * std::sin(arg + n * M_PI / 2.0); }

constexpr double kBinomial[5][5] = {{1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};

ProfileSample from_array(const double d[5]) { return {d[0], d[1], d[2], d[3], d[4]}; }

}  // namespace

ProfileSample RoadProfile::at(double t) const {
  double d[5] = {0, 0, 0, 0, 0};
  switch (kind_) {
    case Kind::bump:
      if (t >= 0.0 && t <= end_) {
        d[0] = a_ * (1.0 - std::cos(w_ * t));
        for (int n = 1; n <= 4; ++n) d[n] = -a_ * cos_derivative(w_, w_ * t, n);
      }
      break;
    case Kind::paper_random: {
      double f[5], g[5];
      for (int n = 0; n <= 4; ++n) {
        f[n] = cos_derivative(w_, w_ * t, n);
        g[n] = sin_derivative(we_, we_ * t, n);
      }
      for (int n = 0; n <= 4; ++n) {
        for (int k = 0; k <= n; ++k) d[n] += kBinomial[n][k] * f[k] * g[n - k];
        d[n] *= a_;
      }
      break;
    }
    case Kind::iso8608: {
      double y[5] = {0, 0, 0, 0, 0};
      for (std::size_t i = 0; i < amplitude_.size(); ++i) {
        for (int n = 0; n <= 4; ++n) y[n] += amplitude_[i] * cos_derivative(omega_[i], omega_[i] * t + phase_[i], n);
      }
      // Quintic fade-in s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (s', s'' vanish at both ends: ẍr stays continuous).
      double s[5] = {0, 0, 0, 0, 0};
      if (t >= fade_) {
        s[0] = 1.0;
      } else if (t > 0.0) {
        const double u = t / fade_, T = fade_;
        s[0] = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        s[1] = (30.0 * u * u - 60.0 * u * u * u + 30.0 * u * u * u * u) / T;
        s[2] = (60.0 * u - 180.0 * u * u + 120.0 * u * u * u) / (T * T);
        s[3] = (60.0 - 360.0 * u + 360.0 * u * u) / (T * T * T);
        s[4] = (-360.0 + 720.0 * u) / (T * T * T * T);
      }
      for (int n = 0; n <= 4; ++n) {
        for (int k = 0; k <= n; ++k) d[n] += kBinomial[n][k] * s[k] * y[n - k];
      }
      break;
    }
  }
  return from_array(d);
}

ProfileSample RoadProfile::envelope(double horizon, double step) const {
  if (!(horizon > 0.0) || !(step > 0.0)) throw std::invalid_argument("envelope: horizon and step must be > 0");
  ProfileSample m;
  const auto steps = static_cast<long>(std::ceil(horizon / step));
  for (long k = 0; k <= steps; ++k) {
    const ProfileSample s = at(std::min(horizon, static_cast<double>(k) * step));
    m.position = std::max(m.position, std::abs(s.position));
    m.velocity = std::max(m.velocity, std::abs(s.velocity));
    m.acceleration = std::max(m.acceleration, std::abs(s.acceleration));
    m.jerk = std::max(m.jerk, std::abs(s.jerk));
    m.snap = std::max(m.snap, std::abs(s.snap));
  }
  return m;
}

}  // namespace smc::models
