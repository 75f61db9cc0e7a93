#!/usr/bin/env python3
"""Synthesis cost against problem size: smcsynth vs CVXOPT (LMIs) and vs SciPy (DARE).

Problems (seeded, written with 17 significant digits so both sides solve the same doubles):

  * lyapunov, size ladder: one random Hurwitz A per n in --sizes (default 2 5 10 20 40 60):
    A = M - (max Re eig(M) + 0.5) I, M = randn(n, n)/sqrt(n). LMI: P > 0, A'P + PA < 0.
  * lyapunov, vertex ladder: n = --vertex-n (10), N in --vertices (1 2 4 8 16 32) vertices
    A_i = -I + S + D_i (S skew, ||D_i||_2 = 0.45): a common P for all i (P = I works, so every
    problem is feasible with a margin). LMI: P > 0, A_i'P + PA_i < 0 for every i.
  * dare, size ladder: n in --sizes, m = max(1, n // 4); A = randn/sqrt(n), B = randn,
    Q = W W'/n + 0.1 I, R = I + V V'/m (as bench/riccati_bench.py).

Both sides in-process, median of the repeats after one warm-up, imports excluded:

  * smcsynth: build/bench/synthesis_growth_bench (bench/synthesis_growth_bench.cpp: builds the
    lmi::Problem and solves it with the engine's defaults -- the Auto backend (the native
    interior point at these sizes), feasp semantics, eigenvalue
    re-check -- or calls riccati::solve_dare);
  * CVXOPT: the SAME feasp SDP as the engine (min t + rho*||x||_inf s.t. G_i(x) + t I >= 0,
    t >= -1; feasible iff the returned point passes an eigenvalue re-check), the function of
    bench/observer_gain_bench.py, timed around building the matrices and solving;
  * SciPy: scipy.linalg.solve_discrete_are, residual checked here with numpy.

Growth: a least-squares fit of log(time) against log(n) (n >= 10) and against log(N) (N >= 2)
gives the exponent p of time ~ n^p (resp. N^p).

Usage:  /usr/bin/python3 bench/synthesis_growth_bench.py [--bench build/bench/synthesis_growth_bench]
            [--repeat 5] [--sizes 2 5 10 20 40 60] [--vertices 1 2 4 8 16 32] [--no-cvxopt]
            [--json OUT]
Needs python3-cvxopt, python3-numpy, python3-scipy (Debian).
"""
import argparse
import json
import math
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.linalg as sla

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import observer_gain_bench as ogb  # noqa: E402  (the engine-equivalent feasp in CVXOPT)

from cvxopt import solvers  # noqa: E402

solvers.options["show_progress"] = False
solvers.options["abstol"] = 1e-8
solvers.options["reltol"] = 1e-8
solvers.options["feastol"] = 1e-8


# ------------------------------------------------------------------ problems


def hurwitz(rng, n):
    M = rng.standard_normal((n, n)) / math.sqrt(n)
    return M - (np.linalg.eigvals(M).real.max() + 0.5) * np.eye(n)


def polytope(rng, n, count):
    S = rng.standard_normal((n, n))
    S = 0.5 * (S - S.T) / math.sqrt(n)
    out = []
    for _ in range(count):
        D = rng.standard_normal((n, n))
        out.append(-np.eye(n) + S + 0.45 * D / np.linalg.norm(D, 2))
    return out


def dare_problem(rng, n):
    m = max(1, n // 4)
    A = rng.standard_normal((n, n)) / math.sqrt(n)
    B = rng.standard_normal((n, m))
    W = rng.standard_normal((n, n))
    V = rng.standard_normal((m, m))
    return A, B, W @ W.T / n + 0.1 * np.eye(n), np.eye(m) + V @ V.T / m


def write_matrix(f, M):
    f.write(" ".join(repr(float(v)) for v in np.asarray(M).ravel(order="C")) + "\n")


# ------------------------------------------------------------------ CVXOPT and SciPy sides


def lyapunov_blocks(As):
    """G(x) = G0 + sum_k x_k G_k for the strict constraints P > 0 and -(A_i'P + PA_i) > 0,
    x the upper triangle of P (the engine's symmetric variable)."""
    n = As[0].shape[0]
    G0 = [np.zeros((n, n)) for _ in range(len(As) + 1)]
    Gk = []
    for i in range(n):
        for j in range(i, n):
            E = np.zeros((n, n))
            E[i, j] = E[j, i] = 1.0
            Gk.append([E] + [-(A.T @ E + E @ A) for A in As])
    return G0, Gk


def cvxopt_lyapunov(As, rho):
    G0, Gk = lyapunov_blocks(As)
    return ogb.feasp(G0, Gk, rho)[0]


def timed(repeat, fn, warmup=True):
    result = fn() if warmup else None
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return result, statistics.median(times)


def dare_residual(A, B, Q, R, X):
    G = R + B.T @ X @ B
    F = A.T @ X @ A - X - A.T @ X @ B @ np.linalg.solve(G, B.T @ X @ A) + Q
    return np.linalg.norm(F) / max(1.0, np.linalg.norm(X))


def fit_exponent(xs, ts):
    if len(xs) < 2:
        return float("nan")
    p, _ = np.polyfit(np.log(np.asarray(xs, float)), np.log(np.asarray(ts, float)), 1)
    return float(p)


# ------------------------------------------------------------------ main


def find_bench(explicit):
    if explicit:
        return explicit
    for d in ("build", "build-bench"):
        p = os.path.join(ROOT, d, "bench", "synthesis_growth_bench")
        if os.path.exists(p):
            return p
    sys.exit("synthesis_growth_bench not built: cmake -S . -B build -DSMCSYNTH_BUILD_BENCH=ON && "
             "cmake --build build --target synthesis_growth_bench")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bench")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--sizes", type=int, nargs="+", default=[2, 5, 10, 20, 40, 60])
    ap.add_argument("--vertices", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32])
    ap.add_argument("--vertex-n", type=int, default=10)
    ap.add_argument("--seed", type=int, default=20261224)
    ap.add_argument("--no-cvxopt", action="store_true", help="time smcsynth and SciPy only")
    ap.add_argument("--json", help="also write every row as JSON here")
    args = ap.parse_args()
    bench = find_bench(args.bench)
    rho = ogb.engine_regularization()
    rng = np.random.default_rng(args.seed)

    problems = []  # (kind, id, data)
    for n in args.sizes:
        problems.append(("lyapunov", f"size-{n}", [hurwitz(rng, n)]))
    for N in args.vertices:
        problems.append(("lyapunov", f"vertices-{N}", polytope(rng, args.vertex_n, N)))
    for n in args.sizes:
        problems.append(("dare", f"dare-{n}", dare_problem(rng, n)))

    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "problems.txt")
        with open(path, "w") as f:
            for kind, pid, data in problems:
                if kind == "lyapunov":
                    f.write(f"lyapunov {pid} {data[0].shape[0]} {len(data)}\n")
                    for A in data:
                        write_matrix(f, A)
                else:
                    A, B, Q, R = data
                    f.write(f"dare {pid} {A.shape[0]} {B.shape[1]}\n")
                    for M in (A, B, Q, R):
                        write_matrix(f, M)
        # repr() round-trips every double exactly: both sides solve the very same numbers.
        out = subprocess.run([bench, path, "--repeat", str(args.repeat)], capture_output=True, text=True)
        if out.returncode != 0:
            sys.exit(f"{bench} failed (exit {out.returncode}): {out.stderr.strip()}")
    ours = {r["id"]: r for r in map(json.loads, out.stdout.splitlines())}

    rows = []
    for kind, pid, data in problems:
        o = ours[pid]
        row = dict(o)
        if kind == "lyapunov":
            if not args.no_cvxopt:
                n = data[0].shape[0]
                # CVXOPT takes seconds to minutes beyond n = 20: one timed solve, no warm-up.
                big = n > 20
                ok, t = timed(1 if big else args.repeat, lambda: cvxopt_lyapunov(data, rho), warmup=not big)
                row["peer"] = "cvxopt"
                row["peer_certified"] = bool(ok)
                row["peer_seconds"] = t
        else:
            A, B, Q, R = data
            X, t = timed(args.repeat, lambda: sla.solve_discrete_are(A, B, Q, R))
            row["peer"] = "scipy"
            row["peer_residual"] = float(dare_residual(A, B, Q, R, X))
            row["peer_seconds"] = t
        rows.append(row)

    print(f"# synthesis growth: {platform.node()} ({os.cpu_count()} cores), "
          f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, repeat {args.repeat}")
    print()
    print("| problem | n | vertices / m | smcsynth [s] | verdict | peer | peer [s] | peer verdict | peer / smcsynth |")
    print("|---|---:|---:|---:|---|---|---:|---|---:|")
    for r in rows:
        if r["kind"] == "lyapunov":
            verdict = r["status"] + (" (certified)" if r["certified"] else "")
            peer_verdict = ("feasible (certified)" if r.get("peer_certified") else "not certified") if "peer" in r else "-"
            size2 = r["vertices"]
        else:
            verdict = f"{r['status']} ({r['method']}, residual {r['residual']:.1e})"
            peer_verdict = f"residual {r['peer_residual']:.1e}"
            size2 = r["m"]
        peer_t = r.get("peer_seconds")
        ratio = f"{peer_t / r['seconds']:.1f}x" if peer_t else "-"
        print(f"| {r['id']} | {r['n']} | {size2} | {r['seconds']:.3e} | {verdict} | {r.get('peer', '-')} | "
              f"{peer_t:.3e} | {peer_verdict} | {ratio} |" if peer_t else
              f"| {r['id']} | {r['n']} | {size2} | {r['seconds']:.3e} | {verdict} | - | - | - | - |")

    print()
    print("Growth exponents p (time ~ size^p, least squares on log-log):")
    size_rows = [r for r in rows if r["id"].startswith("size-") and r["n"] >= 10]
    vert_rows = [r for r in rows if r["id"].startswith("vertices-") and r["vertices"] >= 2]
    dare_rows = [r for r in rows if r["kind"] == "dare" and r["n"] >= 10]
    fits = {
        "lmi_n_smcsynth": fit_exponent([r["n"] for r in size_rows], [r["seconds"] for r in size_rows]),
        "lmi_vertices_smcsynth": fit_exponent([r["vertices"] for r in vert_rows], [r["seconds"] for r in vert_rows]),
        "dare_n_smcsynth": fit_exponent([r["n"] for r in dare_rows], [r["seconds"] for r in dare_rows]),
        "dare_n_scipy": fit_exponent([r["n"] for r in dare_rows], [r["peer_seconds"] for r in dare_rows]),
    }
    if not args.no_cvxopt:
        fits["lmi_n_cvxopt"] = fit_exponent([r["n"] for r in size_rows], [r["peer_seconds"] for r in size_rows])
        fits["lmi_vertices_cvxopt"] = fit_exponent([r["vertices"] for r in vert_rows],
                                                   [r["peer_seconds"] for r in vert_rows])
    for k, v in fits.items():
        print(f"  {k}: {v:.2f}")
    bad = [r["id"] for r in rows if r["kind"] == "lyapunov" and not r["certified"]]
    bad += [r["id"] for r in rows if r["kind"] == "dare" and r["status"] != "solved"]
    if bad:
        print("NOT certified by smcsynth: " + ", ".join(bad))
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "exponents": fits}, f, indent=1)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
