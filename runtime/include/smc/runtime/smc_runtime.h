/* smc_runtime.h — C API of smcsynth::runtime (C99 and C++ compatible).
 *
 * Firmware written in C links the smcsynth_runtime library and includes this header;
 * the functions forward to the constexpr C++ implementations in
 * smc/runtime/numeric.hpp and have exactly the same semantics (the test suite checks
 * that the two agree, including for NaN and infinite arguments). None of them
 * allocates, blocks or fails: every input, NaN and ±inf included, has a documented
 * result.
 */
#ifndef SMC_RUNTIME_H
#define SMC_RUNTIME_H

#ifdef __cplusplus
extern "C" {
#endif

/* Version of the library that was linked, "MAJOR.MINOR.PATCH" (a static string; the
 * same as smc::runtime::kVersionString of the headers it was built with). */
const char* smc_runtime_version(void);
int smc_runtime_version_major(void);
int smc_runtime_version_minor(void);
int smc_runtime_version_patch(void);

/* Clamp x into [lo, hi]: min(max(x, lo), hi).
 * x = NaN gives the point of [lo, hi] nearest to 0; infinite bounds mean unbounded.
 * Requires lo <= hi and no NaN bound; otherwise returns 0.0. */
double smc_saturate(double x, double lo, double hi);

/* Unit saturation sat(y) = y for |y| <= 1, sign(y) otherwise; sat(NaN) = 0. */
double smc_sat_unit(double y);

/* Boundary-layer switching function sat(s / phi) for phi > 0.
 * phi <= 0 or NaN gives sign(s); s = NaN gives 0; s = +-inf gives +-1. */
double smc_boundary_layer(double s, double phi);

/* Signum with dead band: +1 if x > band, -1 if x < -band, 0 otherwise (and for NaN).
 * A negative or NaN band is treated as 0. */
double smc_sign_band(double x, double band);

/* x if finite, else fallback. */
double smc_finite_or(double x, double fallback);

/* Non-zero iff x is neither NaN nor infinite. */
int smc_is_finite(double x);

/* ---------------------------------------------------------------------------------
 * Controllers. Each one lives in caller-provided storage of a fixed size (a struct of
 * doubles, so it may be static, on the stack or inside another struct); nothing is
 * allocated. The pattern is the same for every controller:
 *   smc_X_setup(&c, &gains)        validates the gains; returns 0 (SMC_X_OK) or a status
 *   smc_X_step(&c, y, r)           one sample period -> command (never NaN)
 *   smc_X_fault(&c)                non-zero after a hold sample (sticky until reset)
 *   smc_X_reset(&c)                restart from the initial state, clear the fault
 * Call setup before anything else, or zero-initialise the struct first (e.g. `= {0}`
 * or static storage): a zero-initialised or failed-setup controller returns 0 from
 * step and reports a fault. A NULL pointer is accepted everywhere (setup returns
 * *_NULL_ARGUMENT, step returns 0, fault returns 1).
 * The semantics are those of the C++ classes smc::runtime::DelaySmc and
 * smc::runtime::Pid, smc::runtime::DiscreteSmc (smc/runtime/delay_smc.hpp, smc/runtime/pid.hpp,
 * smc/runtime/discrete_smc.hpp).
 * ------------------------------------------------------------------------------- */

/* Delay-compensating sliding-mode controller (spray-boom valve, seed 000):
 *   predictor (21)  xh[k+1] = xh[k] + Ts (Km fd(u_k) + E c_k),
 *                   c_k = x1(t_k - h) - xh(t_k - h_hat)   (history, linear interpolation)
 *   surface (22)    s_k = xh[k] - xd
 *   reaching (30)   u_k = sat(-(c1 + (E |c_k| + a)/Km) sign(s_k) - m1 s_k), sign(0) = 0
 * fd is the dead zone fd(u) = u - c0 sign(u) for |u| > c1, 0 otherwise.
 * step(measurement = x1(t - h) [deg], reference = xd [deg]) -> motor voltage [V].
 * A non-finite measurement or reference gives 0 V and sets the fault flag. */

/* Largest h_hat / ts is SMC_DELAY_SMC_HISTORY_CAPACITY - 1 samples (1.023 s at 1 kHz). */
#define SMC_DELAY_SMC_HISTORY_CAPACITY 1024
#define SMC_DELAY_SMC_STORAGE_DOUBLES 1060

typedef struct smc_delay_smc_gains {
  double km;            /* Km [deg/(V s)], > 0 */
  double c0;            /* dead-zone offset c0 [V], >= 0 */
  double c1;            /* dead-zone width c1 [V], >= c0 */
  double e;             /* observer gain E [1/s], > 0 */
  double h_hat;         /* delay estimate [s], >= 0, h_hat/ts <= capacity - 1 */
  double a;             /* reaching rate a [deg/s], > 0 */
  double m1;            /* proportional reaching gain m1 [V/deg], >= 0 */
  double u_max;         /* command saturation [V], > c1 */
  double ts;            /* sample period [s], > 0 */
  double x_hat_initial; /* initial predictor state [deg], finite */
} smc_delay_smc_gains;

typedef struct smc_delay_smc {
  double storage_[SMC_DELAY_SMC_STORAGE_DOUBLES]; /* opaque */
} smc_delay_smc;

/* Status codes of smc_delay_smc_setup (the values of smc::runtime::DelaySmcStatus). */
enum {
  SMC_DELAY_SMC_NULL_ARGUMENT = -1,
  SMC_DELAY_SMC_OK = 0,
  SMC_DELAY_SMC_NOT_SET_UP = 1,
  SMC_DELAY_SMC_INVALID_KM = 2,
  SMC_DELAY_SMC_INVALID_DEAD_ZONE = 3,
  SMC_DELAY_SMC_DEAD_ZONE_ORDER = 4,
  SMC_DELAY_SMC_INVALID_OBSERVER_GAIN = 5,
  SMC_DELAY_SMC_INVALID_DELAY_ESTIMATE = 6,
  SMC_DELAY_SMC_DELAY_EXCEEDS_CAPACITY = 7,
  SMC_DELAY_SMC_INVALID_REACHING_GAIN = 8,
  SMC_DELAY_SMC_INVALID_PROPORTIONAL_GAIN = 9,
  SMC_DELAY_SMC_INVALID_SATURATION = 10,
  SMC_DELAY_SMC_SATURATION_INSIDE_DEAD_ZONE = 11,
  SMC_DELAY_SMC_INVALID_SAMPLE_PERIOD = 12,
  SMC_DELAY_SMC_INVALID_INITIAL_STATE = 13
};

int smc_delay_smc_setup(smc_delay_smc* controller, const smc_delay_smc_gains* gains);
double smc_delay_smc_step(smc_delay_smc* controller, double measurement, double reference);
void smc_delay_smc_reset(smc_delay_smc* controller);
int smc_delay_smc_fault(const smc_delay_smc* controller);
/* s of the last valid sample [deg] and the predictor state for the next sample [deg];
 * 0 for a NULL or never set-up controller. */
double smc_delay_smc_sliding_variable(const smc_delay_smc* controller);
double smc_delay_smc_predictor_state(const smc_delay_smc* controller);
/* Name of a status code ("ok", "invalid_km", ..., "null_argument", "unknown"). */
const char* smc_delay_smc_status_string(int status);

/* PID with back-calculation anti-windup and a filtered derivative on the measurement:
 *   D_k     = Tf/(Tf+Ts) D_{k-1} - kd/(Tf+Ts) (y_k - y_{k-1})
 *   v_k     = kp (r_k - y_k) + I_k + D_k,   u_k = min(max(v_k, u_min), u_max)
 *   I_{k+1} = I_k + Ts ki (r_k - y_k) + (Ts/Tt) (u_k - v_k)
 * A non-finite input gives the point of [u_min, u_max] nearest to 0 and sets the fault. */
#define SMC_PID_STORAGE_DOUBLES 24

typedef struct smc_pid_gains {
  double kp;                     /* >= 0 */
  double ki;                     /* >= 0 (0: no integrator) */
  double kd;                     /* >= 0 */
  double derivative_filter_time; /* Tf [s]; > 0 when kd > 0 */
  double tracking_time;          /* Tt [s]; >= ts when ki > 0 */
  double u_min;                  /* finite, < u_max */
  double u_max;                  /* finite */
  double ts;                     /* sample period [s], > 0 */
  double integral_initial;       /* in [u_min, u_max] */
} smc_pid_gains;

typedef struct smc_pid {
  double storage_[SMC_PID_STORAGE_DOUBLES]; /* opaque */
} smc_pid;

/* Status codes of smc_pid_setup (the values of smc::runtime::PidStatus). */
enum {
  SMC_PID_NULL_ARGUMENT = -1,
  SMC_PID_OK = 0,
  SMC_PID_NOT_SET_UP = 1,
  SMC_PID_INVALID_PROPORTIONAL_GAIN = 2,
  SMC_PID_INVALID_INTEGRAL_GAIN = 3,
  SMC_PID_INVALID_DERIVATIVE_GAIN = 4,
  SMC_PID_INVALID_DERIVATIVE_FILTER = 5,
  SMC_PID_INVALID_TRACKING_TIME = 6,
  SMC_PID_INVALID_OUTPUT_LIMITS = 7,
  SMC_PID_INVALID_SAMPLE_PERIOD = 8,
  SMC_PID_INVALID_INITIAL_INTEGRAL = 9
};

int smc_pid_setup(smc_pid* controller, const smc_pid_gains* gains);
double smc_pid_step(smc_pid* controller, double measurement, double reference);
void smc_pid_reset(smc_pid* controller);
int smc_pid_fault(const smc_pid* controller);
/* Integrator state for the next sample; 0 for a NULL or never set-up controller. */
double smc_pid_integral(const smc_pid* controller);
const char* smc_pid_status_string(int status);

/* Misawa's discrete sliding-mode controller of seed 001 (smc/runtime/discrete_smc.hpp):
 *   S = c1 (xd1 - x1) + c2 (xd2 - x2) + (xd3 - x3)
 *   p = [S + C (xd(k+1) - xd(k)) - ts C f(x)] / g
 *   u = a p + [b |p| + beta K / |g|] sat(S / phi) sign(g),  clipped to +-u_max
 * with an adaptive layer phi that is invariant for gamma = 1. States and references are
 * 3-vectors (position, velocity, acceleration). A non-finite input gives 0 and the fault. */
#define SMC_DISCRETE_SMC_STORAGE_DOUBLES 28

typedef struct smc_discrete_smc_gains {
  double c1;          /* > 0 */
  double c2;          /* > 0 */
  double ts;          /* sample period [s], > 0 */
  double g;           /* nominal input gain of S, != 0 */
  double f_x3;        /* nominal drift f3 = f_x3 x3 + f_x2 x2 */
  double f_x2;        /*   + (f_x2x3 x2 x3 + f_x2x2 x2^2 + f_0) sign(x2) */
  double f_x2x3;
  double f_x2x2;
  double f_0;
  double beta;        /* 1 <= beta < sqrt(3) */
  double sigma;       /* >= 0 */
  double epsilon;     /* > 0 */
  double gamma;       /* in (0, 1] */
  double u_max;       /* > 0 */
  double phi_initial; /* > 0 */
} smc_discrete_smc_gains;

typedef struct smc_discrete_smc {
  double storage_[SMC_DISCRETE_SMC_STORAGE_DOUBLES]; /* opaque */
} smc_discrete_smc;

/* Status codes of smc_discrete_smc_setup (the values of smc::runtime::DiscreteSmcStatus). */
enum {
  SMC_DISCRETE_SMC_NULL_ARGUMENT = -1,
  SMC_DISCRETE_SMC_OK = 0,
  SMC_DISCRETE_SMC_NOT_SET_UP = 1,
  SMC_DISCRETE_SMC_INVALID_SURFACE = 2,
  SMC_DISCRETE_SMC_INVALID_SAMPLE_PERIOD = 3,
  SMC_DISCRETE_SMC_INVALID_INPUT_GAIN = 4,
  SMC_DISCRETE_SMC_INVALID_DRIFT = 5,
  SMC_DISCRETE_SMC_INVALID_BETA = 6,
  SMC_DISCRETE_SMC_INVALID_SIGMA = 7,
  SMC_DISCRETE_SMC_INVALID_EPSILON = 8,
  SMC_DISCRETE_SMC_INVALID_GAMMA = 9,
  SMC_DISCRETE_SMC_INVALID_OUTPUT_LIMIT = 10,
  SMC_DISCRETE_SMC_INVALID_INITIAL_LAYER = 11
};

int smc_discrete_smc_setup(smc_discrete_smc* controller, const smc_discrete_smc_gains* gains);
/* x, xd, xd_next: arrays of 3 (NULL gives 0 and the fault). */
double smc_discrete_smc_step(smc_discrete_smc* controller, const double* x, const double* xd,
                             const double* xd_next);
void smc_discrete_smc_reset(smc_discrete_smc* controller);
int smc_discrete_smc_fault(const smc_discrete_smc* controller);
/* S of the last valid sample and the layer width for the next one; 0 if not set up. */
double smc_discrete_smc_surface(const smc_discrete_smc* controller);
double smc_discrete_smc_layer_width(const smc_discrete_smc* controller);
const char* smc_discrete_smc_status_string(int status);

/* Speed control of a friction-driven slave wheel, seed 002 (smc/runtime/friction_drive_control.hpp):
 *   kinematic    (Thm 1):    u = master speed = (r w - k e - ki eta) / rho
 *   master_slave (Thm 2):    u = master torque = -k e1
 *   robust       ((31)-(33)): u = -k e1 - kp e - ki eta
 * with e = w - wd, e1 = w1 - (r/rho) wd, eta = integral of e (conditional integration,
 * |ki eta| bounded by the command range), |u| <= u_max. A non-finite input gives 0 and the fault. */
#define SMC_FRICTION_DRIVE_STORAGE_DOUBLES 20

enum {
  SMC_FRICTION_DRIVE_LAW_KINEMATIC = 0,
  SMC_FRICTION_DRIVE_LAW_MASTER_SLAVE = 1,
  SMC_FRICTION_DRIVE_LAW_ROBUST = 2
};

typedef struct smc_friction_drive_gains {
  int law;              /* SMC_FRICTION_DRIVE_LAW_* */
  double k;             /* > 0 */
  double kp;            /* >= 0, robust law only */
  double ki;            /* robust: > 0; kinematic: >= 0; master_slave: 0 */
  double master_radius; /* rho > 0 [m] */
  double slave_radius;  /* r > 0 [m] */
  double ts;            /* sample period [s], > 0 */
  double u_max;         /* > 0 */
} smc_friction_drive_gains;

typedef struct smc_friction_drive {
  double storage_[SMC_FRICTION_DRIVE_STORAGE_DOUBLES]; /* opaque */
} smc_friction_drive;

/* Status codes of smc_friction_drive_setup (the values of smc::runtime::FrictionDriveStatus). */
enum {
  SMC_FRICTION_DRIVE_NULL_ARGUMENT = -1,
  SMC_FRICTION_DRIVE_OK = 0,
  SMC_FRICTION_DRIVE_NOT_SET_UP = 1,
  SMC_FRICTION_DRIVE_INVALID_LAW = 2,
  SMC_FRICTION_DRIVE_INVALID_K = 3,
  SMC_FRICTION_DRIVE_INVALID_KP = 4,
  SMC_FRICTION_DRIVE_INVALID_KI = 5,
  SMC_FRICTION_DRIVE_INVALID_RADIUS = 6,
  SMC_FRICTION_DRIVE_INVALID_SAMPLE_PERIOD = 7,
  SMC_FRICTION_DRIVE_INVALID_OUTPUT_LIMIT = 8
};

int smc_friction_drive_setup(smc_friction_drive* controller, const smc_friction_drive_gains* gains);
double smc_friction_drive_step(smc_friction_drive* controller, double slave_speed, double master_speed,
                               double desired_speed);
void smc_friction_drive_reset(smc_friction_drive* controller);
int smc_friction_drive_fault(const smc_friction_drive* controller);
/* eta for the next sample; 0 if not set up. */
double smc_friction_drive_integral(const smc_friction_drive* controller);
const char* smc_friction_drive_status_string(int status);

/* ISMC + nonstandard backstepping for a hydraulic exciter, seed 003
 * (smc/runtime/ismc_backstepping.hpp): the ideal force u by integral sliding mode
 * (s(0) = 0, boundary layer phi), the valve input uh = (a3 zdot + du/dt - k_e ee -
 * k0 sat(ee/phi0)) / a4(sign), du/dt from the paper's atan differentiator or Levant's. */
#define SMC_ISMC_BACKSTEPPING_STORAGE_DOUBLES 64

enum {
  SMC_EXCITER_SURFACE_INTEGRAL = 0,
  SMC_EXCITER_SURFACE_CONVENTIONAL = 1,
  SMC_EXCITER_DIFFERENTIATOR_ATAN = 0,
  SMC_EXCITER_DIFFERENTIATOR_LEVANT = 1,
  SMC_EXCITER_FLOW_PAPER_LINEAR = 0,
  SMC_EXCITER_FLOW_ORIFICE = 1
};

typedef struct smc_ismc_backstepping_gains {
  int surface;            /* SMC_EXCITER_SURFACE_* */
  int differentiator;     /* SMC_EXCITER_DIFFERENTIATOR_* */
  int flow_law;           /* SMC_EXCITER_FLOW_* */
  double mass;            /* m [kg] */
  double damping;         /* c [N s/m] */
  double gravity;         /* g [m/s^2] */
  double area_1;          /* A1 [m^2] */
  double area_2;          /* A2 [m^2] */
  double volume_1;        /* V01 [m^3] */
  double volume_2;        /* V02 [m^3] */
  double bulk_modulus;    /* beta [Pa] */
  double flow_gain;       /* kv (linear law) or kv sqrt(Ps/2) (orifice law) */
  double supply_pressure; /* Ps [Pa] */
  double tank_pressure;   /* Pt [Pa] */
  double n1, n2;          /* nominal error dynamics e'' = -n1 e - n2 e' */
  double lambda;          /* conventional surface slope [1/s] */
  double rho, phi;        /* switching gain [N], boundary layer [m/s] */
  double k_e, k0, phi0;   /* backstepping: [1/s], [N/s], [N] */
  double alpha, gamma, tau_d; /* atan differentiator */
  double levant_l;        /* Levant's L [N/s^2] */
  double ts;              /* sample period [s] */
  double u_max;           /* |uh| limit */
} smc_ismc_backstepping_gains;

typedef struct smc_ismc_backstepping {
  double storage_[SMC_ISMC_BACKSTEPPING_STORAGE_DOUBLES]; /* opaque */
} smc_ismc_backstepping;

/* Status codes of smc_ismc_backstepping_setup (the values of IsmcBacksteppingStatus). */
enum {
  SMC_ISMC_BACKSTEPPING_NULL_ARGUMENT = -1,
  SMC_ISMC_BACKSTEPPING_OK = 0,
  SMC_ISMC_BACKSTEPPING_NOT_SET_UP = 1,
  SMC_ISMC_BACKSTEPPING_INVALID_MODE = 2,
  SMC_ISMC_BACKSTEPPING_INVALID_MODEL = 3,
  SMC_ISMC_BACKSTEPPING_INVALID_SURFACE = 4,
  SMC_ISMC_BACKSTEPPING_INVALID_SWITCHING = 5,
  SMC_ISMC_BACKSTEPPING_INVALID_BACKSTEPPING = 6,
  SMC_ISMC_BACKSTEPPING_INVALID_DIFFERENTIATOR = 7,
  SMC_ISMC_BACKSTEPPING_INVALID_SAMPLE_PERIOD = 8,
  SMC_ISMC_BACKSTEPPING_INVALID_OUTPUT_LIMIT = 9
};

int smc_ismc_backstepping_setup(smc_ismc_backstepping* controller, const smc_ismc_backstepping_gains* gains);
/* x = {z, zdot, P1, P2}, r = {xr, xr_dot, xr_ddot} (NULL gives 0 and the fault). */
double smc_ismc_backstepping_step(smc_ismc_backstepping* controller, const double* x, const double* r);
void smc_ismc_backstepping_reset(smc_ismc_backstepping* controller);
int smc_ismc_backstepping_fault(const smc_ismc_backstepping* controller);
/* s, the ideal force u and ee = F_h - u of the last valid sample; 0 if not set up. */
double smc_ismc_backstepping_sliding_variable(const smc_ismc_backstepping* controller);
double smc_ismc_backstepping_ideal_force(const smc_ismc_backstepping* controller);
double smc_ismc_backstepping_force_error(const smc_ismc_backstepping* controller);
const char* smc_ismc_backstepping_status_string(int status);

/* MIMO SMC of an electropneumatic actuator, seed 004 (smc/runtime/electropneumatic_smc.hpp):
 * position y and chamber-P pressure p_P by two servo-distributors; the classic SMC (eta sign(s))
 * or the adaptive SMC with moving surface (adapted c1, c2 and PD gains with projection).
 * G^-1 is applied in flow space with degree-5 polynomial flow models
 * q = phi(p) + psi(p, sign u) u in xi = (p - pressure_center)/pressure_half_range (scalar
 * fields, ascending powers, so that a positional initialiser needs no nested braces). */
#define SMC_ELECTROPNEUMATIC_STORAGE_DOUBLES 192

enum { SMC_PNEUMATIC_LAW_CLASSIC_SMC = 0, SMC_PNEUMATIC_LAW_ADAPTIVE_SMC = 1 };

typedef struct smc_electropneumatic_gains {
  int law;                      /* SMC_PNEUMATIC_LAW_* */
  double mass;                  /* M [kg] */
  double area_p, area_n;        /* S_P, S_N [m^2] */
  double dead_volume_p, dead_volume_n; /* V_DP, V_DN [m^3] */
  double stroke;                /* l [m] */
  double polytropic_index;      /* k */
  double gas_constant;          /* r [J/(kg K)] */
  double temperature;           /* T_s [K] */
  double viscous_friction;      /* b_v [N s/m] */
  double atmospheric_pressure;  /* P_E [Pa] */
  double pressure_center, pressure_half_range; /* polynomial variable [Pa] */
  double psi_min;               /* floor of psi [kg/s] */
  double flow_p_phi_0, flow_p_phi_1, flow_p_phi_2, flow_p_phi_3, flow_p_phi_4, flow_p_phi_5; /* chamber P: phi(p) [kg/s], xi^0..xi^5 */
  double flow_p_psi_fill_0, flow_p_psi_fill_1, flow_p_psi_fill_2, flow_p_psi_fill_3, flow_p_psi_fill_4, flow_p_psi_fill_5; /* chamber P: psi(p, +) [kg/s per unit opening], xi^0..xi^5 */
  double flow_p_psi_exhaust_0, flow_p_psi_exhaust_1, flow_p_psi_exhaust_2, flow_p_psi_exhaust_3, flow_p_psi_exhaust_4, flow_p_psi_exhaust_5; /* chamber P: psi(p, -), xi^0..xi^5 */
  double flow_n_phi_0, flow_n_phi_1, flow_n_phi_2, flow_n_phi_3, flow_n_phi_4, flow_n_phi_5; /* chamber N: phi(p) [kg/s], xi^0..xi^5 */
  double flow_n_psi_fill_0, flow_n_psi_fill_1, flow_n_psi_fill_2, flow_n_psi_fill_3, flow_n_psi_fill_4, flow_n_psi_fill_5; /* chamber N: psi(p, +) [kg/s per unit opening], xi^0..xi^5 */
  double flow_n_psi_exhaust_0, flow_n_psi_exhaust_1, flow_n_psi_exhaust_2, flow_n_psi_exhaust_3, flow_n_psi_exhaust_4, flow_n_psi_exhaust_5; /* chamber N: psi(p, -), xi^0..xi^5 */
  double c1, c2;                /* surface s1 = c1 e + c2 de/dt + d2e/dt2 */
  double eta1, eta2;            /* switching gains [m/s^3], [Pa/s] */
  double layer1, layer2;        /* boundary layers (0: sign) */
  double kp1, kd1, kp2, kd2;    /* initial adaptive PD gains */
  double gamma_kp1, gamma_kd1, gamma_kp2, gamma_kd2;
  double theta_bound1, theta_bound2; /* projection radii */
  double gamma_c1, gamma_c2;    /* surface adaptation gains */
  double c1_min, c1_max, c2_min, c2_max;
  double sdot_filter;           /* time constant of the s-rate filter [s] */
  double ts;                    /* sample period [s] */
  double u_max;                 /* |u| limit, <= 1 */
} smc_electropneumatic_gains;

typedef struct smc_electropneumatic {
  double storage_[SMC_ELECTROPNEUMATIC_STORAGE_DOUBLES]; /* opaque */
} smc_electropneumatic;

/* Status codes of smc_electropneumatic_setup (the values of ElectropneumaticSmcStatus). */
enum {
  SMC_ELECTROPNEUMATIC_NULL_ARGUMENT = -1,
  SMC_ELECTROPNEUMATIC_OK = 0,
  SMC_ELECTROPNEUMATIC_NOT_SET_UP = 1,
  SMC_ELECTROPNEUMATIC_INVALID_LAW = 2,
  SMC_ELECTROPNEUMATIC_INVALID_MODEL = 3,
  SMC_ELECTROPNEUMATIC_INVALID_FLOW_MODEL = 4,
  SMC_ELECTROPNEUMATIC_INVALID_SURFACE = 5,
  SMC_ELECTROPNEUMATIC_INVALID_SWITCHING = 6,
  SMC_ELECTROPNEUMATIC_INVALID_ADAPTATION = 7,
  SMC_ELECTROPNEUMATIC_INVALID_SAMPLE_PERIOD = 8,
  SMC_ELECTROPNEUMATIC_INVALID_OUTPUT_LIMIT = 9
};

int smc_electropneumatic_setup(smc_electropneumatic* controller, const smc_electropneumatic_gains* gains);
/* x = {y, v, p_P, p_N}, r = {y_d, dy_d/dt, d2y_d/dt2, d3y_d/dt3, p_Pd, dp_Pd/dt}; writes
 * u = {u_P, u_N} (NULL x or r gives a hold sample: u = 0 and the fault; NULL u does nothing). */
void smc_electropneumatic_step(smc_electropneumatic* controller, const double* x, const double* r, double* u);
void smc_electropneumatic_reset(smc_electropneumatic* controller);
int smc_electropneumatic_fault(const smc_electropneumatic* controller);
/* The adapted parameters {kp1, kd1, kp2, kd2, c1, c2} (the initial ones for the classic law). */
void smc_electropneumatic_adapted(const smc_electropneumatic* controller, double* out6);
const char* smc_electropneumatic_status_string(int status);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* SMC_RUNTIME_H */
