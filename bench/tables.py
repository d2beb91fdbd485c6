#!/usr/bin/env python3
"""Compact per-issue Markdown tables from the raw results of bench/compare.py.

Usage:  python3 bench/tables.py [bench/out/results.json]

bench/compare.py writes one wide row per (problem, peer) to bench/out/report.md; this script
reads the same run's bench/out/results.json and prints the tables docs/performance.md shows
(one row per problem, every peer side by side). Times are medians in ms with [min–max] and
the number of timed runs; a failure or timeout is printed as such. Plain python, no venv needed.
"""
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def t(r):
    if "timeout" in r:
        return f"timeout (> {r['timeout']:.0f} s)"
    if "error" in r:
        return "**failed**"
    return f"{r['median'] * 1e3:.3g} [{r['min'] * 1e3:.3g}–{r['max'] * 1e3:.3g}] ({r['reps']})"


def ratio(a, b):
    if "median" in a and "median" in b and b["median"] > 0:
        return f"**{a['median'] / b['median']:.2f}**"
    return "—"


def note_part(r, key):
    """The part of r['note'] after `key` (e.g. 'relres'), or ''."""
    for part in r.get("note", "").split(";"):
        part = part.strip()
        if part.startswith(key):
            return part[len(key):].strip(" =")
    return ""


def value(r, fmt="{:.6g}"):
    return fmt.format(r["value"]) if r.get("value") is not None and "median" in r else "—"


def main():
    path = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "bench" / "out" / "results.json"
    data = json.loads(path.read_text())
    res = data["results"]
    print(data["header"])
    by_kind = {}
    for name, e in res.items():
        by_kind.setdefault(name.split(" n=")[0], []).append((int(name.split("n=")[1]), name, e))
    for rows in by_kind.values():
        rows.sort()

    print("\n#### CARE\n")
    print("| n | dkit `care` | scipy `solve_continuous_are` | ratio | slycot `sb02md` | ratio "
          "| relres dkit / scipy / sb02md |")
    print("|---|---|---|---|---|---|---|")
    for n, _, e in by_kind.get("care", []):
        d, s, y = e["dkit"], e["peers"]["scipy solve_continuous_are"], e["peers"]["slycot sb02md"]
        rel = " / ".join(note_part(r, "relres") or "—" for r in (d, s, y))
        print(f"| {n} | {t(d)} | {t(s)} | {ratio(d, s)} | {t(y)} | {ratio(d, y)} | {rel} |")

    print("\n#### H∞ norm\n")
    print("| n | dkit `hinfnorm` | slycot `ab13dd` | ratio | ‖G‖∞ dkit / ab13dd |")
    print("|---|---|---|---|---|")
    for n, _, e in by_kind.get("hinfnorm", []):
        d, y = e["dkit"], e["peers"]["slycot ab13dd"]
        print(f"| {n} | {t(d)} | {t(y)} | {ratio(d, y)} | {value(d)} / {value(y)} |")

    print("\n#### Balanced truncation to order 10\n")
    print("| n | dkit `balanced_truncation` | python-control `balred` | ratio | slycot `ab09ad` | ratio "
          "| σ₁₁ dkit / ab09ad |")
    print("|---|---|---|---|---|---|---|")
    for n, _, e in by_kind.get("balred", []):
        d = e["dkit"]
        c = e["peers"]["python-control balred (slycot ab09ad)"]
        y = e["peers"]["slycot ab09ad"]
        print(f"| {n} | {t(d)} | {t(c)} | {ratio(d, c)} | {t(y)} | {ratio(d, y)} | {value(d)} / {value(y)} |")

    print("\n#### hinfsyn (nmeas = ncon = 2)\n")
    print("| plant | dkit `hinfsyn` | γ dkit (‖F_l‖∞) | slycot `sb10ad`, dkit's γ search | γ sb10ad (‖F_l‖∞) "
          "| ratio | python-control `hinfsyn` | γ |")
    print("|---|---|---|---|---|---|---|---|")
    for family in ("hinfsyn shifted", "hinfsyn"):
        for n, name, e in by_kind.get(family, []):
            d = e["dkit"]
            y = e["peers"]["slycot sb10ad (dkit's gamma search)"]
            c = e["peers"]["python-control hinfsyn (sb10ad JOB=3)"]

            def g(r):
                if "median" not in r:
                    return "—"
                cl = note_part(r, "closed loop ‖·‖∞")
                return f"{r['value']:.6g} ({float(cl):.6g})" if cl else f"{r['value']:.6g}"

            print(f"| {name} | {t(d)} | {g(d)} | {t(y)} | {g(y)} | {ratio(d, y)} | {t(c)} | {g(c)} |")

    failures = [(name, side, r["error"]) for name, e in res.items()
                for side, r in [("dkit", e["dkit"]), *e["peers"].items()] if "error" in r]
    if failures:
        print("\nFailures (verbatim):\n")
        for name, side, msg in failures:
            print(f"* {name}, {side}: {msg}")


if __name__ == "__main__":
    main()
