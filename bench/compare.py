#!/usr/bin/env python3
"""Side-by-side timing of dkit against its peers (scipy, python-control + slycot), in one run.

Usage:  python3 bench/compare.py [--quick]

What it does, in order, so that every number in docs/performance.md comes from one run on one
machine:
  1. creates bench/.venv (if missing) and pip-installs the peers (numpy, scipy, control, slycot);
  2. generates the benchmark problems with a fixed seed and writes them to bench/out/problems.json;
  3. runs dkit's timing program (`cargo run --release --example bench_peers`) on that file;
  4. times the peers on the same problems, single-threaded (OMP/OPENBLAS/MKL threads = 1);
  5. prints a Markdown table of median times and the ratio dkit / peer, and writes it to
     bench/out/report.md.

Nothing here is used by the tests.
"""
import json
import os
import subprocess
import sys
import venv
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
VENV = ROOT / "bench" / ".venv"
OUT = ROOT / "bench" / "out"
PEERS = ["numpy", "scipy", "control", "slycot"]


def ensure_venv():
    py = VENV / "bin" / "python"
    if not py.exists():
        venv.create(VENV, with_pip=True)
        subprocess.check_call([str(py), "-m", "pip", "install", "-q", *PEERS])
    return py


def single_thread_env():
    env = dict(os.environ)
    for k in ["OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "RAYON_NUM_THREADS"]:
        env[k] = "1"
    return env


def main():
    quick = "--quick" in sys.argv
    if os.environ.get("DKIT_BENCH_INNER") != "1":
        py = ensure_venv()
        env = single_thread_env()
        env["DKIT_BENCH_INNER"] = "1"
        sys.exit(subprocess.call([str(py), __file__, *sys.argv[1:]], env=env))

    import numpy as np

    sys.path.insert(0, str(ROOT / "bench"))
    import peers  # noqa: E402  (bench/peers.py: problem generators and peer timers)

    OUT.mkdir(parents=True, exist_ok=True)
    problems = peers.generate(np.random.default_rng(20261212), quick=quick)
    (OUT / "problems.json").write_text(json.dumps(problems))

    cmd = ["cargo", "run", "--quiet", "--release", "--example", "bench_peers", "--",
           str(OUT / "problems.json")]
    ours = json.loads(subprocess.check_output(cmd, cwd=ROOT, env=single_thread_env()))
    theirs = peers.time_all(problems)

    lines = ["| problem | dkit (ms) | peer | peer (ms) | ratio dkit/peer |", "|---|---|---|---|---|"]
    for name, t_ours in ours.items():
        for peer, t_peer in theirs.get(name, {}).items():
            if t_ours is None:
                lines.append(f"| {name} | failed (see stderr) | {peer} | {t_peer * 1e3:.3f} | — |")
            else:
                lines.append(f"| {name} | {t_ours * 1e3:.3f} | {peer} | {t_peer * 1e3:.3f} | {t_ours / t_peer:.2f} |")
    import platform
    import scipy
    import control
    head = (f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
            f"python {platform.python_version()}, numpy {np.__version__}, scipy {scipy.__version__}, "
            f"control {control.__version__}; single-threaded; median of repeated runs")
    report = head + "\n\n" + "\n".join(lines) + "\n"
    (OUT / "report.md").write_text(report)
    print(report)


if __name__ == "__main__":
    main()
