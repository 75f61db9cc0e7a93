#pragma once
// Reference road profiles of the exciter (seed 003), with the derivatives the controller
// feeds forward (ẋr, ẍr) and the recipe's bounds need (x⃛r, x⁗r).
//   bump:          xr = d0 (1 − cos ωr t) for 0 ≤ t ≤ T = 2π/ωr·(cycles), else 0
//                  (the paper: d0 = 0.1 m, ωr = 2π rad/s, one cycle); ẍr jumps at 0 and T;
//   paper random:  xr = a cos(2π f t) sin(π fe t)   (the paper: a = 0.05 m, f = 1 Hz, fe = 0.06 Hz);
//   ISO 8608:      a random road of class A…H driven at speed V: the displacement PSD
//                  Gd(n) = Gd(n0) (n/n0)^−w, n0 = 0.1 cycles/m, w = 2, Gd(n0) = 16e-6 ·4^(k)
//                  m³ for class k = 0 (A), 1 (B), 2 (C)…, realised as a sum of N cosines
//                  with amplitudes √(2 Gd(n_i) Δn) and uniform random phases (seeded), over
//                  the temporal band [f_min, f_max] (the exciter's bandwidth), with a
//                  half-cosine fade-in over `fade_in` seconds so that the run starts at rest.
// ISO 8608:2016 "Mechanical vibration — Road surface profiles — Reporting of measured data".
#include <cstdint>
#include <string>
#include <vector>

namespace smc::models {

/// xr and its first four time derivatives at one instant.
struct ProfileSample {
  double position = 0.0, velocity = 0.0, acceleration = 0.0, jerk = 0.0, snap = 0.0;
};

class RoadProfile {
 public:
  /// The paper's bump (d0 = 0.1 m, ωr = 2π rad/s unless given).
  static RoadProfile bump(double amplitude = 0.1, double angular_frequency = 6.283185307179586);
  /// The paper's "random" profile.
  static RoadProfile paper_random(double amplitude = 0.05, double frequency = 1.0, double envelope_frequency = 0.06);
  /// An ISO 8608 road: class 'A', 'B', 'C', … ; speed V [m/s]; temporal band [f_min, f_max] Hz.
  /// Throws std::invalid_argument naming the argument.
  static RoadProfile iso8608(char road_class, double speed, std::uint64_t seed, double f_min = 0.5,
                             double f_max = 10.0, int components = 200, double fade_in = 1.0);

  ProfileSample at(double t) const;
  const std::string& name() const { return name_; }
  /// Times after t0 at which a derivative up to ẍr jumps (the bump's start and end).
  const std::vector<double>& breakpoints() const { return breakpoints_; }
  /// Largest |value| of each derivative over [0, horizon], sampled every `step` s (away from
  /// the breakpoints' impulses: jumps are not differentiated).
  ProfileSample envelope(double horizon, double step = 1e-3) const;

 private:
  enum class Kind { bump, paper_random, iso8608 };
  Kind kind_ = Kind::bump;
  std::string name_;
  double a_ = 0.0, w_ = 0.0, we_ = 0.0, end_ = 0.0, fade_ = 0.0;
  std::vector<double> amplitude_, omega_, phase_;
  std::vector<double> breakpoints_;
};

}  // namespace smc::models
