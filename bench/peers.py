"""Benchmark problems and peer timers for bench/compare.py.

Problems are plain JSON (row-major lists) so that dkit's timing program reads exactly the same
matrices. Each problem has a `kind` that both sides understand.
"""
import time

import numpy as np


def _stable(rng, n):
    a = rng.standard_normal((n, n)) / np.sqrt(n)
    shift = max(np.linalg.eigvals(a).real) + 0.5
    return a - shift * np.eye(n)


def generate(rng, quick=False):
    care_sizes = [50, 100] if quick else [50, 100, 200, 400]
    hinf_sizes = [50] if quick else [50, 100, 200]
    problems = {}
    for n in care_sizes:
        m = max(1, n // 10)
        a = rng.standard_normal((n, n)) / np.sqrt(n)
        b = rng.standard_normal((n, m))
        c = rng.standard_normal((m, n))
        problems[f"care n={n}"] = {
            "kind": "care",
            "A": a.tolist(), "B": b.tolist(), "Q": (c.T @ c + 1e-2 * np.eye(n)).tolist(),
            "R": np.eye(m).tolist(),
        }
    for n in hinf_sizes:
        a = _stable(rng, n)
        problems[f"hinfnorm n={n}"] = {
            "kind": "hinfnorm",
            "A": a.tolist(), "B": rng.standard_normal((n, 2)).tolist(),
            "C": rng.standard_normal((2, n)).tolist(), "D": np.zeros((2, 2)).tolist(),
        }
    return problems


def _median_time(f, min_total=0.5, max_reps=50):
    f()  # warm up
    times = []
    start = time.perf_counter()
    while len(times) < 3 or (time.perf_counter() - start < min_total and len(times) < max_reps):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def time_all(problems):
    import scipy.linalg as sla
    import slycot

    out = {}
    for name, p in problems.items():
        kind = p["kind"]
        if kind == "care":
            a, b, q, r = (np.array(p[k]) for k in "ABQR")
            n, m = b.shape
            g = b @ np.linalg.solve(r, b.T)
            out[name] = {
                "scipy solve_continuous_are": _median_time(lambda: sla.solve_continuous_are(a, b, q, r)),
                "slycot sb02md": _median_time(lambda: slycot.sb02md(n, a, g, q, "C")),
            }
        elif kind == "hinfnorm":
            a, b, c, d = (np.array(p[k]) for k in "ABCD")
            n, m = b.shape
            pp = c.shape[0]
            e = np.eye(n)
            out[name] = {
                "slycot ab13dd": _median_time(
                    lambda: slycot.ab13dd("C", "I", "N", "D", n, m, pp, a, e, b, c, d)),
            }
    return out
