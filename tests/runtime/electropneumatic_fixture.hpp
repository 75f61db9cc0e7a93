#pragma once
// A seed-004 gain set for the runtime tests (plant of Table 2, a simple flow model with the
// shape of the ISO 6358 valve's: ψ_fill falls and ψ_exhaust rises with the pressure), shared
// by electropneumatic_smc_test.cpp, the allocation guard of delay_smc_test.cpp, the abuse suite
// and bench/runtime_bench.cpp; and its C API form.
#include "smc/runtime/electropneumatic_smc.hpp"
#include "smc/runtime/smc_runtime.h"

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

/// The same gain set as the C API's struct (field by field; the flow polynomials flattened).
inline smc_electropneumatic_gains electropneumatic_c_gains(const smc::runtime::ElectropneumaticSmcGains& g) {
  smc_electropneumatic_gains c{};
  c.law = g.law == smc::runtime::PneumaticLaw::adaptive_smc ? SMC_PNEUMATIC_LAW_ADAPTIVE_SMC : SMC_PNEUMATIC_LAW_CLASSIC_SMC;
  c.mass = g.mass;
  c.area_p = g.area_p;
  c.area_n = g.area_n;
  c.dead_volume_p = g.dead_volume_p;
  c.dead_volume_n = g.dead_volume_n;
  c.stroke = g.stroke;
  c.polytropic_index = g.polytropic_index;
  c.gas_constant = g.gas_constant;
  c.temperature = g.temperature;
  c.viscous_friction = g.viscous_friction;
  c.atmospheric_pressure = g.atmospheric_pressure;
  c.pressure_center = g.pressure_center;
  c.pressure_half_range = g.pressure_half_range;
  c.psi_min = g.psi_min;
  double* const poly[6][6] = {
      {&c.flow_p_phi_0, &c.flow_p_phi_1, &c.flow_p_phi_2, &c.flow_p_phi_3, &c.flow_p_phi_4, &c.flow_p_phi_5},
      {&c.flow_p_psi_fill_0, &c.flow_p_psi_fill_1, &c.flow_p_psi_fill_2, &c.flow_p_psi_fill_3, &c.flow_p_psi_fill_4,
       &c.flow_p_psi_fill_5},
      {&c.flow_p_psi_exhaust_0, &c.flow_p_psi_exhaust_1, &c.flow_p_psi_exhaust_2, &c.flow_p_psi_exhaust_3,
       &c.flow_p_psi_exhaust_4, &c.flow_p_psi_exhaust_5},
      {&c.flow_n_phi_0, &c.flow_n_phi_1, &c.flow_n_phi_2, &c.flow_n_phi_3, &c.flow_n_phi_4, &c.flow_n_phi_5},
      {&c.flow_n_psi_fill_0, &c.flow_n_psi_fill_1, &c.flow_n_psi_fill_2, &c.flow_n_psi_fill_3, &c.flow_n_psi_fill_4,
       &c.flow_n_psi_fill_5},
      {&c.flow_n_psi_exhaust_0, &c.flow_n_psi_exhaust_1, &c.flow_n_psi_exhaust_2, &c.flow_n_psi_exhaust_3,
       &c.flow_n_psi_exhaust_4, &c.flow_n_psi_exhaust_5}};
  const double* const source[6] = {g.flow_p.phi, g.flow_p.psi_fill, g.flow_p.psi_exhaust,
                                   g.flow_n.phi, g.flow_n.psi_fill, g.flow_n.psi_exhaust};
  for (int p = 0; p < 6; ++p) {
    for (int i = 0; i < 6; ++i) {
      *poly[p][i] = source[p][i];
    }
  }
  c.c1 = g.c1;
  c.c2 = g.c2;
  c.eta1 = g.eta1;
  c.eta2 = g.eta2;
  c.layer1 = g.layer1;
  c.layer2 = g.layer2;
  c.kp1 = g.kp1;
  c.kd1 = g.kd1;
  c.kp2 = g.kp2;
  c.kd2 = g.kd2;
  c.gamma_kp1 = g.gamma_kp1;
  c.gamma_kd1 = g.gamma_kd1;
  c.gamma_kp2 = g.gamma_kp2;
  c.gamma_kd2 = g.gamma_kd2;
  c.theta_bound1 = g.theta_bound1;
  c.theta_bound2 = g.theta_bound2;
  c.gamma_c1 = g.gamma_c1;
  c.gamma_c2 = g.gamma_c2;
  c.c1_min = g.c1_min;
  c.c1_max = g.c1_max;
  c.c2_min = g.c2_min;
  c.c2_max = g.c2_max;
  c.sdot_filter = g.sdot_filter;
  c.ts = g.ts;
  c.u_max = g.u_max;
  return c;
}

}  // namespace smc_test
