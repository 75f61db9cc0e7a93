#!/usr/bin/env python3
"""SciPy solve_ivp reference of the EHA (seed 001) sampled closed loop of `synth simulate`.

The same loop as `synth simulate DESIGN --gains GAINS --scenario NAME` on plant P1, written
again in Python so that our simulator's speed can be compared with SciPy's at equal accuracy
of the reported metrics (bench/run_solve_ivp_bench.sh). What is mirrored, and where:

* Plant P1, the paper's continuous model (11), states (x, v, a):
    models/src/eha_continuous_model.cpp (companion matrix, input gain) and
    verify/src/eha_plants.cpp EhaP1Plant::derivative: sign(x2) is a mode, switched only at a
    located zero crossing of x2 (the plant's event e0 = x2, on_event: rising -> +1,
    falling -> -1); before the first crossing the live sign(x2), sign(0) = 0. The scenario
    disturbance d(t) is added to dx3/dt at every right-hand-side evaluation (not held).
  Here: the mode is held inside each solve_ivp call, and a terminal event on x2 (direction
  opposite to the mode) ends the call at the crossing; the call is restarted on the far side
  of it with the flipped mode. SciPy looks for sign changes of an event only at step ends,
  while the C++ also probes 4 points inside every step (verify/src/integrator.cpp
  locate_events): near rest x2 often dips through zero and back within 0.2 ms, so the
  default max_step is Ts/2 (unbounded steps miss 6 of the 51 switches of Case III and move
  the tail metrics by up to 0.5 %). At rest the mode starts as the direction of the first
  motion (--live-start: the C++'s sign(0) = 0 in its first stage). Table 1 parameters (models/include/smc/models/eha/parameters.hpp), with the design
  file's [plant].overrides and the scenario's overrides (verify/src/eha_plants.cpp configure).
* Controller: runtime/include/smc/runtime/discrete_smc.hpp DiscreteSmc::step, fed by
  verify/src/eha_controllers.cpp EhaDiscreteSmcLoop::step (measured x = plant outputs
  (position, velocity, acceleration), xd = reference value/slope/curvature at t_k and
  t_k + Ts), gains read from gains.json (synth/src/recipes/eha.cpp eha_smc_gains).
* Loop: verify/src/closed_loop.cpp run_loop: samples at t_k = t0 + k Ts while t_k < t_final,
  command clamped to [-u_max, u_max] and held (zero-order hold) to the next stop; records at
  t0 + k * record_interval (= [plant].sample_period, synth/src/recipes/eha_verification.cpp
  to_scenario) up to t_final; noise, quantisation and delays are off in the EHA scenarios.
* Reference and disturbance: verify/src/signal.cpp (steps [[t, x]] as moves of duration 0,
  reference sine, disturbance sine A sin(2 pi f t)) as built by to_scenario.
* Metrics: verify/src/metrics.cpp compute_metrics (overall values) plus tail_error,
  reversal_error, layer_exits and saturated_samples of eha_verification.cpp run_smc: the
  scenario metrics of report.json except the SPC baseline's (spc_tail_error, ratio).

Timing: time.perf_counter() around simulate() only (imports, file reading and setup excluded),
median of --repeat runs.

    /usr/bin/python3 bench/eha_solve_ivp_reference.py GAINS_JSON [--design examples/eha_case3.toml]
        [--scenario case-III-step-P1] [--method RK45] [--rtol 1e-8] [--atol A|A1,A2,A3]
        [--max-step S] [--live-start] [--repeat 3] [--compare OURS_CSV] [--report REPORT_JSON] [--json OUT_JSON]
"""
import argparse
import csv
import json
import math
import os
import statistics
import sys
import time
import tomllib

import numpy as np
from scipy.integrate import solve_ivp

TWO_PI = 6.283185307179586476925286766559
NAN = float("nan")
INF = float("inf")

# Table 1 of the seed (models/include/smc/models/eha/parameters.hpp, namespace eha_table1).
TABLE1 = {
    "piston_area": 5.051e-4,
    "a1": 2.1e4,
    "a2": -1450.0,
    "a3": 46.0,
    "leakage_coefficient": 5.0e-13,
    "pump_displacement": 1.6925e-7,
    "bulk_modulus": 2.1e8,
    "initial_volume": 6.85e-5,
    "mass": 20.0,
}
OVERRIDE_KEYS = set(TABLE1) | {"initial_position"}

# Names and order of the metrics reported for an EHA scenario (report.json).
METRIC_NAMES = [
    "rise_time", "settling_time", "overshoot_percent", "steady_state_error", "max_error",
    "rms_error", "control_effort_l2", "control_effort_l1", "chattering_index", "limit_cycle",
    "limit_cycle_amplitude", "limit_cycle_period", "limit_cycle_crossings", "tail_error",
    "reversal_error", "layer_exits", "saturated_samples",
]


# ----------------------------------------------------------------------------- design file

def read_design(path, scenario_name):
    """Plant parameters, scenario and loop settings the EHA recipe derives from the file."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    if doc.get("design", {}).get("recipe") != "eha":
        sys.exit(f"{path}: not an eha design file")
    plant = doc.get("plant", {})
    controller = doc.get("controller", {})
    scenarios = doc.get("scenario", [])
    if not scenarios:
        sys.exit(f"{path}: no [[scenario]]")
    if scenario_name is None:
        sc = scenarios[0]
    else:
        found = [s for s in scenarios if s.get("name") == scenario_name]
        if not found:
            sys.exit(f"{path}: no scenario '{scenario_name}' (scenarios: "
                     + ", ".join(s.get("name", "?") for s in scenarios) + ")")
        sc = found[0]
    if sc.get("plant", "P1") != "P1":
        sys.exit(f"scenario {sc['name']}: plant {sc['plant']}; this reference models P1 only")
    overrides = dict(plant.get("overrides", {}))
    overrides.update(sc.get("overrides", {}))
    if "initial_position" in sc:
        overrides["initial_position"] = sc["initial_position"]
    unknown = set(overrides) - OVERRIDE_KEYS
    if unknown:
        sys.exit(f"unknown override(s) {sorted(unknown)}")
    p = dict(TABLE1)
    p.update({k: float(v) for k, v in overrides.items() if k != "initial_position"})
    x0 = float(overrides.get("initial_position", 0.0))
    sample_period = float(plant["sample_period"])
    reference = {
        "initial": x0,
        "moves": [(float(t), float(x), 0.0) for t, x in sc.get("steps", [])],
        "sines": [],
    }
    if sc.get("sine_amplitude", 0.0) > 0.0:
        reference["sines"].append((float(sc["sine_amplitude"]), float(sc["sine_frequency"]), 0.0, 0.0, INF))
    disturbance = {"initial": 0.0, "moves": [], "sines": []}
    if sc.get("disturbance_amplitude", 0.0) > 0.0:
        disturbance["sines"].append((float(sc["disturbance_amplitude"]),
                                     float(sc["disturbance_frequency"]), 0.0, 0.0, INF))
    return {
        "name": sc["name"],
        "parameters": p,
        "x0": x0,
        "duration": float(sc["duration"]),
        "record_interval": sample_period,
        "u_max": float(controller.get("u_max", 1000.0)),
        "settling_band": float(doc.get("requirements", {}).get("settling_band", 5e-5)),
        "state_scale": (max(abs(m[1]) for m in reference["moves"]) if reference["moves"] else 1e-3,
                        float(controller.get("max_velocity", 0.05)),
                        float(controller.get("max_acceleration", 5.0))),
        "reference": reference,
        "disturbance": disturbance,
    }


# ----------------------------------------------------------------------------- signals
# verify/src/signal.cpp: piecewise-linear base (moves) plus sines on [start, end).

def signal_derivatives(s, t):
    """(value, slope, curvature) of the signal at t: the moves' ramp (its slope while it moves)
    plus the sines and their first two derivatives."""
    v = s["initial"]
    slope = 0.0
    for mt, target, dur in s["moves"]:
        if t < mt:
            break
        if dur <= 0.0 or t >= mt + dur:
            v = target
        else:
            slope = (target - v) / dur
            v += (target - v) * (t - mt) / dur
            break
    curvature = 0.0
    for a, f, ph, t0, t1 in s["sines"]:
        if t0 <= t < t1:
            w = TWO_PI * f
            arg = w * (t - t0) + ph
            v += a * math.sin(arg)
            slope += a * w * math.cos(arg)
            curvature -= a * w * w * math.sin(arg)
    return v, slope, curvature


def signal_value(s, t):
    return signal_derivatives(s, t)[0]


def signal_next_breakpoint(s, t):
    nxt = INF
    for mt, _, dur in s["moves"]:
        for c in (mt, mt + dur):
            if t < c < nxt:
                nxt = c
    for _, _, _, t0, t1 in s["sines"]:
        for c in (t0, t1):
            if t < c < nxt:
                nxt = c
    return nxt


# ----------------------------------------------------------------------------- controller

class DiscreteSmc:
    """runtime/include/smc/runtime/discrete_smc.hpp DiscreteSmc (setup already validated by synth)."""

    def __init__(self, g):
        self.g = g
        self.reset()

    def reset(self):
        self.phi = self.g["phi_initial"]
        self.layer_used = self.phi
        self.surface = 0.0
        self.equivalent = 0.0
        self.saturated = False

    def _surface(self, r, y):
        g = self.g
        return g["c1"] * (r[0] - y[0]) + g["c2"] * (r[1] - y[1]) + (r[2] - y[2])

    def step(self, x, xd, xn):
        g = self.g
        s = self._surface(xd, x)
        zero = (0.0, 0.0, 0.0)
        reference_step = self._surface(xn, zero) - self._surface(xd, zero)
        x2, x3 = x[1], x[2]
        sgn = 1.0 if x2 > 0.0 else (-1.0 if x2 < 0.0 else 0.0)
        f3 = g["f_x3"] * x3 + g["f_x2"] * x2 + (g["f_x2x3"] * x2 * x3 + g["f_x2x2"] * x2 * x2 + g["f_0"]) * sgn
        drift = g["c1"] * x2 + g["c2"] * x3 + f3
        p = (s + reference_step - g["ts"] * drift) / g["g"]
        beta = g["beta"]
        beta2 = beta * beta
        a = (beta2 + 1.0) / (2.0 * beta)
        b = (beta2 - 1.0) / (2.0 * beta)
        k = g["sigma"] + 2.0 * g["epsilon"]
        abs_p = abs(p)
        abs_g = abs(g["g"])
        switching = b * abs_p + beta * k / abs_g
        v = a * p + switching * min(max(s / self.phi, -1.0), 1.0) * (-1.0 if g["g"] < 0.0 else 1.0)
        worst = abs_g * (beta2 - 1.0) * abs_p + (1.0 + beta2) * g["sigma"] + 2.0 * beta2 * g["epsilon"]
        anti_chatter = 2.2 * beta * (abs_g * b * abs_p + beta * k) / (3.0 - beta2)
        phi_next = g["gamma"] * worst if g["gamma"] * worst > anti_chatter else anti_chatter
        if not all(math.isfinite(z) for z in (s, p, v, phi_next)) or not phi_next > 0.0:
            raise FloatingPointError("discrete SMC: non-finite update (the C++ would hold 0)")
        u = min(max(v, -g["u_max"]), g["u_max"])
        self.saturated = u != v
        self.surface = s
        self.equivalent = p
        self.layer_used = self.phi
        self.phi = phi_next
        return u


# ----------------------------------------------------------------------------- plant P1

class PlantP1:
    """(11) with sign(x2) held as a mode (verify/src/eha_plants.cpp EhaP1Plant)."""

    def __init__(self, p, disturbance):
        mv0 = p["mass"] * p["initial_volume"]
        self.a21 = -(2.0 * p["piston_area"] ** 2 + p["a2"] * p["leakage_coefficient"]) * p["bulk_modulus"] / mv0
        self.a22 = -(p["a2"] * p["initial_volume"] + p["mass"] * p["bulk_modulus"] * p["leakage_coefficient"]) / mv0
        self.b3 = 2.0 * p["piston_area"] * p["pump_displacement"] * p["bulk_modulus"] / mv0
        # term = (2 a1 V0 x2 x3 + be CT (a1 x2^2 + a3)) / (M V0) = k23 x2 x3 + k22 x2^2 + k0
        self.k23 = 2.0 * p["a1"] * p["initial_volume"] / mv0
        self.k22 = p["bulk_modulus"] * p["leakage_coefficient"] * p["a1"] / mv0
        self.k0 = p["bulk_modulus"] * p["leakage_coefficient"] * p["a3"] / mv0
        # The EHA scenarios' disturbance is at most one sine from t = 0 (to_scenario).
        if disturbance["moves"] or disturbance["initial"] != 0.0 or len(disturbance["sines"]) > 1:
            raise ValueError("disturbance: only a single sine is modelled")
        if disturbance["sines"]:
            amp, freq, ph, t0, _ = disturbance["sines"][0]
        else:
            amp, freq, ph, t0 = 0.0, 1.0, 0.0, 0.0
        self.d_amp, self.d_w, self.d_phase, self.d_t0 = amp, TWO_PI * freq, ph, t0

    def rhs(self, mode, u):
        """f(t, x) for a held input u and sign mode (0: the live sign(x2))."""
        a21, a22, b3u = self.a21, self.a22, self.b3 * u
        k23, k22, k0 = self.k23, self.k22, self.k0
        amp, w, ph, t0 = self.d_amp, self.d_w, self.d_phase, self.d_t0
        sin = math.sin

        if mode != 0.0:
            def f(t, x):
                x2 = x[1]
                x3 = x[2]
                d = amp * sin(w * (t - t0) + ph) if t >= t0 else 0.0
                return [x2, x3, a21 * x2 + a22 * x3 + b3u - (k23 * x2 * x3 + k22 * x2 * x2 + k0) * mode + d]
        else:
            def f(t, x):
                x2 = x[1]
                x3 = x[2]
                sg = 1.0 if x2 > 0.0 else (-1.0 if x2 < 0.0 else 0.0)
                d = amp * sin(w * (t - t0) + ph) if t >= t0 else 0.0
                return [x2, x3, a21 * x2 + a22 * x3 + b3u - (k23 * x2 * x3 + k22 * x2 * x2 + k0) * sg + d]
        return f


def _velocity_falling(t, x):
    return x[1]


def _velocity_rising(t, x):
    return x[1]


_velocity_falling.terminal = True
_velocity_falling.direction = -1.0
_velocity_rising.terminal = True
_velocity_rising.direction = 1.0


# ----------------------------------------------------------------------------- closed loop

def due(event_time, t):
    return event_time <= t + 1e-12 * max(1.0, abs(t))


def simulate(cfg, gains, method, rtol, atol, max_step=INF, live_start=False):
    """The loop of verify/src/closed_loop.cpp run_loop (no noise, no delays)."""
    plant = PlantP1(cfg["parameters"], cfg["disturbance"])
    ctrl = DiscreteSmc(gains)
    ref = cfg["reference"]
    dist = cfg["disturbance"]
    ts = gains["ts"]
    rec = cfg["record_interval"]
    t0 = 0.0
    t_final = t0 + cfg["duration"]
    u_max = cfg["u_max"]

    x = np.array([cfg["x0"], 0.0, 0.0])
    mode = 0.0
    t = t0
    u = 0.0
    meas = NAN
    sig = (NAN, NAN, NAN, NAN)
    si = ri = 0
    saturated_samples = 0
    stats = {"nfev": 0, "calls": 0, "events": 0}
    out = {k: [] for k in ("t", "reference", "output", "u", "position", "velocity", "acceleration",
                           "S", "phi", "p_hat", "saturated")}
    while True:
        if due(t0 + si * ts, t) and t < t_final:
            xd = signal_derivatives(ref, t)
            tn = t + ts
            xn = signal_derivatives(ref, tn)
            v = ctrl.step((x[0], x[1], x[2]), xd, xn)
            if ctrl.saturated:
                saturated_samples += 1
            u = min(max(v, -u_max), u_max)
            meas = x[0]
            sig = (ctrl.surface, ctrl.layer_used, ctrl.equivalent, 1.0 if ctrl.saturated else 0.0)
            si += 1
        while due(t0 + ri * rec, t) and t0 + ri * rec <= t_final + 1e-12:
            out["t"].append(t)
            out["reference"].append(signal_value(ref, t))
            out["output"].append(x[0])
            out["u"].append(u)
            out["position"].append(x[0])
            out["velocity"].append(x[1])
            out["acceleration"].append(x[2])
            for name, val in zip(("S", "phi", "p_hat", "saturated"), sig):
                out[name].append(val)
            ri += 1
        if t >= t_final:
            break
        t_next = min(t_final, t0 + si * ts, t0 + ri * rec, signal_next_breakpoint(dist, t))
        if not t_next > t:
            t_next = min(t_final, math.nextafter(t, t_final))
        # A crossing that happened exactly at the stop (x2 now opposite to the mode) switches it,
        # as DormandPrinceIntegrator::check_input_jump_events does.
        if mode != 0.0 and x[1] * mode < 0.0:
            mode = -mode
            stats["events"] += 1
        # At rest (x2 = 0) the mode is the direction the velocity leaves zero in: the sign s
        # with s * dx3/dt(s) > 0 (0 if neither: no motion yet, live sign(0) = 0). The C++
        # evaluates its first stage there with sign(0) = 0 and the later ones with the sign of
        # the motion; see --live-start.
        if mode == 0.0 and x[1] == 0.0 and not live_start:
            x3 = x[2]
            if x3 != 0.0:
                mode = 1.0 if x3 > 0.0 else -1.0
            else:
                for s in (1.0, -1.0):
                    if s * plant.rhs(s, u)(t, x)[2] > 0.0:
                        mode = s
                        break
        # Integrate [t, t_next] with u held; stop at every crossing of x2 and flip the mode.
        ta = t
        while ta < t_next:
            events = None if mode == 0.0 else (_velocity_falling if mode > 0.0 else _velocity_rising)
            sol = solve_ivp(plant.rhs(mode, u), (ta, t_next), x, method=method, rtol=rtol, atol=atol,
                            max_step=max_step, events=events)
            stats["nfev"] += sol.nfev
            stats["calls"] += 1
            if sol.status < 0:
                raise RuntimeError(f"solve_ivp failed at t = {ta}: {sol.message}")
            x = sol.y[:, -1].copy()
            if sol.status == 1:  # a crossing of x2
                ta = float(sol.t[-1])
                mode = -mode
                # Restart on the far side of the crossing, as the C++ does (the right end of
                # its root bracket). SciPy's root may sit a hair before the crossing
                # (|x2| ~ 1e-20 with the old sign); SciPy then sees no sign change of x2 over
                # a step that dips through zero and comes back, and misses the next crossing.
                if x[1] * mode <= 0.0:
                    x[1] = mode * 1e-300
                stats["events"] += 1
                continue
            ta = t_next
        # Before the first crossing the sign is live; the first motion fixes the mode, after
        # which only located crossings change it (the C++ keeps the live sign until the first
        # located crossing, which is the same field).
        if mode == 0.0 and x[1] != 0.0:
            mode = 1.0 if x[1] > 0.0 else -1.0
        t = t_next
    series = {k: np.asarray(v) for k, v in out.items()}
    return series, saturated_samples, stats


# ----------------------------------------------------------------------------- metrics
# verify/src/metrics.cpp (settling band absolute, no sliding signal) and the EHA extras of
# synth/src/recipes/eha_verification.cpp.

def _crossing_time(ta, va, tb, vb, level):
    if vb == va:
        return tb
    return ta + (level - va) / (vb - va) * (tb - ta)


def _half_range(v, i0, i1):
    if i1 <= i0:
        return NAN
    w = v[i0:i1]
    return 0.5 * (max(w) - min(w))


def _rms_error(t, r, y, i0, i1):
    if i1 <= i0:
        return abs(r[i0] - y[i0])
    integral = 0.0
    for k in range(i0, i1):
        ea = r[k] - y[k]
        eb = r[k + 1] - y[k + 1]
        integral += 0.5 * (ea * ea + eb * eb) * (t[k + 1] - t[k])
    return math.sqrt(integral / (t[i1] - t[i0]))


def _effort(t, u, i0, i1):
    l2 = l1 = var = 0.0
    for k in range(i0, i1):
        dt = t[k + 1] - t[k]
        l2 += u[k] * u[k] * dt
        l1 += abs(u[k]) * dt
        var += abs(u[k + 1] - u[k])
    return l2, l1, var


def detect_limit_cycle(t, v, threshold, hysteresis=0.5, min_crossings=4, sustain=0.7):
    lc = {"detected": False, "amplitude": 0.0, "period": NAN, "crossings": 0, "sustain_ratio": NAN}
    n = len(t)
    if n < 3:
        return lc
    tm = sum(t) / n
    vm = sum(v) / n
    stt = sum((tk - tm) * (tk - tm) for tk in t)
    stv = sum((tk - tm) * (vk - vm) for tk, vk in zip(t, v))
    beta = stv / stt if stt > 0.0 else 0.0
    d = [vk - vm - beta * (tk - tm) for tk, vk in zip(t, v)]
    lc["amplitude"] = _half_range(d, 0, n)
    h = hysteresis * threshold
    state = 0
    last_zero = t[0]
    first = last = NAN
    for k in range(n):
        if k > 0 and ((d[k - 1] < 0.0 and d[k] >= 0.0) or (d[k - 1] > 0.0 and d[k] <= 0.0)):
            last_zero = _crossing_time(t[k - 1], d[k - 1], t[k], d[k], 0.0)
        now = 1 if d[k] > h else (-1 if d[k] < -h else 0)
        if now != 0 and state != 0 and now != state:
            lc["crossings"] += 1
            if math.isnan(first):
                first = last_zero
            last = last_zero
        if now != 0:
            state = now
    if lc["crossings"] >= 2:
        lc["period"] = 2.0 * (last - first) / (lc["crossings"] - 1)
    t_mid = 0.5 * (t[0] + t[-1])
    mid = 0
    while mid < n and t[mid] < t_mid:
        mid += 1
    a1, a2 = _half_range(d, 0, mid), _half_range(d, mid, n)
    lc["sustain_ratio"] = a2 / a1 if a1 > 0.0 else NAN
    lc["detected"] = (threshold > 0.0 and lc["amplitude"] >= threshold and lc["crossings"] >= min_crossings
                      and lc["sustain_ratio"] >= sustain)
    return lc


def _segment(t, r, y, u, ia, ib, band):
    last = ib - 1
    m = {}
    ya = y[ia]
    target = r[last]
    A = target - ya
    scale = max(1.0, abs(target), abs(ya))
    T = t[last] - t[ia]
    if abs(A) > 1e-12 * scale:
        t10 = t90 = INF
        z_max = 0.0
        for k in range(ia, last + 1):
            z = (y[k] - ya) / A
            z_max = max(z_max, z)
            if k > ia:
                zp = (y[k - 1] - ya) / A
                if math.isinf(t10) and z >= 0.1:
                    t10 = _crossing_time(t[k - 1], zp, t[k], z, 0.1)
                if math.isinf(t90) and z >= 0.9:
                    t90 = _crossing_time(t[k - 1], zp, t[k], z, 0.9)
        m["rise_time"] = INF if math.isinf(t90) else t90 - t10
        m["overshoot_percent"] = 100.0 * max(0.0, z_max - 1.0)
    else:
        m["rise_time"] = m["overshoot_percent"] = NAN
    k_out = last + 1
    for k in range(last, ia - 1, -1):
        if abs(y[k] - target) > band:
            k_out = k
            break
    if k_out == last + 1:
        m["settling_time"] = 0.0
    elif k_out == last:
        m["settling_time"] = INF
    else:
        ea, eb = y[k_out] - target, y[k_out + 1] - target
        m["settling_time"] = _crossing_time(t[k_out], ea, t[k_out + 1], eb, band if ea > 0.0 else -band) - t[ia]
    m["max_error"] = max(abs(r[k] - y[k]) for k in range(ia, last + 1))
    m["rms_error"] = _rms_error(t, r, y, ia, last)
    t_from = t[last] - 0.2 * T
    integral = span = 0.0
    k0 = ia
    while k0 < last and t[k0] < t_from:
        k0 += 1
    for k in range(k0, last):
        dt = t[k + 1] - t[k]
        integral += 0.5 * ((r[k] - y[k]) + (r[k + 1] - y[k + 1])) * dt
        span += dt
    m["steady_state_error"] = abs(integral / span) if span > 0.0 else abs(r[last] - y[last])
    t_from = t[last] - 0.5 * T
    tw = [t[k] for k in range(ia, last + 1) if t[k] >= t_from]
    ew = [r[k] - y[k] for k in range(ia, last + 1) if t[k] >= t_from]
    m["limit_cycle"] = detect_limit_cycle(tw, ew, band)
    return m


def compute_metrics(series, reference, band, saturated_samples):
    t = [float(v) for v in series["t"]]
    r = [float(v) for v in series["reference"]]
    y = [float(v) for v in series["output"]]
    u = [float(v) for v in series["u"]]
    n = len(t)
    t0, t_end = t[0], t[-1]
    starts = [t0]  # Scenario::segment_starts (start_time 0 = t0 of the loop)
    for mt, _, _ in reference["moves"]:
        if t0 < mt < t_end and mt > starts[-1]:
            starts.append(mt)
    segs = []
    for k, start in enumerate(starts):
        end = starts[k + 1] if k + 1 < len(starts) else INF
        ia = 0
        while ia < n and t[ia] < start - 1e-12 * max(1.0, abs(start)):
            ia += 1
        end_slack = end - 1e-12 * max(1.0, abs(end)) if math.isfinite(end) else INF
        ib = ia
        while ib < n and t[ib] < end_slack:
            ib += 1
        if ib - ia >= 2:
            segs.append(_segment(t, r, y, u, ia, ib, band))

    def worst(name):
        vals = [s[name] for s in segs if not math.isnan(s[name])]
        return max(vals) if vals else NAN

    out = {name: worst(name) for name in
           ("rise_time", "settling_time", "overshoot_percent", "steady_state_error", "max_error")}
    out["rms_error"] = _rms_error(t, r, y, 0, n - 1)
    l2, l1, var = _effort(t, u, 0, n - 1)
    out["control_effort_l2"] = l2
    out["control_effort_l1"] = l1
    out["chattering_index"] = var / (t_end - t0)
    pick = segs[0]["limit_cycle"]
    for s in segs:
        lc = s["limit_cycle"]
        if (lc["detected"] and not pick["detected"]) or (lc["detected"] == pick["detected"] and lc["amplitude"] > pick["amplitude"]):
            pick = lc
    out["limit_cycle"] = 1.0 if pick["detected"] else 0.0
    out["limit_cycle_amplitude"] = pick["amplitude"]
    out["limit_cycle_period"] = pick["period"]
    out["limit_cycle_crossings"] = float(pick["crossings"])
    # tail_error: max |r - y| over the last 20 % of the run.
    frm = t_end - 0.2 * (t_end - t0)
    out["tail_error"] = max((abs(r[k] - y[k]) for k in range(n) if t[k] >= frm), default=0.0)
    # reversal_error: max |r - y| within +-0.05 s of a reversal of the reference after 1 s.
    reversals = []
    for k in range(2, n):
        d1, d2 = r[k - 1] - r[k - 2], r[k] - r[k - 1]
        if t[k] > 1.0 and d1 * d2 < 0.0:
            reversals.append(t[k - 1])
    if reversals:
        rev = 0.0
        j = 0
        for k in range(n):
            while j < len(reversals) and reversals[j] + 0.05 < t[k]:
                j += 1
            if j < len(reversals) and abs(t[k] - reversals[j]) <= 0.05:
                rev = max(rev, abs(r[k] - y[k]))
        out["reversal_error"] = rev
    else:
        out["reversal_error"] = NAN
    # layer_exits: samples with |S| > phi after S first entered the layer.
    inside = False
    exits = 0.0
    for s, phi in zip(series["S"], series["phi"]):
        inn = abs(s) <= phi * (1.0 + 1e-9)
        if inside and not inn:
            exits += 1.0
        inside = inside or inn
    out["layer_exits"] = exits
    out["saturated_samples"] = float(saturated_samples)
    return out


# ----------------------------------------------------------------------------- I/O helpers

def read_series_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    cols = {name: np.array([float(row[i]) for row in rows[1:]]) for i, name in enumerate(header)}
    return cols


def fmt(v):
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "-"
    return f"{v:.10g}"


def agreement(a, b):
    """Relative difference and matching significant digits of two metric values."""
    if a is None or b is None or math.isnan(a) or math.isnan(b):
        return ("same" if (a is None or math.isnan(a)) and (b is None or math.isnan(b)) else "differ"), NAN
    if a == b:
        return "equal", INF
    rel = abs(a - b) / max(abs(a), abs(b))
    return f"{rel:.2e}", -math.log10(rel)


def parse_atol(text, rtol, scale):
    if text is None:
        return [rtol * s for s in scale]
    parts = [float(p) for p in text.split(",")]
    if len(parts) == 1:
        return parts[0]
    if len(parts) != 3:
        sys.exit("--atol: one value or three (position, velocity, acceleration)")
    return parts


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("gains", help="gains.json written by synth design")
    ap.add_argument("--design", default=os.path.join(root, "examples", "eha_case3.toml"))
    ap.add_argument("--scenario", default=None, help="scenario name (default: the first)")
    ap.add_argument("--method", default="RK45", help="solve_ivp method (RK45, DOP853, LSODA, Radau, ...)")
    ap.add_argument("--rtol", type=float, default=1e-8)
    ap.add_argument("--atol", default=None,
                    help="one value, or position,velocity,acceleration (default: rtol x (step size, "
                         "[controller] max_velocity, max_acceleration))")
    ap.add_argument("--max-step", type=float, default=None,
                    help="solve_ivp max_step [s] (default: Ts/2; 'inf' = unbounded, which misses sign "
                         "switches of x2 that come in pairs inside one step)")
    ap.add_argument("--live-start", action="store_true",
                    help="start at rest with the live sign(x2) (sign(0) = 0 in the first stages) "
                         "instead of the direction of the first motion")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs; the median is reported")
    ap.add_argument("--compare", metavar="CSV", help="our series (synth simulate ... --csv CSV)")
    ap.add_argument("--report", metavar="JSON", help="report.json of synth design: our metrics as computed in C++")
    ap.add_argument("--json", metavar="OUT", help="write metrics, timings and deviations as JSON")
    args = ap.parse_args()

    cfg = read_design(args.design, args.scenario)
    with open(args.gains) as f:
        gj = json.load(f)
    if gj.get("recipe") != "eha" or gj.get("controller") != "discrete_smc":
        sys.exit(f"{args.gains}: not an eha discrete_smc gain set")
    gains = {k: float(v) for k, v in gj["gains"].items()}
    atol = parse_atol(args.atol, args.rtol, cfg["state_scale"])
    max_step = 0.5 * gains["ts"] if args.max_step is None else args.max_step

    times = []
    series = sat = stats = None
    for _ in range(max(1, args.repeat)):
        start = time.perf_counter()
        series, sat, stats = simulate(cfg, gains, args.method, args.rtol, atol, max_step, args.live_start)
        times.append(time.perf_counter() - start)
    wall = statistics.median(times)
    metrics = compute_metrics(series, cfg["reference"], cfg["settling_band"], sat)

    print(f"SciPy {__import__('scipy').__version__} solve_ivp {args.method}, rtol {args.rtol:g}, atol {atol}, "
          f"max_step {max_step:g} s")
    print(f"scenario {cfg['name']}: {cfg['duration']:g} s, {len(series['t'])} recorded points, "
          f"{stats['calls']} solve_ivp calls, {stats['nfev']} derivative evaluations, {stats['events']} sign switches")
    print(f"simulate(): median {wall:.4f} s over {len(times)} runs (min {min(times):.4f} s)")

    ours = None
    ours_series = None
    if args.compare:
        ours_series = read_series_csv(args.compare)
        ours_sat = float(np.sum(ours_series["saturated"][:-1])) if "saturated" in ours_series else 0.0
        ours = compute_metrics(ours_series, cfg["reference"], cfg["settling_band"], ours_sat)
    cxx = None
    if args.report:
        with open(args.report) as f:
            rep = json.load(f)
        scen = [s for s in rep["scenarios"] if s["name"] == cfg["name"]]
        if scen:
            cxx = {k: (NAN if v["value"] is None else float(v["value"])) for k, v in scen[0]["metrics"].items()}

    print()
    header = f"{'metric':<24}{'SciPy':>18}"
    if ours is not None:
        header += f"{'ours (CSV)':>18}{'rel. diff':>11}"
    if cxx is not None:
        header += f"{'ours (report.json)':>20}"
    print(header)
    for name in METRIC_NAMES:
        line = f"{name:<24}{fmt(metrics[name]):>18}"
        if ours is not None:
            line += f"{fmt(ours[name]):>18}{agreement(metrics[name], ours[name])[0]:>11}"
        if cxx is not None:
            line += f"{fmt(cxx.get(name, NAN)):>20}"
        print(line)

    deviations = {}
    if ours_series is not None:
        if len(ours_series["t"]) != len(series["t"]) or np.max(np.abs(ours_series["t"] - series["t"])) > 1e-12:
            print("\nthe recorded times differ from ours: no trajectory comparison")
        else:
            print("\nmax |SciPy - ours| over the recorded points:")
            for name in ("output", "velocity", "acceleration", "u", "S"):
                if name in ours_series:
                    dev = float(np.max(np.abs(series[name] - ours_series[name])))
                    peak = float(np.max(np.abs(ours_series[name])))
                    deviations[name] = dev
                    print(f"  {name:<13}{dev:.3e}   (max |ours| {peak:.3e}, relative {dev / peak:.2e})")
    if cxx is not None and ours is not None:
        worst = max((agreement(ours[n], cxx[n])[0] for n in METRIC_NAMES
                     if n in cxx and agreement(ours[n], cxx[n])[0] not in ("equal", "same")), default="equal")
        print(f"\nmetric code check (this script on our CSV vs report.json): worst relative difference {worst}")

    if args.json:
        with open(args.json, "w") as f:
            json.dump({"method": args.method, "rtol": args.rtol, "atol": atol, "max_step": max_step,
                       "scenario": cfg["name"], "duration": cfg["duration"], "wall_median": wall,
                       "wall_runs": times, "stats": stats, "metrics": metrics, "ours_metrics": ours,
                       "report_metrics": cxx, "max_deviation": deviations}, f, indent=1,
                      default=lambda o: None)


if __name__ == "__main__":
    main()
