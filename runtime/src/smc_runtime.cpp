// C API of smcsynth::runtime: thin forwarding to the C++ primitives and controllers.
//
// Controller handles: the caller's struct of doubles holds, at its start, a 64-bit
// marker written by setup (so that a zero-initialised handle is recognised as "not set
// up") and, one double further, the C++ controller object constructed in place.
#include "smc/runtime/smc_runtime.h"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>

#include "smc/runtime/delay_smc.hpp"
#include "smc/runtime/discrete_smc.hpp"
#include "smc/runtime/electropneumatic_smc.hpp"
#include "smc/runtime/friction_drive_control.hpp"
#include "smc/runtime/ismc_backstepping.hpp"
#include "smc/runtime/numeric.hpp"
#include "smc/runtime/pid.hpp"
#include "smc/runtime/version.hpp"

namespace {

namespace rt = smc::runtime;

// ------------------------------------------------------------- storage layout checks

static_assert(rt::kDelaySmcHistoryCapacity == SMC_DELAY_SMC_HISTORY_CAPACITY,
              "the C history capacity must equal the C++ default");
static_assert(sizeof(double) + sizeof(rt::DelaySmc) <= sizeof(smc_delay_smc),
              "SMC_DELAY_SMC_STORAGE_DOUBLES is too small for smc::runtime::DelaySmc");
static_assert(sizeof(double) + sizeof(rt::Pid) <= sizeof(smc_pid),
              "SMC_PID_STORAGE_DOUBLES is too small for smc::runtime::Pid");
static_assert(alignof(rt::DelaySmc) <= alignof(double) && alignof(rt::Pid) <= alignof(double),
              "the controllers must fit the alignment of a double array");
static_assert(std::is_trivially_destructible<rt::DelaySmc>::value &&
                  std::is_trivially_destructible<rt::Pid>::value,
              "a handle is re-initialised in place without running a destructor");
static_assert(sizeof(std::uint64_t) == sizeof(double), "the marker occupies one double");

// The C status values are the C++ enumerators.
static_assert(SMC_DELAY_SMC_OK == static_cast<int>(rt::DelaySmcStatus::ok), "");
static_assert(SMC_DELAY_SMC_NOT_SET_UP == static_cast<int>(rt::DelaySmcStatus::not_set_up), "");
static_assert(SMC_DELAY_SMC_INVALID_KM == static_cast<int>(rt::DelaySmcStatus::invalid_km), "");
static_assert(SMC_DELAY_SMC_INVALID_DEAD_ZONE ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_dead_zone), "");
static_assert(SMC_DELAY_SMC_DEAD_ZONE_ORDER ==
                  static_cast<int>(rt::DelaySmcStatus::dead_zone_order), "");
static_assert(SMC_DELAY_SMC_INVALID_OBSERVER_GAIN ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_observer_gain), "");
static_assert(SMC_DELAY_SMC_INVALID_DELAY_ESTIMATE ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_delay_estimate), "");
static_assert(SMC_DELAY_SMC_DELAY_EXCEEDS_CAPACITY ==
                  static_cast<int>(rt::DelaySmcStatus::delay_exceeds_capacity), "");
static_assert(SMC_DELAY_SMC_INVALID_REACHING_GAIN ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_reaching_gain), "");
static_assert(SMC_DELAY_SMC_INVALID_PROPORTIONAL_GAIN ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_proportional_gain), "");
static_assert(SMC_DELAY_SMC_INVALID_SATURATION ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_saturation), "");
static_assert(SMC_DELAY_SMC_SATURATION_INSIDE_DEAD_ZONE ==
                  static_cast<int>(rt::DelaySmcStatus::saturation_inside_dead_zone), "");
static_assert(SMC_DELAY_SMC_INVALID_SAMPLE_PERIOD ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_sample_period), "");
static_assert(SMC_DELAY_SMC_INVALID_INITIAL_STATE ==
                  static_cast<int>(rt::DelaySmcStatus::invalid_initial_state), "");

static_assert(sizeof(double) + sizeof(rt::DiscreteSmc) <= sizeof(smc_discrete_smc),
              "SMC_DISCRETE_SMC_STORAGE_DOUBLES is too small for smc::runtime::DiscreteSmc");
static_assert(alignof(rt::DiscreteSmc) <= alignof(double) &&
                  std::is_trivially_destructible<rt::DiscreteSmc>::value, "");
static_assert(SMC_DISCRETE_SMC_OK == static_cast<int>(rt::DiscreteSmcStatus::ok), "");
static_assert(SMC_DISCRETE_SMC_NOT_SET_UP == static_cast<int>(rt::DiscreteSmcStatus::not_set_up), "");
static_assert(SMC_DISCRETE_SMC_INVALID_SURFACE == static_cast<int>(rt::DiscreteSmcStatus::invalid_surface), "");
static_assert(SMC_DISCRETE_SMC_INVALID_SAMPLE_PERIOD ==
                  static_cast<int>(rt::DiscreteSmcStatus::invalid_sample_period), "");
static_assert(SMC_DISCRETE_SMC_INVALID_INPUT_GAIN == static_cast<int>(rt::DiscreteSmcStatus::invalid_input_gain), "");
static_assert(SMC_DISCRETE_SMC_INVALID_DRIFT == static_cast<int>(rt::DiscreteSmcStatus::invalid_drift), "");
static_assert(SMC_DISCRETE_SMC_INVALID_BETA == static_cast<int>(rt::DiscreteSmcStatus::invalid_beta), "");
static_assert(SMC_DISCRETE_SMC_INVALID_SIGMA == static_cast<int>(rt::DiscreteSmcStatus::invalid_sigma), "");
static_assert(SMC_DISCRETE_SMC_INVALID_EPSILON == static_cast<int>(rt::DiscreteSmcStatus::invalid_epsilon), "");
static_assert(SMC_DISCRETE_SMC_INVALID_GAMMA == static_cast<int>(rt::DiscreteSmcStatus::invalid_gamma), "");
static_assert(SMC_DISCRETE_SMC_INVALID_OUTPUT_LIMIT ==
                  static_cast<int>(rt::DiscreteSmcStatus::invalid_output_limit), "");
static_assert(SMC_DISCRETE_SMC_INVALID_INITIAL_LAYER ==
                  static_cast<int>(rt::DiscreteSmcStatus::invalid_initial_layer), "");
static_assert(SMC_PID_OK == static_cast<int>(rt::PidStatus::ok), "");
static_assert(SMC_PID_NOT_SET_UP == static_cast<int>(rt::PidStatus::not_set_up), "");
static_assert(SMC_PID_INVALID_PROPORTIONAL_GAIN ==
                  static_cast<int>(rt::PidStatus::invalid_proportional_gain), "");
static_assert(SMC_PID_INVALID_INTEGRAL_GAIN ==
                  static_cast<int>(rt::PidStatus::invalid_integral_gain), "");
static_assert(SMC_PID_INVALID_DERIVATIVE_GAIN ==
                  static_cast<int>(rt::PidStatus::invalid_derivative_gain), "");
static_assert(SMC_PID_INVALID_DERIVATIVE_FILTER ==
                  static_cast<int>(rt::PidStatus::invalid_derivative_filter), "");
static_assert(SMC_PID_INVALID_TRACKING_TIME ==
                  static_cast<int>(rt::PidStatus::invalid_tracking_time), "");
static_assert(SMC_PID_INVALID_OUTPUT_LIMITS ==
                  static_cast<int>(rt::PidStatus::invalid_output_limits), "");
static_assert(SMC_PID_INVALID_SAMPLE_PERIOD ==
                  static_cast<int>(rt::PidStatus::invalid_sample_period), "");
static_assert(SMC_PID_INVALID_INITIAL_INTEGRAL ==
                  static_cast<int>(rt::PidStatus::invalid_initial_integral), "");

static_assert(sizeof(double) + sizeof(rt::FrictionDriveControl) <= sizeof(smc_friction_drive),
              "SMC_FRICTION_DRIVE_STORAGE_DOUBLES is too small for smc::runtime::FrictionDriveControl");
static_assert(alignof(rt::FrictionDriveControl) <= alignof(double) &&
                  std::is_trivially_destructible<rt::FrictionDriveControl>::value, "");
static_assert(SMC_FRICTION_DRIVE_LAW_KINEMATIC == static_cast<int>(rt::FrictionDriveLaw::kinematic), "");
static_assert(SMC_FRICTION_DRIVE_LAW_MASTER_SLAVE == static_cast<int>(rt::FrictionDriveLaw::master_slave), "");
static_assert(SMC_FRICTION_DRIVE_LAW_ROBUST == static_cast<int>(rt::FrictionDriveLaw::robust), "");
static_assert(SMC_FRICTION_DRIVE_OK == static_cast<int>(rt::FrictionDriveStatus::ok), "");
static_assert(SMC_FRICTION_DRIVE_NOT_SET_UP == static_cast<int>(rt::FrictionDriveStatus::not_set_up), "");
static_assert(SMC_FRICTION_DRIVE_INVALID_LAW == static_cast<int>(rt::FrictionDriveStatus::invalid_law), "");
static_assert(SMC_FRICTION_DRIVE_INVALID_K == static_cast<int>(rt::FrictionDriveStatus::invalid_k), "");
static_assert(SMC_FRICTION_DRIVE_INVALID_KP == static_cast<int>(rt::FrictionDriveStatus::invalid_kp), "");
static_assert(SMC_FRICTION_DRIVE_INVALID_KI == static_cast<int>(rt::FrictionDriveStatus::invalid_ki), "");
static_assert(SMC_FRICTION_DRIVE_INVALID_RADIUS == static_cast<int>(rt::FrictionDriveStatus::invalid_radius), "");
static_assert(SMC_FRICTION_DRIVE_INVALID_SAMPLE_PERIOD ==
                  static_cast<int>(rt::FrictionDriveStatus::invalid_sample_period), "");
static_assert(SMC_FRICTION_DRIVE_INVALID_OUTPUT_LIMIT ==
                  static_cast<int>(rt::FrictionDriveStatus::invalid_output_limit), "");

static_assert(sizeof(double) + sizeof(rt::IsmcBackstepping) <= sizeof(smc_ismc_backstepping),
              "SMC_ISMC_BACKSTEPPING_STORAGE_DOUBLES is too small for smc::runtime::IsmcBackstepping");
static_assert(alignof(rt::IsmcBackstepping) <= alignof(double) &&
                  std::is_trivially_destructible<rt::IsmcBackstepping>::value, "");
static_assert(SMC_EXCITER_SURFACE_CONVENTIONAL == static_cast<int>(rt::ExciterSurface::conventional), "");
static_assert(SMC_EXCITER_DIFFERENTIATOR_LEVANT == static_cast<int>(rt::ExciterDifferentiator::levant), "");
static_assert(SMC_EXCITER_FLOW_ORIFICE == static_cast<int>(rt::ExciterFlowLaw::orifice), "");
static_assert(SMC_ISMC_BACKSTEPPING_NOT_SET_UP == static_cast<int>(rt::IsmcBacksteppingStatus::not_set_up), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_MODE == static_cast<int>(rt::IsmcBacksteppingStatus::invalid_mode), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_MODEL == static_cast<int>(rt::IsmcBacksteppingStatus::invalid_model), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_SURFACE == static_cast<int>(rt::IsmcBacksteppingStatus::invalid_surface), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_SWITCHING ==
                  static_cast<int>(rt::IsmcBacksteppingStatus::invalid_switching), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_BACKSTEPPING ==
                  static_cast<int>(rt::IsmcBacksteppingStatus::invalid_backstepping), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_DIFFERENTIATOR ==
                  static_cast<int>(rt::IsmcBacksteppingStatus::invalid_differentiator), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_SAMPLE_PERIOD ==
                  static_cast<int>(rt::IsmcBacksteppingStatus::invalid_sample_period), "");
static_assert(SMC_ISMC_BACKSTEPPING_INVALID_OUTPUT_LIMIT ==
                  static_cast<int>(rt::IsmcBacksteppingStatus::invalid_output_limit), "");

// ------------------------------------------------------------------------- handles

static_assert(sizeof(double) + sizeof(rt::ElectropneumaticSmc) <= sizeof(smc_electropneumatic),
              "SMC_ELECTROPNEUMATIC_STORAGE_DOUBLES is too small for smc::runtime::ElectropneumaticSmc");
static_assert(alignof(rt::ElectropneumaticSmc) <= alignof(double) &&
                  std::is_trivially_destructible<rt::ElectropneumaticSmc>::value, "");
static_assert(SMC_PNEUMATIC_LAW_ADAPTIVE_SMC == static_cast<int>(rt::PneumaticLaw::adaptive_smc), "");
static_assert(SMC_ELECTROPNEUMATIC_NOT_SET_UP == static_cast<int>(rt::ElectropneumaticSmcStatus::not_set_up), "");
static_assert(SMC_ELECTROPNEUMATIC_INVALID_FLOW_MODEL ==
                  static_cast<int>(rt::ElectropneumaticSmcStatus::invalid_flow_model), "");
static_assert(SMC_ELECTROPNEUMATIC_INVALID_ADAPTATION ==
                  static_cast<int>(rt::ElectropneumaticSmcStatus::invalid_adaptation), "");
static_assert(SMC_ELECTROPNEUMATIC_INVALID_OUTPUT_LIMIT ==
                  static_cast<int>(rt::ElectropneumaticSmcStatus::invalid_output_limit), "");

constexpr std::uint64_t kDelaySmcMarker = 0x534d4344454c4159ULL;  // "SMCDELAY"
constexpr std::uint64_t kPidMarker = 0x534d435049444354ULL;       // "SMCPIDCT"
constexpr std::uint64_t kDiscreteSmcMarker = 0x534d434453534d43ULL;  // "SMCDSSMC"
constexpr std::uint64_t kFrictionDriveMarker = 0x534d434652445256ULL;  // "SMCFRDRV"
constexpr std::uint64_t kIsmcBacksteppingMarker = 0x534d434953424b53ULL;  // "SMCISBKS"
constexpr std::uint64_t kElectropneumaticMarker = 0x534d43454c504e4dULL;  // "SMCELPNM"

bool has_marker(const double* storage, std::uint64_t marker) {
  std::uint64_t word = 0;
  std::memcpy(&word, storage, sizeof word);
  return word == marker;
}

void write_marker(double* storage, std::uint64_t marker) {
  std::memcpy(storage, &marker, sizeof marker);
}

// The controller object of a set-up handle, or nullptr.
template <class Controller, class Handle>
Controller* object(Handle* handle, std::uint64_t marker) {
  if (handle == nullptr || !has_marker(handle->storage_, marker)) {
    return nullptr;
  }
  return std::launder(reinterpret_cast<Controller*>(handle->storage_ + 1));
}

template <class Controller, class Handle>
const Controller* object(const Handle* handle, std::uint64_t marker) {
  if (handle == nullptr || !has_marker(handle->storage_, marker)) {
    return nullptr;
  }
  return std::launder(reinterpret_cast<const Controller*>(handle->storage_ + 1));
}

// Constructs a fresh controller in the handle (any previous content is discarded).
template <class Controller, class Handle>
Controller* construct(Handle* handle, std::uint64_t marker) {
  Controller* c = ::new (static_cast<void*>(handle->storage_ + 1)) Controller();
  write_marker(handle->storage_, marker);
  return c;
}

rt::DelaySmcGains to_cpp(const smc_delay_smc_gains& g) {
  rt::DelaySmcGains out;
  out.km = g.km;
  out.c0 = g.c0;
  out.c1 = g.c1;
  out.e = g.e;
  out.h_hat = g.h_hat;
  out.a = g.a;
  out.m1 = g.m1;
  out.u_max = g.u_max;
  out.ts = g.ts;
  out.x_hat_initial = g.x_hat_initial;
  return out;
}

rt::DiscreteSmcGains to_cpp(const smc_discrete_smc_gains& g) {
  rt::DiscreteSmcGains out;
  out.c1 = g.c1;
  out.c2 = g.c2;
  out.ts = g.ts;
  out.g = g.g;
  out.f_x3 = g.f_x3;
  out.f_x2 = g.f_x2;
  out.f_x2x3 = g.f_x2x3;
  out.f_x2x2 = g.f_x2x2;
  out.f_0 = g.f_0;
  out.beta = g.beta;
  out.sigma = g.sigma;
  out.epsilon = g.epsilon;
  out.gamma = g.gamma;
  out.u_max = g.u_max;
  out.phi_initial = g.phi_initial;
  return out;
}

rt::FrictionDriveGains to_cpp(const smc_friction_drive_gains& g) {
  rt::FrictionDriveGains out;
  out.law = static_cast<rt::FrictionDriveLaw>(g.law);
  out.k = g.k;
  out.kp = g.kp;
  out.ki = g.ki;
  out.master_radius = g.master_radius;
  out.slave_radius = g.slave_radius;
  out.ts = g.ts;
  out.u_max = g.u_max;
  return out;
}

rt::ElectropneumaticSmcGains to_cpp(const smc_electropneumatic_gains& g) {
  rt::ElectropneumaticSmcGains out;
  out.law = static_cast<rt::PneumaticLaw>(g.law);
  out.mass = g.mass;
  out.area_p = g.area_p;
  out.area_n = g.area_n;
  out.dead_volume_p = g.dead_volume_p;
  out.dead_volume_n = g.dead_volume_n;
  out.stroke = g.stroke;
  out.polytropic_index = g.polytropic_index;
  out.gas_constant = g.gas_constant;
  out.temperature = g.temperature;
  out.viscous_friction = g.viscous_friction;
  out.atmospheric_pressure = g.atmospheric_pressure;
  out.pressure_center = g.pressure_center;
  out.pressure_half_range = g.pressure_half_range;
  out.psi_min = g.psi_min;
  out.flow_p.phi[0] = g.flow_p_phi_0;
  out.flow_p.phi[1] = g.flow_p_phi_1;
  out.flow_p.phi[2] = g.flow_p_phi_2;
  out.flow_p.phi[3] = g.flow_p_phi_3;
  out.flow_p.phi[4] = g.flow_p_phi_4;
  out.flow_p.phi[5] = g.flow_p_phi_5;
  out.flow_p.psi_fill[0] = g.flow_p_psi_fill_0;
  out.flow_p.psi_fill[1] = g.flow_p_psi_fill_1;
  out.flow_p.psi_fill[2] = g.flow_p_psi_fill_2;
  out.flow_p.psi_fill[3] = g.flow_p_psi_fill_3;
  out.flow_p.psi_fill[4] = g.flow_p_psi_fill_4;
  out.flow_p.psi_fill[5] = g.flow_p_psi_fill_5;
  out.flow_p.psi_exhaust[0] = g.flow_p_psi_exhaust_0;
  out.flow_p.psi_exhaust[1] = g.flow_p_psi_exhaust_1;
  out.flow_p.psi_exhaust[2] = g.flow_p_psi_exhaust_2;
  out.flow_p.psi_exhaust[3] = g.flow_p_psi_exhaust_3;
  out.flow_p.psi_exhaust[4] = g.flow_p_psi_exhaust_4;
  out.flow_p.psi_exhaust[5] = g.flow_p_psi_exhaust_5;
  out.flow_n.phi[0] = g.flow_n_phi_0;
  out.flow_n.phi[1] = g.flow_n_phi_1;
  out.flow_n.phi[2] = g.flow_n_phi_2;
  out.flow_n.phi[3] = g.flow_n_phi_3;
  out.flow_n.phi[4] = g.flow_n_phi_4;
  out.flow_n.phi[5] = g.flow_n_phi_5;
  out.flow_n.psi_fill[0] = g.flow_n_psi_fill_0;
  out.flow_n.psi_fill[1] = g.flow_n_psi_fill_1;
  out.flow_n.psi_fill[2] = g.flow_n_psi_fill_2;
  out.flow_n.psi_fill[3] = g.flow_n_psi_fill_3;
  out.flow_n.psi_fill[4] = g.flow_n_psi_fill_4;
  out.flow_n.psi_fill[5] = g.flow_n_psi_fill_5;
  out.flow_n.psi_exhaust[0] = g.flow_n_psi_exhaust_0;
  out.flow_n.psi_exhaust[1] = g.flow_n_psi_exhaust_1;
  out.flow_n.psi_exhaust[2] = g.flow_n_psi_exhaust_2;
  out.flow_n.psi_exhaust[3] = g.flow_n_psi_exhaust_3;
  out.flow_n.psi_exhaust[4] = g.flow_n_psi_exhaust_4;
  out.flow_n.psi_exhaust[5] = g.flow_n_psi_exhaust_5;
  out.c1 = g.c1;
  out.c2 = g.c2;
  out.eta1 = g.eta1;
  out.eta2 = g.eta2;
  out.layer1 = g.layer1;
  out.layer2 = g.layer2;
  out.kp1 = g.kp1;
  out.kd1 = g.kd1;
  out.kp2 = g.kp2;
  out.kd2 = g.kd2;
  out.gamma_kp1 = g.gamma_kp1;
  out.gamma_kd1 = g.gamma_kd1;
  out.gamma_kp2 = g.gamma_kp2;
  out.gamma_kd2 = g.gamma_kd2;
  out.theta_bound1 = g.theta_bound1;
  out.theta_bound2 = g.theta_bound2;
  out.gamma_c1 = g.gamma_c1;
  out.gamma_c2 = g.gamma_c2;
  out.c1_min = g.c1_min;
  out.c1_max = g.c1_max;
  out.c2_min = g.c2_min;
  out.c2_max = g.c2_max;
  out.sdot_filter = g.sdot_filter;
  out.ts = g.ts;
  out.u_max = g.u_max;
  return out;
}

rt::IsmcBacksteppingGains to_cpp(const smc_ismc_backstepping_gains& g) {
  rt::IsmcBacksteppingGains out;
  out.surface = static_cast<rt::ExciterSurface>(g.surface);
  out.differentiator = static_cast<rt::ExciterDifferentiator>(g.differentiator);
  out.flow_law = static_cast<rt::ExciterFlowLaw>(g.flow_law);
  out.mass = g.mass;
  out.damping = g.damping;
  out.gravity = g.gravity;
  out.area_1 = g.area_1;
  out.area_2 = g.area_2;
  out.volume_1 = g.volume_1;
  out.volume_2 = g.volume_2;
  out.bulk_modulus = g.bulk_modulus;
  out.flow_gain = g.flow_gain;
  out.supply_pressure = g.supply_pressure;
  out.tank_pressure = g.tank_pressure;
  out.n1 = g.n1;
  out.n2 = g.n2;
  out.lambda = g.lambda;
  out.rho = g.rho;
  out.phi = g.phi;
  out.k_e = g.k_e;
  out.k0 = g.k0;
  out.phi0 = g.phi0;
  out.alpha = g.alpha;
  out.gamma = g.gamma;
  out.tau_d = g.tau_d;
  out.levant_l = g.levant_l;
  out.ts = g.ts;
  out.u_max = g.u_max;
  return out;
}

rt::PidGains to_cpp(const smc_pid_gains& g) {
  rt::PidGains out;
  out.kp = g.kp;
  out.ki = g.ki;
  out.kd = g.kd;
  out.derivative_filter_time = g.derivative_filter_time;
  out.tracking_time = g.tracking_time;
  out.u_min = g.u_min;
  out.u_max = g.u_max;
  out.ts = g.ts;
  out.integral_initial = g.integral_initial;
  return out;
}

}  // namespace

extern "C" {

const char* smc_runtime_version(void) { return smc::runtime::kVersionString; }
int smc_runtime_version_major(void) { return smc::runtime::kVersionMajor; }
int smc_runtime_version_minor(void) { return smc::runtime::kVersionMinor; }
int smc_runtime_version_patch(void) { return smc::runtime::kVersionPatch; }

double smc_saturate(double x, double lo, double hi) { return smc::runtime::saturate(x, lo, hi); }
double smc_sat_unit(double y) { return smc::runtime::sat_unit(y); }
double smc_boundary_layer(double s, double phi) { return smc::runtime::boundary_layer(s, phi); }
double smc_sign_band(double x, double band) { return smc::runtime::sign_band(x, band); }
double smc_finite_or(double x, double fallback) { return smc::runtime::finite_or(x, fallback); }
int smc_is_finite(double x) { return smc::runtime::is_finite(x) ? 1 : 0; }

// ------------------------------------------------------------------- delay SMC

int smc_delay_smc_setup(smc_delay_smc* controller, const smc_delay_smc_gains* gains) {
  if (controller == nullptr) {
    return SMC_DELAY_SMC_NULL_ARGUMENT;
  }
  rt::DelaySmc* c = construct<rt::DelaySmc>(controller, kDelaySmcMarker);
  if (gains == nullptr) {
    return SMC_DELAY_SMC_NULL_ARGUMENT;  // constructed, not set up: step gives 0 + fault
  }
  return static_cast<int>(c->setup(to_cpp(*gains)));
}

double smc_delay_smc_step(smc_delay_smc* controller, double measurement, double reference) {
  rt::DelaySmc* c = object<rt::DelaySmc>(controller, kDelaySmcMarker);
  return c == nullptr ? 0.0 : c->step(measurement, reference);
}

void smc_delay_smc_reset(smc_delay_smc* controller) {
  if (rt::DelaySmc* c = object<rt::DelaySmc>(controller, kDelaySmcMarker)) {
    c->reset();
  }
}

int smc_delay_smc_fault(const smc_delay_smc* controller) {
  const rt::DelaySmc* c = object<rt::DelaySmc>(controller, kDelaySmcMarker);
  return c == nullptr || c->fault() ? 1 : 0;
}

double smc_delay_smc_sliding_variable(const smc_delay_smc* controller) {
  const rt::DelaySmc* c = object<rt::DelaySmc>(controller, kDelaySmcMarker);
  return c == nullptr ? 0.0 : c->sliding_variable();
}

double smc_delay_smc_predictor_state(const smc_delay_smc* controller) {
  const rt::DelaySmc* c = object<rt::DelaySmc>(controller, kDelaySmcMarker);
  return c == nullptr ? 0.0 : c->predictor_state();
}

const char* smc_delay_smc_status_string(int status) {
  if (status == SMC_DELAY_SMC_NULL_ARGUMENT) {
    return "null_argument";
  }
  return rt::to_string(static_cast<rt::DelaySmcStatus>(status));
}

// ------------------------------------------------------------------------- PID

int smc_pid_setup(smc_pid* controller, const smc_pid_gains* gains) {
  if (controller == nullptr) {
    return SMC_PID_NULL_ARGUMENT;
  }
  rt::Pid* c = construct<rt::Pid>(controller, kPidMarker);
  if (gains == nullptr) {
    return SMC_PID_NULL_ARGUMENT;
  }
  return static_cast<int>(c->setup(to_cpp(*gains)));
}

double smc_pid_step(smc_pid* controller, double measurement, double reference) {
  rt::Pid* c = object<rt::Pid>(controller, kPidMarker);
  return c == nullptr ? 0.0 : c->step(measurement, reference);
}

void smc_pid_reset(smc_pid* controller) {
  if (rt::Pid* c = object<rt::Pid>(controller, kPidMarker)) {
    c->reset();
  }
}

int smc_pid_fault(const smc_pid* controller) {
  const rt::Pid* c = object<rt::Pid>(controller, kPidMarker);
  return c == nullptr || c->fault() ? 1 : 0;
}

double smc_pid_integral(const smc_pid* controller) {
  const rt::Pid* c = object<rt::Pid>(controller, kPidMarker);
  return c == nullptr ? 0.0 : c->integral();
}

const char* smc_pid_status_string(int status) {
  if (status == SMC_PID_NULL_ARGUMENT) {
    return "null_argument";
  }
  return rt::to_string(static_cast<rt::PidStatus>(status));
}

// ------------------------------------------------------------------------- discrete SMC

int smc_discrete_smc_setup(smc_discrete_smc* controller, const smc_discrete_smc_gains* gains) {
  if (controller == nullptr) {
    return SMC_DISCRETE_SMC_NULL_ARGUMENT;
  }
  rt::DiscreteSmc* c = construct<rt::DiscreteSmc>(controller, kDiscreteSmcMarker);
  if (gains == nullptr) {
    return SMC_DISCRETE_SMC_NULL_ARGUMENT;
  }
  return static_cast<int>(c->setup(to_cpp(*gains)));
}

double smc_discrete_smc_step(smc_discrete_smc* controller, const double* x, const double* xd,
                             const double* xd_next) {
  rt::DiscreteSmc* c = object<rt::DiscreteSmc>(controller, kDiscreteSmcMarker);
  if (c == nullptr) {
    return 0.0;
  }
  if (x == nullptr || xd == nullptr || xd_next == nullptr) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return c->step({nan, nan, nan}, {nan, nan, nan}, {nan, nan, nan});  // a hold sample: 0 + fault
  }
  return c->step({x[0], x[1], x[2]}, {xd[0], xd[1], xd[2]}, {xd_next[0], xd_next[1], xd_next[2]});
}

void smc_discrete_smc_reset(smc_discrete_smc* controller) {
  if (rt::DiscreteSmc* c = object<rt::DiscreteSmc>(controller, kDiscreteSmcMarker)) {
    c->reset();
  }
}

int smc_discrete_smc_fault(const smc_discrete_smc* controller) {
  const rt::DiscreteSmc* c = object<rt::DiscreteSmc>(controller, kDiscreteSmcMarker);
  return c == nullptr || c->fault() ? 1 : 0;
}

double smc_discrete_smc_surface(const smc_discrete_smc* controller) {
  const rt::DiscreteSmc* c = object<rt::DiscreteSmc>(controller, kDiscreteSmcMarker);
  return c == nullptr ? 0.0 : c->surface_value();
}

double smc_discrete_smc_layer_width(const smc_discrete_smc* controller) {
  const rt::DiscreteSmc* c = object<rt::DiscreteSmc>(controller, kDiscreteSmcMarker);
  return c == nullptr ? 0.0 : c->layer_width();
}

const char* smc_discrete_smc_status_string(int status) {
  if (status == SMC_DISCRETE_SMC_NULL_ARGUMENT) {
    return "null_argument";
  }
  return rt::to_string(static_cast<rt::DiscreteSmcStatus>(status));
}

int smc_friction_drive_setup(smc_friction_drive* controller, const smc_friction_drive_gains* gains) {
  if (controller == nullptr) {
    return SMC_FRICTION_DRIVE_NULL_ARGUMENT;
  }
  rt::FrictionDriveControl* c = construct<rt::FrictionDriveControl>(controller, kFrictionDriveMarker);
  if (gains == nullptr) {
    return SMC_FRICTION_DRIVE_NULL_ARGUMENT;
  }
  return static_cast<int>(c->setup(to_cpp(*gains)));
}

double smc_friction_drive_step(smc_friction_drive* controller, double slave_speed, double master_speed,
                               double desired_speed) {
  rt::FrictionDriveControl* c = object<rt::FrictionDriveControl>(controller, kFrictionDriveMarker);
  return c == nullptr ? 0.0 : c->step(slave_speed, master_speed, desired_speed);
}

void smc_friction_drive_reset(smc_friction_drive* controller) {
  if (rt::FrictionDriveControl* c = object<rt::FrictionDriveControl>(controller, kFrictionDriveMarker)) {
    c->reset();
  }
}

int smc_friction_drive_fault(const smc_friction_drive* controller) {
  const rt::FrictionDriveControl* c = object<rt::FrictionDriveControl>(controller, kFrictionDriveMarker);
  return c == nullptr || c->fault() ? 1 : 0;
}

double smc_friction_drive_integral(const smc_friction_drive* controller) {
  const rt::FrictionDriveControl* c = object<rt::FrictionDriveControl>(controller, kFrictionDriveMarker);
  return c == nullptr ? 0.0 : c->integral();
}

const char* smc_friction_drive_status_string(int status) {
  if (status == SMC_FRICTION_DRIVE_NULL_ARGUMENT) {
    return "null_argument";
  }
  return rt::to_string(static_cast<rt::FrictionDriveStatus>(status));
}

int smc_ismc_backstepping_setup(smc_ismc_backstepping* controller, const smc_ismc_backstepping_gains* gains) {
  if (controller == nullptr) {
    return SMC_ISMC_BACKSTEPPING_NULL_ARGUMENT;
  }
  rt::IsmcBackstepping* c = construct<rt::IsmcBackstepping>(controller, kIsmcBacksteppingMarker);
  if (gains == nullptr) {
    return SMC_ISMC_BACKSTEPPING_NULL_ARGUMENT;
  }
  return static_cast<int>(c->setup(to_cpp(*gains)));
}

double smc_ismc_backstepping_step(smc_ismc_backstepping* controller, const double* x, const double* r) {
  rt::IsmcBackstepping* c = object<rt::IsmcBackstepping>(controller, kIsmcBacksteppingMarker);
  if (c == nullptr) {
    return 0.0;
  }
  if (x == nullptr || r == nullptr) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    return c->step({nan, nan, nan, nan}, {nan, nan, nan});  // a hold sample: 0 + fault
  }
  return c->step({x[0], x[1], x[2], x[3]}, {r[0], r[1], r[2]});
}

void smc_ismc_backstepping_reset(smc_ismc_backstepping* controller) {
  if (rt::IsmcBackstepping* c = object<rt::IsmcBackstepping>(controller, kIsmcBacksteppingMarker)) {
    c->reset();
  }
}

int smc_ismc_backstepping_fault(const smc_ismc_backstepping* controller) {
  const rt::IsmcBackstepping* c = object<rt::IsmcBackstepping>(controller, kIsmcBacksteppingMarker);
  return c == nullptr || c->fault() ? 1 : 0;
}

double smc_ismc_backstepping_sliding_variable(const smc_ismc_backstepping* controller) {
  const rt::IsmcBackstepping* c = object<rt::IsmcBackstepping>(controller, kIsmcBacksteppingMarker);
  return c == nullptr ? 0.0 : c->sliding_variable();
}

double smc_ismc_backstepping_ideal_force(const smc_ismc_backstepping* controller) {
  const rt::IsmcBackstepping* c = object<rt::IsmcBackstepping>(controller, kIsmcBacksteppingMarker);
  return c == nullptr ? 0.0 : c->ideal_force();
}

double smc_ismc_backstepping_force_error(const smc_ismc_backstepping* controller) {
  const rt::IsmcBackstepping* c = object<rt::IsmcBackstepping>(controller, kIsmcBacksteppingMarker);
  return c == nullptr ? 0.0 : c->force_error();
}

const char* smc_ismc_backstepping_status_string(int status) {
  if (status == SMC_ISMC_BACKSTEPPING_NULL_ARGUMENT) {
    return "null_argument";
  }
  return rt::to_string(static_cast<rt::IsmcBacksteppingStatus>(status));
}

int smc_electropneumatic_setup(smc_electropneumatic* controller, const smc_electropneumatic_gains* gains) {
  if (controller == nullptr) {
    return SMC_ELECTROPNEUMATIC_NULL_ARGUMENT;
  }
  rt::ElectropneumaticSmc* c = construct<rt::ElectropneumaticSmc>(controller, kElectropneumaticMarker);
  if (gains == nullptr) {
    return SMC_ELECTROPNEUMATIC_NULL_ARGUMENT;
  }
  return static_cast<int>(c->setup(to_cpp(*gains)));
}

void smc_electropneumatic_step(smc_electropneumatic* controller, const double* x, const double* r, double* u) {
  if (u == nullptr) {
    return;
  }
  u[0] = u[1] = 0.0;
  rt::ElectropneumaticSmc* c = object<rt::ElectropneumaticSmc>(controller, kElectropneumaticMarker);
  if (c == nullptr) {
    return;
  }
  rt::PneumaticCommand out{0.0, 0.0};
  if (x == nullptr || r == nullptr) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    out = c->step({nan, nan, nan, nan}, {nan, nan, nan, nan, nan, nan});  // a hold sample: 0 + fault
  } else {
    out = c->step({x[0], x[1], x[2], x[3]}, {r[0], r[1], r[2], r[3], r[4], r[5]});
  }
  u[0] = out.u_p;
  u[1] = out.u_n;
}

void smc_electropneumatic_reset(smc_electropneumatic* controller) {
  if (rt::ElectropneumaticSmc* c = object<rt::ElectropneumaticSmc>(controller, kElectropneumaticMarker)) {
    c->reset();
  }
}

int smc_electropneumatic_fault(const smc_electropneumatic* controller) {
  const rt::ElectropneumaticSmc* c = object<rt::ElectropneumaticSmc>(controller, kElectropneumaticMarker);
  return c == nullptr || c->fault() ? 1 : 0;
}

void smc_electropneumatic_adapted(const smc_electropneumatic* controller, double* out6) {
  if (out6 == nullptr) {
    return;
  }
  const rt::ElectropneumaticSmc* c = object<rt::ElectropneumaticSmc>(controller, kElectropneumaticMarker);
  const double values[6] = {c ? c->kp1() : 0.0, c ? c->kd1() : 0.0,    c ? c->kp2() : 0.0,
                            c ? c->kd2() : 0.0, c ? c->c1_hat() : 0.0, c ? c->c2_hat() : 0.0};
  for (int i = 0; i < 6; ++i) {
    out6[i] = values[i];
  }
}

const char* smc_electropneumatic_status_string(int status) {
  if (status == SMC_ELECTROPNEUMATIC_NULL_ARGUMENT) {
    return "null_argument";
  }
  return rt::to_string(static_cast<rt::ElectropneumaticSmcStatus>(status));
}

}  // extern "C"
