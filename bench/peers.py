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
    for n in ([100] if quick else [100, 200]):
        a = _stable(rng, n)
        problems[f"balred n={n}"] = {
            "kind": "balred", "order": 10,
            "A": a.tolist(), "B": rng.standard_normal((n, 2)).tolist(),
            "C": rng.standard_normal((2, n)).tolist(), "D": np.zeros((2, 2)).tolist(),
        }
    for n in ([20] if quick else [20, 50, 100]):
        # Plant with w (4), u (2) inputs and z (4), y (2) outputs; D12 = [0; I], D21 = [0 I]
        # (the regular case every peer handles).
        a = rng.standard_normal((n, n)) / np.sqrt(n)
        b1 = rng.standard_normal((n, 4))
        b2 = rng.standard_normal((n, 2))
        c1 = np.vstack([rng.standard_normal((2, n)), np.zeros((2, n))])
        c2 = rng.standard_normal((2, n))
        d11 = np.zeros((4, 4))
        d12 = np.vstack([np.zeros((2, 2)), np.eye(2)])
        d21 = np.hstack([np.zeros((2, 2)), np.eye(2)])
        d22 = np.zeros((2, 2))
        problems[f"hinfsyn n={n}"] = {
            "kind": "hinfsyn", "nmeas": 2, "ncon": 2,
            "A": a.tolist(), "B": np.hstack([b1, b2]).tolist(),
            "C": np.vstack([c1, c2]).tolist(),
            "D": np.block([[d11, d12], [d21, d22]]).tolist(),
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
        elif kind == "balred":
            import control
            sys = control.ss(*(np.array(p[k]) for k in "ABCD"))
            out[name] = {
                "python-control balred (slycot ab09ad)":
                    _median_time(lambda: control.balred(sys, p["order"], method="truncate")),
            }
        elif kind == "hinfsyn":
            import control
            plant = control.ss(*(np.array(p[k]) for k in "ABCD"))
            out[name] = {
                "python-control hinfsyn (slycot sb10ad)":
                    _median_time(lambda: control.hinfsyn(plant, p["nmeas"], p["ncon"])),
            }
    return out
