"""Peer comparison of the mu upper bound (issue 5): cvxpy + an SDP solver on dkit's points.

Usage (from the repository root, with bench/.venv holding numpy and cvxpy + clarabel/scs):

    bench/.venv/bin/python bench/mu_peers.py            # runs the Rust side, then the peers
    bench/.venv/bin/python bench/mu_peers.py --no-run   # reuse bench/out/mu_points.json

The Rust side is `examples/bench_mu.rs` (run single-threaded, RAYON_NUM_THREADS=1): it times
`mu::mussv_system` on a 1000-point sweep of a 20-state system with four 3x3 full complex
blocks and writes the 12x12 matrices M(jw) of a subsample of the grid (every 50th point and
the peak) with its own bounds there. For each of those matrices this script solves the same
D-scaling LMI upper bound

    beta* = min beta  s.t.  M^H X M <= beta^2 X,  X = diag(x_i I_3) > 0,

a generalized eigenvalue problem, by bisection on beta of the SDP margin

    t*(beta) = min t  s.t.  sum_i x_i (M_i^H M_i - beta^2 E_i) <= t I,  sum_i x_i = 4,  x >= 0

(beta is feasible iff t* < 0; M_i are the rows of block i, E_i selects its columns): the same
formulation dkit's `upper_bound_lmi` brackets, compiled once with cvxpy (beta^2 a DPP
parameter) and re-solved at each bisection step. The final bound is certified from the
returned x: beta_cert = sigma_max(X^(1/2) M X^(-1/2)). Prints a Markdown table: time per
point, bound agreement, ratios.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np
import cvxpy as cp

BISECT_RTOL = 1e-7  # the relative bracket width dkit's LMI bound stops at (tol::LMI_TOL)


def cmat(d):
    return np.array(d["re"]) + 1j * np.array(d["im"])


class LmiBound:
    """The margin SDP for one matrix, compiled once; beta^2 is a parameter."""

    def __init__(self, m, sizes, solver):
        n = m.shape[1]
        # Solve for M/sigma_max(M) (as dkit does) and scale the bound back.
        self.scale = np.linalg.svd(m, compute_uv=False)[0]
        m = m / self.scale
        self.m, self.sizes, self.solver = m, sizes, solver
        self.failures = 0
        self.x = cp.Variable(len(sizes), nonneg=True)
        self.t = cp.Variable()
        self.b2 = cp.Parameter(nonneg=True)
        terms = []
        off = 0
        for i, k in enumerate(sizes):
            mi = m[off:off + k, :]
            a = mi.conj().T @ mi
            a = 0.5 * (a + a.conj().T)
            e = np.zeros((n, n))
            e[off:off + k, off:off + k] = np.eye(k)
            terms.append(self.x[i] * a - (self.x[i] * self.b2) * e)
            off += k
        lhs = sum(terms)
        cons = [self.t * np.eye(n) - lhs >> 0, cp.sum(self.x) == len(sizes),
                self.t >= -self.b2]
        self.prob = cp.Problem(cp.Minimize(self.t), cons)

    def margin(self, beta):
        self.b2.value = beta * beta
        try:
            self.prob.solve(solver=self.solver)
        except cp.error.SolverError:
            self.failures += 1
            return None, None
        if self.prob.status not in ("optimal", "optimal_inaccurate"):
            return None, None
        return self.t.value, np.array(self.x.value)

    def certify(self, x):
        d = np.concatenate([np.full(k, np.sqrt(max(xi, 1e-300))) for xi, k in zip(x, self.sizes)])
        n = (d[:, None] * self.m) / d[None, :]
        return np.linalg.svd(n, compute_uv=False)[0]

    def solve(self):
        """Bisection of the margin's root between rho(M) and sigma_max(M); returns
        (certified beta, number of SDP solves)."""
        sv = np.linalg.svd(self.m, compute_uv=False)[0]
        lo = max(abs(np.linalg.eigvals(self.m)))
        hi = sv
        best = sv
        solves = 0
        while hi - lo > BISECT_RTOL * hi and solves < 60:
            beta = 0.5 * (lo + hi)
            t, x = self.margin(beta)
            solves += 1
            if t is not None and t < -1e-9 * beta * beta:
                hi = beta
                best = min(best, self.certify(x))
                hi = min(hi, best)
            else:
                lo = beta
        return best * self.scale, solves


def run_rust(path):
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    cmd = ["cargo", "run", "--release", "--quiet", "--example", "bench_mu", "--", path]
    print("running:", " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--json", default="bench/out/mu_points.json")
    ap.add_argument("--no-run", action="store_true", help="reuse the JSON of a previous run")
    ap.add_argument("--solvers", default="CLARABEL,SCS")
    args = ap.parse_args()
    if not args.no_run:
        run_rust(args.json)
    with open(args.json) as f:
        doc = json.load(f)
    sizes = [r for r, _ in doc["structure"]]
    summ = doc["summary"]
    pts = doc["points"]
    rows = []
    for solver in args.solvers.split(","):
        if solver not in cp.installed_solvers():
            print(f"{solver}: not installed, skipped", file=sys.stderr)
            continue
        times, rels, solves, failures = [], [], 0, 0
        for p in pts:
            m = cmat(p["M"])
            t0 = time.perf_counter()
            lmi = LmiBound(m, sizes, solver)
            beta, k = lmi.solve()
            times.append(time.perf_counter() - t0)
            solves += k
            failures += lmi.failures
            rels.append((p["sweep_upper"] - beta) / beta)
        rows.append((solver, float(np.median(times)), float(np.max(np.abs(rels))),
                     solves / len(pts), failures))
    sweep_pp = summ["sweep_seconds"] / summ["sweep_points"]
    lmi_pp = float(np.median([p["lmi_seconds"] for p in pts]))
    print(f"| μ upper bound, 12×12, four 3×3 full blocks, {len(pts)} sweep points | time per point | "
          "max rel. diff. vs dkit sweep | SDP solves/point | time per SDP solve | ratio to dkit sweep |")
    print("|---|---|---|---|---|---|")
    print(f"| dkit sweep (`mussv_system`, 1 core, {summ['sweep_points']} points "
          f"in {summ['sweep_seconds'] * 1e3:.1f} ms) | {sweep_pp * 1e6:.1f} µs | — | — | — | 1 |")
    lmi_solves = float(np.mean([p['lmi_solves'] for p in pts]))
    print(f"| dkit LMI (`upper_bound_lmi`, clarabel on lapack-faer) | {lmi_pp * 1e3:.2f} ms | "
          f"{summ['worst_rel_sweep_vs_lmi']:.1e} | {lmi_solves:.1f} | "
          f"{lmi_pp / max(lmi_solves, 1) * 1e3:.1f} ms | {lmi_pp / sweep_pp:.0f} |")
    for solver, tpp, rel, spp, fails in rows:
        note = f", {fails} failed solves" if fails else ""
        print(f"| cvxpy {cp.__version__} + {solver} (bisection{note}) | {tpp * 1e3:.1f} ms | "
              f"{rel:.1e} | {spp:.1f} | {tpp / spp * 1e3:.1f} ms | {tpp / sweep_pp:.0f} |")
    print()
    print(f"dkit single matrix: mussv {summ['mussv_12x12_seconds'] * 1e6:.0f} µs, "
          f"upper_bound_lmi {summ['lmi_12x12_seconds'] * 1e3:.1f} ms; sweep max gap "
          f"{summ['sweep_max_gap']:.1e}, peak {summ['sweep_peak_upper']:.6f} at "
          f"ω = {summ['sweep_peak_frequency']:.4f}")


if __name__ == "__main__":
    main()
