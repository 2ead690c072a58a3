#!/usr/bin/python3
"""The STL liner's proof: parametric bars against the same liner from its STL, per engine, over seeds.

For each engine and metric: the mean over the seeds of each liner, its standard error from the seeds' spread
(sd / sqrt(n): independent replicates, every source of scatter in it), and beside it the runs' own standard
errors pooled (sqrt(sum se^2) / n, where the summary states them). The two liners agree on a metric when their
means differ by at most 2 combined standard errors, sqrt(SE_bars^2 + SE_stl^2), from the seeds' spread.
A run that stopped early (partial) or failed a health check is no data point: the script refuses it.
Usage: compare.py OUT (the folder run.sh wrote).
"""
import json
import math
import os
import sys

METRICS = [
    ("power_W_per_m", "power", "W/m"),
    ("detach_theta_median_deg", "detachment (median)", "deg"),
    ("shoulder_deg", "shoulder", "deg"),
    ("toe_deg", "toe", "deg"),
    ("theta_B_median_deg", "theta_B (median)", "deg"),
    ("outer_theta_B_median_deg", "theta_B, outer layer (median)", "deg"),
]


def load(out, engine, liner):
    runs = []
    for seed in range(1, 100):
        path = os.path.join(out, f"{engine}-{liner}-{seed}", "summary.json")
        if not os.path.exists(path):
            break
        j = json.load(open(path))
        if j.get("partial") or any(j.get("health", {}).values()):
            sys.exit(f"{path}: the run stopped early or failed a health check; it is no data point")
        runs.append(j)
    return runs


def stats(runs, key):
    vals = [r[key] for r in runs if r.get(key) is not None]
    ses = [r.get("measurements", {}).get(key, {}).get("se") for r in runs]
    n = len(vals)
    if n < 2:
        return None
    mean = sum(vals) / n
    sd = math.sqrt(sum((v - mean) ** 2 for v in vals) / (n - 1))
    own = math.sqrt(sum(s * s for s in ses)) / n if all(s is not None for s in ses) and len(ses) == n else None
    return mean, sd / math.sqrt(n), own, n


def main():
    out = sys.argv[1]
    print("# STL liner against the parametric liner: the paper's 0 % mill\n")
    print("Runs: `run.sh` (commands in OUT/commands.txt): scenes/paper/fill0.toml (36 bars of 1.9 x 4 cm on 72 staves) and")
    print("scenes/paper/fill0_stl.toml (the same liner from liner_bars36.stl), 14 s of rotation, statistics from t = 4 s, seeds 1-4.")
    print("SE seeds: the standard error of the mean over the seeds (sd / sqrt n); SE runs: the runs' own standard errors pooled.")
    print("z = |STL - bars| / sqrt(SE_bars^2 + SE_stl^2) from the seeds' SE; agreement: z <= 2.\n")
    verdicts = []
    for engine in ("dem", "bullet"):
        bars, stl = load(out, engine, "bars"), load(out, engine, "stl")
        if not bars or not stl:
            print(f"## {engine}: no runs\n")
            continue
        wall = [r.get("wall_s") for r in bars], [r.get("wall_s") for r in stl]
        print(f"## {engine} ({len(bars)} + {len(stl)} runs)\n")
        print("| metric | bars | SE seeds | SE runs | STL | SE seeds | SE runs | STL - bars | z | within 2 SE |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for key, name, unit in METRICS:
            a, b = stats(bars, key), stats(stl, key)
            if a is None or b is None:
                print(f"| {name} ({unit}) | n/a | | | n/a | | | | | |")
                continue
            comb = math.sqrt(a[1] ** 2 + b[1] ** 2)
            z = abs(b[0] - a[0]) / comb if comb > 0 else (0.0 if b[0] == a[0] else math.inf)
            ok = z <= 2
            verdicts.append((engine, name, ok))
            f = (lambda v: "" if v is None else f"{v:.4g}")
            print(f"| {name} ({unit}) | {a[0]:.4g} | {f(a[1])} | {f(a[2])} | {b[0]:.4g} | {f(b[1])} | {f(b[2])} | {b[0] - a[0]:+.3g} | {z:.2f} | {'yes' if ok else 'NO'} |")
        if all(w is not None for w in wall[0] + wall[1]):
            print(f"\nWall time per run (s): bars {', '.join(f'{w:.0f}' for w in wall[0])}; STL {', '.join(f'{w:.0f}' for w in wall[1])} (two runs at a time, beside a niced campaign: not a benchmark).")
        print()
    bad = [f"{e} {n}" for e, n, ok in verdicts if not ok]
    print("Verdict: " + ("every metric within 2 combined SE in both engines." if not bad else "outside 2 combined SE: " + "; ".join(bad) + "."))


if __name__ == "__main__":
    main()
