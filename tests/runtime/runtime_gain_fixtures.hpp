#pragma once
// Gain sets shared by the runtime tests, the abuse suite and bench/runtime_bench.cpp: the
// EHA's discrete SMC at Ts = 1 ms (C = [4500, 315, 1], g = Ts b̂3 with b̂3 ≈ 5.2e3) and the
// hydraulic exciter's ISMC + backstepping at Ts = 0.1 ms (seed 003, Table 1).
#include "smc/runtime/discrete_smc.hpp"
#include "smc/runtime/ismc_backstepping.hpp"

namespace smc_test {

inline smc::runtime::DiscreteSmcGains eha_discrete_smc_gains(double u_max = 300.0) {
  smc::runtime::DiscreteSmcGains g;
  g.c1 = 4500.0;
  g.c2 = 315.0;
  g.ts = 1e-3;
  g.g = 5.2;
  g.f_x3 = -20.0;
  g.f_x2 = -7.8e4;
  g.f_x2x3 = -0.1;
  g.f_x2x2 = -1.6;
  g.f_0 = -3.5;
  g.beta = 1.25;
  g.sigma = 0.05;
  g.epsilon = 0.01;
  g.gamma = 1.0;
  g.u_max = u_max;
  g.phi_initial = 1.0;
  return g;
}

/// The flow gain follows the flow law: kv = 1e-9 for the paper's linear law, the orifice
/// coefficient 2.3e-6 otherwise.
inline smc::runtime::IsmcBacksteppingGains exciter_ismc_gains(
    smc::runtime::ExciterSurface surface = smc::runtime::ExciterSurface::integral,
    smc::runtime::ExciterDifferentiator differentiator = smc::runtime::ExciterDifferentiator::atan_smd,
    smc::runtime::ExciterFlowLaw flow = smc::runtime::ExciterFlowLaw::paper_linear) {
  smc::runtime::IsmcBacksteppingGains g;
  g.surface = surface;
  g.differentiator = differentiator;
  g.flow_law = flow;
  g.mass = 290.0;
  g.damping = 1000.0;
  g.gravity = 9.81;
  g.area_1 = g.area_2 = 0.001311;
  g.volume_1 = g.volume_2 = 3.3e-4;
  g.bulk_modulus = 1.4e9;
  g.flow_gain = flow == smc::runtime::ExciterFlowLaw::paper_linear ? 1e-9 : 2.3e-6;
  g.supply_pressure = 10342502.0;
  g.tank_pressure = 0.0;
  g.n1 = 400.0;
  g.n2 = 40.0;
  g.lambda = 20.0;
  g.rho = 500.0;
  g.phi = 0.01;
  g.k_e = 200.0;
  g.k0 = 1e4;
  g.phi0 = 300.0;
  g.alpha = 3e4;
  g.gamma = 0.05;
  g.tau_d = 2e-3;
  g.levant_l = 2e5;
  g.ts = 1e-4;
  g.u_max = 1.0;
  return g;
}

}  // namespace smc_test
