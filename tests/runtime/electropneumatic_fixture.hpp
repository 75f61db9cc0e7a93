#pragma once
// A seed-004 gain set for the runtime tests (plant of Table 2, a simple flow model with the
// shape of the ISO 6358 valve's: ψ_fill falls and ψ_exhaust rises with the pressure), shared
// by electropneumatic_smc_test.cpp and the allocation guard of delay_smc_test.cpp.
#include "smc/runtime/electropneumatic_smc.hpp"

namespace smc_test {

inline smc::runtime::ElectropneumaticSmcGains electropneumatic_gains(smc::runtime::PneumaticLaw law) {
  smc::runtime::ElectropneumaticSmcGains g;
  g.law = law;
  g.mass = 17.0;
  g.area_p = 7.2727e-4;
  g.area_n = 4.909e-4;
  g.dead_volume_p = 1e-5;
  g.dead_volume_n = 1.2e-5;
  g.stroke = 0.5;
  g.polytropic_index = 1.2;
  g.gas_constant = 287.0;
  g.temperature = 293.0;
  g.viscous_friction = 40.0;
  g.atmospheric_pressure = 1e5;
  g.pressure_center = 4e5;
  g.pressure_half_range = 3e5;
  g.psi_min = 2e-4;
  const double phi[6] = {0.0, -1e-5, 0.0, 0.0, 0.0, 0.0};
  const double fill[6] = {6e-3, -2e-3, -5e-4, 0.0, 0.0, 0.0};
  const double exhaust[6] = {3e-3, 2.5e-3, 0.0, 1e-4, 0.0, 0.0};
  for (int i = 0; i < 6; ++i) {
    g.flow_p.phi[i] = g.flow_n.phi[i] = phi[i];
    g.flow_p.psi_fill[i] = g.flow_n.psi_fill[i] = fill[i];
    g.flow_p.psi_exhaust[i] = g.flow_n.psi_exhaust[i] = exhaust[i];
  }
  g.c1 = 400.0;
  g.c2 = 40.0;
  g.eta1 = 70.0;
  g.eta2 = 2e4;
  g.kp1 = 10.0;
  g.kd1 = 0.1;
  g.kp2 = 50.0;
  g.kd2 = 0.0;
  g.gamma_kp1 = 100.0;
  g.gamma_kd1 = 0.01;
  g.gamma_kp2 = 1e-6;
  g.gamma_kd2 = 1e-8;
  g.theta_bound1 = 300.0;
  g.theta_bound2 = 200.0;
  g.gamma_c1 = 1e5;
  g.gamma_c2 = 10.0;
  g.c1_min = 100.0;
  g.c1_max = 2500.0;
  g.c2_min = 20.0;
  g.c2_max = 80.0;
  g.sdot_filter = 5e-3;
  g.ts = 1e-3;
  g.u_max = 1.0;
  return g;
}

}  // namespace smc_test
