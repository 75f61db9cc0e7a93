#!/usr/bin/env python3
"""Reference fit of the seed-004 servo-distributor flow map (paper (41)).

Independent of synth/src/identification/flow_model_fit.cpp: the ISO 6358 valve, the sample
grid and the error measures are re-implemented here from their definitions
(docs/models/electropneumatic.md), and the least-squares problem is solved with
numpy.linalg.lstsq (LAPACK gelsd) instead of Eigen's BDCSVD.

  valve edge (ISO 6358): q = C rho0 p_up sqrt(T0/T) * (1                       if r <= b
                                                       sqrt(1 - ((r-b)/(1-b))^2) if b < r < 1
                                                       0                         if r >= 1),
                         r = p_down/p_up, flow reverses when p_down > p_up;
  servo-distributor:     q(u, p) = edge(C_s(u); P_S -> p) - edge(C_e(u); p -> P_exh),
                         C_s = C_max u^e + C_leak (u > 0), C_e = C_max |u|^e + C_leak (u < 0);
  model:                 q ~ phi(xi) + psi_{sign u}(xi) u, degree-5 polynomials in
                         xi = (p - center)/half_range, ascending coefficients;
  grid:                  121 pressures uniformly over [1, 7] bar abs, openings 0, +-j/21;
  errors:                |q_fit - q| / |q(u=1, p=P_exh)| over the grid (fit range) and over
                         the grid pressures in [2, 5.5] bar plus the band ends (operating band);
  min psi:               min of psi_fill, psi_exhaust over 1001 points of the operating band.

Writes tests/data/electropneumatic/flow_fit_reference.json, read by
tests/synth/flow_model_fit_test.cpp.

Usage (from the repository root):
    /usr/bin/python3 tests/data/electropneumatic/make_flow_fit_reference.py
Only numpy is used.
"""
import json
import os
import platform

import numpy as np

# Table 2 of the paper and the spec's assumed values (models/.../electropneumatic/parameters.hpp).
PLANT = dict(supply=7e5, exhaust=1e5, temperature=293.0, c_max=1e-8, b=0.3, leak=1e-10,
             rho0=1.185, t0=293.15)
GRID = dict(pressure_min=1e5, pressure_max=7e5, operating_min=2e5, operating_max=5.5e5,
            pressure_samples=121, opening_samples=21, degree=5)


def iso6358(c, p_up, p_down, pl):
    if not (p_up > 0.0) or not (p_down < p_up) or not (c > 0.0):
        return 0.0
    r = max(p_down, 0.0) / p_up
    q = c * pl["rho0"] * p_up * np.sqrt(pl["t0"] / pl["temperature"])
    if r <= pl["b"]:
        return q
    z = (r - pl["b"]) / (1.0 - pl["b"])
    return q * np.sqrt(max(0.0, 1.0 - z * z))


def edge(c, pa, pb, pl):
    return iso6358(c, pa, pb, pl) - iso6358(c, pb, pa, pl)


def valve(u, p, pl, exponent):
    u = min(1.0, max(-1.0, u))
    metered = pl["c_max"] * abs(u) ** exponent if u != 0.0 else 0.0
    c_supply = pl["leak"] + (metered if u > 0.0 else 0.0)
    c_exhaust = pl["leak"] + (metered if u < 0.0 else 0.0)
    return edge(c_supply, pl["supply"], p, pl) - edge(c_exhaust, p, pl["exhaust"], pl)


def pressures(lo, hi, n):
    out = [lo + (hi - lo) * k / (n - 1) for k in range(n)]
    out[-1] = hi
    return out


def openings(n):
    u = [0.0]
    for j in range(1, n + 1):
        u += [j / n, -j / n]
    return u


def evaluate(coef, xi):
    return sum(c * xi ** j for j, c in enumerate(coef))


def fit(exponent):
    pl, g = PLANT, GRID
    center = 0.5 * (g["pressure_min"] + g["pressure_max"])
    half = 0.5 * (g["pressure_max"] - g["pressure_min"])
    terms = g["degree"] + 1
    us = openings(g["opening_samples"])
    ps = pressures(g["pressure_min"], g["pressure_max"], g["pressure_samples"])
    rows, rhs = [], []
    for p in ps:
        xi = (p - center) / half
        v = [xi ** j for j in range(terms)]
        for u in us:
            fill = [x * u for x in v] if u > 0 else [0.0] * terms
            exh = [x * u for x in v] if u < 0 else [0.0] * terms
            rows.append(v + fill + exh)
            rhs.append(valve(u, p, pl, exponent))
    a = np.array(rows)
    q = np.array(rhs)
    coef, _, rank, sv = np.linalg.lstsq(a, q, rcond=None)
    assert rank == 3 * terms, "rank-deficient"
    phi, fill, exh = coef[:terms], coef[terms:2 * terms], coef[2 * terms:]

    def model(u, p):
        xi = (p - center) / half
        return evaluate(phi, xi) + evaluate(fill if u >= 0 else exh, xi) * u

    full_scale = abs(valve(1.0, pl["exhaust"], pl, exponent))
    errs = [abs(model(u, p) - valve(u, p, pl, exponent)) / full_scale for p in ps for u in us]
    band = [g["operating_min"], g["operating_max"]] + [p for p in ps if g["operating_min"] <= p <= g["operating_max"]]
    errs_op = [abs(model(u, p) - valve(u, p, pl, exponent)) / full_scale for p in band for u in us]
    psi_grid = pressures(g["operating_min"], g["operating_max"], 1001)
    min_psi = min(min(evaluate(fill, (p - center) / half), evaluate(exh, (p - center) / half)) for p in psi_grid)
    pad = [0.0] * (6 - terms)
    return {
        "opening_exponent": exponent,
        "pressure_center": center,
        "pressure_half_range": half,
        "phi": list(map(float, phi)) + pad,
        "psi_fill": list(map(float, fill)) + pad,
        "psi_exhaust": list(map(float, exh)) + pad,
        "full_scale_flow": float(full_scale),
        "max_relative_error": float(max(errs)),
        "max_relative_error_operating": float(max(errs_op)),
        "rms_relative_error": float(np.sqrt(np.mean(np.square(errs)))),
        "min_psi_operating": float(min_psi),
        "samples": int(a.shape[0]),
        "condition_number": float(sv[0] / sv[-1]),
    }


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = {
        "meta": {
            "generator": "/usr/bin/python3 tests/data/electropneumatic/make_flow_fit_reference.py",
            "python": platform.python_version(),
            "numpy": np.__version__,
            "method": "numpy.linalg.lstsq on the Vandermonde matrix in xi",
            "plant": PLANT,
            "grid": GRID,
        },
        "cases": {
            "seed-004": fit(1.0),
            "seed-004-nonlinear-opening": fit(1.3),
        },
    }
    path = os.path.join(here, "flow_fit_reference.json")
    with open(path, "w") as f:
        json.dump(out, f, indent=1)
        f.write("\n")
    for name, c in out["cases"].items():
        print(f"{name}: max err {100 * c['max_relative_error']:.3f} % (fit range), "
              f"{100 * c['max_relative_error_operating']:.3f} % (operating), min psi {c['min_psi_operating']:.4g} kg/s, "
              f"cond {c['condition_number']:.3g}")
    print("wrote", path)


if __name__ == "__main__":
    main()
