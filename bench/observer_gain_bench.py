#!/usr/bin/env python3
"""Opt-in benchmark (not part of the test suite): the Jensen/descriptor bisection on the
observer gain E of the spray-boom error system e'(t) = -E e(t - h), h = 0.2 (seed 000),

    * in smcsynth:  synth observer-gain --h-max 0.2 --method jensen --tol 1e-6 --json
    * in Python:    the SAME LMI and the SAME bisection written with CVXOPT,

timed in-process (imports and process start excluded on both sides: our figure is the
"total_time" that synth measures around the ladder; its wall-clock time including process
start is shown too), plus `synth observer-gain --method all --json`.

The LMI (synth/src/delay/delay_lmi.cpp, jensen_descriptor; Fridman & Shaked 2002) for
x' = A x + Ad x(t - h), here A = 0, Ad = -E (n = 1), in the variables P, S, R (symmetric),
P2, P3 (full):

    P > 0, S > 0, R > 0,  Phi < 0,
    Phi = [ S - R + He(P2' A)   P - P2' + A' P3          R + P2' Ad ]
          [ *                   -(P3 + P3') + h^2 R      P3' Ad     ]
          [ *                   *                        -S - R     ]

Strict inequalities as in the engine's default (LMI Lab feasp semantics,
synth/include/smc/synth/lmi/options.hpp): minimise t + rho*max_k |x_k| subject to
G_i(x) + t I >= 0 for every strict G_i(x) > 0 and t >= -1; feasible iff the returned point
passes an eigenvalue re-check of every G_i(x) > 0 (then t* < 0). Solver tolerances 1e-8
(as the engine's). Bisection as lmi::bisect: feasible end 0.05/h, infeasible end
1.05 pi/(2h), halve until (hi - lo) <= 1e-6 * max(|lo|, |hi|).

Usage:  /usr/bin/python3 bench/observer_gain_bench.py [--synth PATH] [--repeat N]
Needs python3-cvxopt and numpy.
"""
import argparse
import glob
import json
import math
import os
import re
import statistics
import subprocess
import sys
import time

import numpy as np
from cvxopt import matrix, solvers

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
H = 0.2
REL_TOL = 1e-6
BREAKDOWNS = [0]  # CVXOPT solves that raised (counted as not feasible)


def engine_regularization():
    """The engine's default feasp regularisation rho (read from options.hpp, so that both
    sides solve the same SDP)."""
    path = os.path.join(ROOT, "synth", "include", "smc", "synth", "lmi", "options.hpp")
    try:
        text = open(path, encoding="utf-8").read()
        m = re.search(r"double\s+regularization\s*=\s*([0-9.eE+-]+)\s*;", text)
        if m:
            return float(m.group(1))
    except OSError:
        pass
    return 1e-8


# ------------------------------------------------------------------ the LMI, generically


def jensen_blocks(A, Ad, h):
    """Affine matrix functions of the descriptor/Jensen LMI as (G0, [G_k]) with
    G(x) = G0 + sum_k x_k G_k, for each strict constraint G(x) > 0 (P, S, R, -Phi)."""
    n = A.shape[0]
    # decision variables: P, S, R symmetric (n(n+1)/2 each), P2, P3 full (n^2 each)
    sym_basis = []
    for i in range(n):
        for j in range(i, n):
            E = np.zeros((n, n))
            E[i, j] = E[j, i] = 1.0
            sym_basis.append(E)
    full_basis = []
    for i in range(n):
        for j in range(n):
            E = np.zeros((n, n))
            E[i, j] = 1.0
            full_basis.append(E)
    layout = [("P", sym_basis), ("S", sym_basis), ("R", sym_basis), ("P2", full_basis), ("P3", full_basis)]

    def constraints(vals):
        P, S, R, P2, P3 = (vals[k] for k in ("P", "S", "R", "P2", "P3"))
        f11 = S - R + P2.T @ A + A.T @ P2
        f12 = P - P2.T + A.T @ P3
        f13 = R + P2.T @ Ad
        f22 = -(P3 + P3.T) + h * h * R
        f23 = P3.T @ Ad
        f33 = -S - R
        phi = np.block([[f11, f12, f13], [f12.T, f22, f23], [f13.T, f23.T, f33]])
        return [P, S, R, -phi]

    zero = {name: np.zeros((n, n)) for name, _ in layout}
    G0 = constraints(zero)
    Gk = []
    for name, basis in layout:
        for E in basis:
            vals = dict(zero)
            vals[name] = E
            Gk.append([g - g0 for g, g0 in zip(constraints(vals), G0)])
    return G0, Gk


def feasp(G0, Gk, rho, target_margin=1.0):
    """min t + rho*s  s.t.  G_i(x) + t I >= 0,  t >= -target_margin,  -s <= x_k <= s.
    Returns (certified, t*)."""
    nx = len(Gk)
    nv = nx + 2  # x, t, s
    it, is_ = nx, nx + 1
    c = matrix([0.0] * nx + [1.0, rho])
    # linear: -t <= target_margin;  x_k - s <= 0;  -x_k - s <= 0
    rows = []
    hl = []
    r = [0.0] * nv
    r[it] = -1.0
    rows.append(r)
    hl.append(target_margin)
    for k in range(nx):
        for sign in (1.0, -1.0):
            r = [0.0] * nv
            r[k] = sign
            r[is_] = -1.0
            rows.append(r)
            hl.append(0.0)
    Gl = matrix(np.array(rows))
    hl = matrix(hl)
    # SDP blocks: hs - Gs x >= 0 with hs = G0, columns -vec(G_k), -vec(I) for t
    Gs, hs = [], []
    for i, g0 in enumerate(G0):
        m = g0.shape[0]
        cols = np.zeros((m * m, nv))
        for k in range(nx):
            cols[:, k] = -Gk[k][i].reshape(-1, order="F")
        cols[:, it] = -np.eye(m).reshape(-1, order="F")
        Gs.append(matrix(cols))
        hs.append(matrix(g0))
    try:
        sol = solvers.sdp(c, Gl=Gl, hl=hl, Gs=Gs, hs=hs)
    except (ArithmeticError, ValueError):
        BREAKDOWNS[0] += 1
        # CVXOPT breaks down (e.g. a zero scaling) near the edge of feasibility: like a
        # NumericalFailure in the engine, this does not count as feasible.
        return False, float("nan")
    if sol["x"] is None:
        return False, float("nan")
    x = np.array(sol["x"]).ravel()
    t = x[it]
    certified = True
    for i, g0 in enumerate(G0):
        g = g0 + sum(x[k] * Gk[k][i] for k in range(nx))
        g = 0.5 * (g + g.T)
        if not np.all(np.isfinite(g)) or np.linalg.eigvalsh(g).min() <= 0.0:
            certified = False
    return certified and t < 0.0, t


def cvxopt_bisection(rho):
    """The bisection of synth's observer_gain_bound for method jensen, in CVXOPT."""
    A = np.zeros((1, 1))

    def ok(E):
        G0, Gk = jensen_blocks(A, np.array([[-E]]), H)
        return feasp(G0, Gk, rho)[0]

    solves = 0
    lo, hi = 0.05 / H, 1.05 * math.pi / (2 * H)
    solves += 1
    if not ok(lo):
        raise RuntimeError("CVXOPT: the feasible end is not feasible")
    solves += 1
    while ok(hi):  # bracket expansion (never needed here)
        lo, hi = hi, hi + 2.0 * (hi - 0.05 / H)
        solves += 1
    while abs(hi - lo) > REL_TOL * max(abs(lo), abs(hi)):
        mid = 0.5 * (lo + hi)
        solves += 1
        if ok(mid):
            lo = mid
        else:
            hi = mid
    return lo, hi, solves


# ------------------------------------------------------------------ smcsynth


def find_synth(explicit):
    if explicit:
        return explicit
    if os.environ.get("SYNTH"):
        return os.environ["SYNTH"]
    candidates = sorted(glob.glob(os.path.join(ROOT, "build*", "synth", "synth")), key=os.path.getmtime, reverse=True)
    if not candidates:
        sys.exit("no synth executable found: build it (cmake --build <dir> --target synth) or pass --synth PATH")
    return candidates[0]


def run_synth(exe, args):
    t0 = time.perf_counter()
    p = subprocess.run([exe] + args, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        sys.exit(f"synth {' '.join(args)} exited {p.returncode}:\n{p.stderr}")
    return json.loads(p.stdout), wall


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--synth", help="path of the synth executable (default: $SYNTH or the newest build*/synth/synth)")
    ap.add_argument("--repeat", type=int, default=5, help="repetitions; the median is reported (default 5)")
    args = ap.parse_args()
    exe = find_synth(args.synth)
    rho = engine_regularization()
    solvers.options.update({"show_progress": False, "abstol": 1e-8, "reltol": 1e-8, "feastol": 1e-8, "maxiters": 100})

    ours, ours_wall, ours_solver, ours_row = [], [], [], None
    for _ in range(args.repeat):
        doc, wall = run_synth(exe, ["observer-gain", "--h-max", str(H), "--method", "jensen", "--tol", str(REL_TOL), "--json"])
        row = next(r for r in doc["rows"] if r["method"] == "jensen")
        ours.append(doc["total_time"])
        ours_wall.append(wall)
        ours_solver.append(row["time"])
        ours_row = row
    all_in, all_wall = [], []
    for _ in range(args.repeat):
        doc, wall = run_synth(exe, ["observer-gain", "--h-max", str(H), "--method", "all", "--json"])
        all_in.append(doc["total_time"])
        all_wall.append(wall)
    all_rows = len([r for r in doc["rows"] if not r["analytic"]])

    theirs, res = [], None
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        res = cvxopt_bisection(rho)
        theirs.append(time.perf_counter() - t0)

    med = statistics.median
    exact = math.pi / (2 * H)
    print(f"Jensen/descriptor bisection on E for e' = -E e(t-h), h = {H}, relative tolerance {REL_TOL:g}")
    print(f"(median of {args.repeat} runs; feasp regularisation rho = {rho:g}; synth = {exe})\n")
    print(f"{'':28s}{'E_max':>14s}{'solves':>8s}{'time [s]':>11s}{'per solve [ms]':>16s}")
    print(f"{'smcsynth (in-process)':28s}{ours_row['E_max']:14.9f}{ours_row['solves']:8d}{med(ours):11.4f}"
          f"{1e3 * med(ours) / ours_row['solves']:16.3f}")
    print(f"{'  of which SDP solves':28s}{'':14s}{'':8s}{med(ours_solver):11.4f}")
    print(f"{'  wall, incl. process start':28s}{'':14s}{'':8s}{med(ours_wall):11.4f}")
    print(f"{'CVXOPT (in-process)':28s}{res[0]:14.9f}{res[2]:8d}{med(theirs):11.4f}{1e3 * med(theirs) / res[2]:16.3f}")
    print(f"{'  CVXOPT breakdowns':28s}{BREAKDOWNS[0] / args.repeat:14.1f} per bisection (counted as not feasible)")
    print(f"\nratio CVXOPT / smcsynth: {med(theirs) / med(ours):.1f}x in-process, "
          f"{med(theirs) / med(ours_wall):.1f}x against our wall-clock time with process start")
    print(f"both vs sqrt(2)/h = {math.sqrt(2) / H:.9f}: smcsynth {ours_row['E_max'] / (math.sqrt(2) / H) - 1:+.2e}, "
          f"CVXOPT {res[0] / (math.sqrt(2) / H) - 1:+.2e} (relative)")
    print(f"\nsynth observer-gain --method all --json ({all_rows} LMI rows + 2 analytic, default tolerance): "
          f"{med(all_in):.4f} s in-process, {med(all_wall):.4f} s wall")
    print(f"(exact pi/(2h) = {exact:.9f})")


if __name__ == "__main__":
    main()
