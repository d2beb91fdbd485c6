"""Benchmark problems and peer timers for bench/compare.py.

Problems are plain JSON (row-major lists) so that dkit's timing program (examples/bench_peers.rs)
reads exactly the same matrices. Each problem has a `kind` that both sides understand:
`care` {A, B, Q, R}, `hinfnorm` {A, B, C, D}, `balred` {A, B, C, D, order} and
`hinfsyn` {A, B, C, D, nmeas, ncon}.

Each peer is timed in its own process (`python bench/peers.py PROBLEMS.json NAME PEER`, which
prints one JSON result object), so that bench/compare.py can put a timeout on every call and
report a hang as such instead of waiting for it.

Timing rule (the same in examples/bench_peers.rs): one warm-up call, then repeated calls until
at least `min_reps` runs and 0.5 s have been spent (at most 50 runs); `min_reps` is 3, or 1
when the warm-up call took more than SLOW_CALL seconds (so a 5 s solver costs ~10 s, not 20 s).
The result is the median, the min and max, and the number of timed runs.

Peer choices (the "right slycot entry points"):
  * care: scipy `solve_continuous_are` and slycot `sb02md` (Schur method, G = B R^-1 B^T).
  * hinfnorm: slycot `ab13dd` (Bruinsma-Steinbuch with SLICOT's structured refinements).
  * balred: python-control `balred(..., method="truncate")` (which calls slycot `ab09ad`,
    job "B", no equilibration, after an eigenvalue check of A) and `ab09ad` itself.
  * hinfsyn: `control.hinfsyn` calls `sb10ad` with gamma = 1e100 and JOB = 3 (bisection, then a
    *scan from the bisection result down to 0 in steps of max(0.1, GTOL)*). On the benchmark
    plants the optimal gamma is ~1e4..1e5, so the scan alone is ~1e6 Riccati-pair solves: this
    is why the session-1 run never finished (and when no gamma is admissible the scan starts at
    1e100, where gamma - 0.1 == gamma: it never ends). It is timed once (no warm-up) under a
    short timeout (bench/compare.py's PEER_TIMEOUT) and a timeout is reported as such. The
    comparable peer is `sb10ad` driven the way dkit's `synth::hinfsyn` searches: suboptimal
    tests (JOB = 4) at gamma = 1, 10, 100, ... until the first success, then SLICOT's own
    bisection (JOB = 1) from that gamma with GTOL = 1e-3 * gamma (dkit's default relative
    tolerance `GAMMA_REL_TOL`). Both sides report the gamma they reach and, untimed, the
    H-infinity norm of their closed loop (infinite when unstable).

Two hinfsyn families: `hinfsyn n=N` are session 1's plants (A = randn/sqrt(n), spectral
abscissa ~ +1, two inputs); at n >= 50 they are numerically ill posed (see `generate`) and
serve as a robustness row. `hinfsyn shifted n=N` have the same structure with A shifted to
spectral abscissa +0.1 and give the timing ratio.
"""
import json
import sys
import time

import numpy as np

SLOW_CALL = 2.0  # seconds: a warm-up call slower than this gets 1 timed run instead of 3
MIN_TOTAL = 0.5  # seconds of timed runs to aim for
MAX_REPS = 50
HINFSYN_REL_TOL = 1e-3  # = synth::tol::GAMMA_REL_TOL, dkit's default bisection tolerance


def _stable(rng, n):
    a = rng.standard_normal((n, n)) / np.sqrt(n)
    shift = max(np.linalg.eigvals(a).real) + 0.5
    return a - shift * np.eye(n)


def _care(rng, n):
    m = max(1, n // 10)
    a = rng.standard_normal((n, n)) / np.sqrt(n)
    b = rng.standard_normal((n, m))
    c = rng.standard_normal((m, n))
    return {
        "kind": "care",
        "A": a.tolist(), "B": b.tolist(), "Q": (c.T @ c + 1e-2 * np.eye(n)).tolist(),
        "R": np.eye(m).tolist(),
    }


def _hinfsyn_plant(rng, n, abscissa=None):
    """Plant with w (4), u (2) inputs and z (4), y (2) outputs; D12 = [0; I], D21 = [0 I]
    (the regular case every peer handles). A = randn/sqrt(n), shifted so that its spectral
    abscissa is `abscissa` when given."""
    a = rng.standard_normal((n, n)) / np.sqrt(n)
    if abscissa is not None:
        a -= (max(np.linalg.eigvals(a).real) - abscissa) * np.eye(n)
    b1 = rng.standard_normal((n, 4))
    b2 = rng.standard_normal((n, 2))
    c1 = np.vstack([rng.standard_normal((2, n)), np.zeros((2, n))])
    c2 = rng.standard_normal((2, n))
    d11 = np.zeros((4, 4))
    d12 = np.vstack([np.zeros((2, 2)), np.eye(2)])
    d21 = np.hstack([np.zeros((2, 2)), np.eye(2)])
    d22 = np.zeros((2, 2))
    return {
        "kind": "hinfsyn", "nmeas": 2, "ncon": 2,
        "A": a.tolist(), "B": np.hstack([b1, b2]).tolist(),
        "C": np.vstack([c1, c2]).tolist(),
        "D": np.block([[d11, d12], [d21, d22]]).tolist(),
    }


def generate(rng, quick=False):
    """The benchmark problems, drawn from `rng` in a fixed order.

    The draws keep session 1's order (care 50/100/200/400, hinfnorm, balred, hinfsyn) so that
    the problems, in particular the hinfsyn plants other work is tuned on, stay the same; care
    n = 20 and the "hinfsyn shifted" family were added later and are drawn last.
    """
    care_sizes = [50, 100] if quick else [50, 100, 200, 400]
    hinf_sizes = [50] if quick else [50, 100, 200]
    problems = {}
    for n in care_sizes:
        problems[f"care n={n}"] = _care(rng, n)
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
        problems[f"hinfsyn n={n}"] = _hinfsyn_plant(rng, n)
    if not quick:
        problems["care n=20"] = _care(rng, 20)
    for n in ([20] if quick else [20, 50, 100]):
        # The plants above have A = randn/sqrt(n), spectral abscissa ~ +1 and only two
        # inputs: at n >= 50 their unstable modes are so weakly controllable that even the
        # LQR Riccati solution (gamma -> infinity) has norm ~1e11 (scipy fails at n = 100)
        # and sb10ad finds no admissible gamma up to 1e16. They stay as a robustness row;
        # this family (same structure, A shifted to spectral abscissa +0.1: a few mildly
        # unstable modes) is well posed at every size and gives the timing ratio.
        problems[f"hinfsyn shifted n={n}"] = _hinfsyn_plant(rng, n, abscissa=0.1)
    return problems


def measure(f, repeat=True):
    """Time `f` by the rule in the module doc; returns (stats dict, last result of f).

    With `repeat=False` only one call is made (no warm-up): for peers that may hang.
    """
    t0 = time.perf_counter()
    result = f()
    first = time.perf_counter() - t0
    if not repeat:
        return {"median": first, "min": first, "max": first, "reps": 1}, result
    min_reps = 1 if first > SLOW_CALL else 3
    times = []
    start = time.perf_counter()
    while len(times) < min_reps or (time.perf_counter() - start < MIN_TOTAL and len(times) < MAX_REPS):
        t0 = time.perf_counter()
        result = f()
        times.append(time.perf_counter() - t0)
    return {"median": float(np.median(times)), "min": min(times), "max": max(times),
            "reps": len(times)}, result


def care_relres(a, b, q, r, x):
    """Relative CARE residual, the formula of dkit's `CareSolution::residual` (S = 0)."""
    k = np.linalg.solve(r, b.T @ x)
    atx = a.T @ x
    xbk = x @ b @ k
    res = atx + atx.T - xbk + q
    return float(np.linalg.norm(res) / (2 * np.linalg.norm(atx) + np.linalg.norm(xbk) + np.linalg.norm(q)))


def _sb10ad_dkit_search(plant, nmeas, ncon):
    """sb10ad driven as dkit's hinfsyn searches (see the module doc); returns gamma."""
    import slycot

    a, b, c, d = plant
    n, m = b.shape
    p = c.shape[0]
    gamma = 1.0
    for _ in range(17):  # 1 .. 1e16, dkit's GAMMA_MAX_GROWTH
        try:
            slycot.sb10ad(n, m, p, ncon, nmeas, gamma, a, b, c, d, job=4)
            break
        except Exception:  # slycot raises on INFO != 0: not admissible at this gamma
            gamma *= 10.0
    else:
        raise RuntimeError("sb10ad: no admissible gamma up to 1e16")
    out = slycot.sb10ad(n, m, p, ncon, nmeas, gamma, a, b, c, d, job=1,
                        gtol=HINFSYN_REL_TOL * gamma)
    return float(out[0]), out[5:9]


def closed_loop_hinf(ac, bc, cc, dc):
    """||(Ac, Bc, Cc, Dc)||_inf by ab13dd, infinite when Ac is not Hurwitz (untimed check)."""
    import slycot

    if np.max(np.linalg.eigvals(ac).real) >= 0:
        return float("inf")
    n, m = bc.shape
    p = cc.shape[0]
    return float(slycot.ab13dd("C", "I", "N", "D", n, m, p, ac, np.eye(n), bc, cc, dc)[0])


def peer_names(kind):
    """The peers timed for a problem kind, in table order."""
    return {
        "care": ["scipy solve_continuous_are", "slycot sb02md"],
        "hinfnorm": ["slycot ab13dd"],
        "balred": ["python-control balred (slycot ab09ad)", "slycot ab09ad"],
        "hinfsyn": ["slycot sb10ad (dkit's gamma search)", "python-control hinfsyn (sb10ad JOB=3)"],
    }[kind]


def time_peer(p, peer):
    """Time one peer on one problem: a dict with median/min/max/reps and, where the peer
    gives one, `value` (care: trace X; hinfnorm: the norm; balred: first discarded Hankel
    singular value; hinfsyn: gamma) and `note`."""
    kind = p["kind"]
    if kind == "care":
        import scipy.linalg as sla
        import slycot

        a, b, q, r = (np.array(p[k]) for k in "ABQR")
        n = a.shape[0]
        if peer == "scipy solve_continuous_are":
            stats, x = measure(lambda: sla.solve_continuous_are(a, b, q, r))
        else:
            g = b @ np.linalg.solve(r, b.T)
            stats, out = measure(lambda: slycot.sb02md(n, a, g, q, "C"))
            x = out[0]
        stats["value"] = float(np.trace(x))
        stats["note"] = f"relres {care_relres(a, b, q, r, x):.1e}"
        return stats
    if kind == "hinfnorm":
        import slycot

        a, b, c, d = (np.array(p[k]) for k in "ABCD")
        n, m = b.shape
        pp = c.shape[0]
        e = np.eye(n)
        stats, out = measure(lambda: slycot.ab13dd("C", "I", "N", "D", n, m, pp, a, e, b, c, d))
        stats["value"] = float(out[0])
        return stats
    if kind == "balred":
        import control
        import slycot

        a, b, c, d = (np.array(p[k]) for k in "ABCD")
        n, m = b.shape
        pp = c.shape[0]
        order = p["order"]
        if peer.startswith("python-control"):
            sys_ = control.ss(a, b, c, d)
            stats, _ = measure(lambda: control.balred(sys_, order, method="truncate"))
        else:
            stats, _ = measure(lambda: slycot.ab09ad("C", "B", "N", n, m, pp, a, b, c, nr=order, tol=0.0))
        hsv = slycot.ab09ad("C", "B", "N", n, m, pp, a, b, c, nr=order, tol=0.0)[4]
        stats["value"] = float(hsv[order])
        return stats
    if kind == "hinfsyn":
        plant = tuple(np.array(p[k]) for k in "ABCD")
        if peer.startswith("slycot"):
            stats, (gamma, cl) = measure(lambda: _sb10ad_dkit_search(plant, p["nmeas"], p["ncon"]))
        else:
            import control

            sys_ = control.ss(*plant)
            stats, out = measure(lambda: control.hinfsyn(sys_, p["nmeas"], p["ncon"]), repeat=False)
            gamma = float(out[2])
            cl = (out[1].A, out[1].B, out[1].C, out[1].D)
        stats["value"] = gamma
        stats["note"] = f"closed loop ‖·‖∞ = {closed_loop_hinf(*cl):.5e}"
        return stats
    raise ValueError(f"unknown problem kind {kind!r}")


def main(argv):
    if len(argv) != 4:
        sys.stderr.write("usage: peers.py PROBLEMS.json NAME PEER\n")
        return 2
    problems = json.loads(open(argv[1]).read())
    name, peer = argv[2], argv[3]
    if name not in problems:
        sys.stderr.write(f"peers.py: no problem {name!r} in {argv[1]}\n")
        return 2
    try:
        result = time_peer(problems[name], peer)
    except Exception as e:  # a solver failure is a result, reported in the table
        result = {"error": f"{type(e).__name__}: {e}".strip()}
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
