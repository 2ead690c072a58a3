#!/usr/bin/env python3
"""Every committed study's trends against the fill level, each slope with its error from the points' own
errors and with lack of fit (the covariance scaled by chi2/dof when the points scatter about the line more
than their errors allow; util/stats.h weighted_line_fit), from the runs' committed summary.json files.

  /usr/bin/python3 bench/amd-epyc-2vcpu/trends_lack_of_fit.py

Angles theta_* are unwrapped onto the tracker's branch [90, 450) deg (from the bottom point C in the
direction of rotation), as the study fits them. Standard library only."""
import json, math, os

HERE = os.path.dirname(os.path.abspath(__file__))
STUDIES = ['study-default-bullet', 'study-full-bullet', 'study-full-dem', 'study-resolved-dem',
           '../experiments/2026-12-21-resolved-study-24s', '../experiments/2026-12-15-resolved-study-2cm-bars']
KEYS = [('theta_B_median_deg', 'deg'), ('theta_peak_shell_deg', 'deg'), ('power_kW_full_mill', 'kW')]


def fit(x, y, se):
    w = [1 / s ** 2 for s in se]
    S, Sx, Sy = sum(w), sum(a * b for a, b in zip(w, x)), sum(a * b for a, b in zip(w, y))
    Sxx, Sxy = sum(a * b * b for a, b in zip(w, x)), sum(a * b * c for a, b, c in zip(w, x, y))
    d = S * Sxx - Sx ** 2
    b = (S * Sxy - Sx * Sy) / d
    a = (Sy - b * Sx) / S
    e0 = math.sqrt(S / d)
    dof = len(x) - 2
    chi2 = sum(wi * (yi - a - b * xi) ** 2 for wi, xi, yi in zip(w, x, y))
    r = chi2 / dof if dof > 0 else float('nan')
    return b, e0, e0 * math.sqrt(max(1.0, r)) if dof > 0 else e0, r


def verdict(b, e):
    return 'falls' if b + 2 * e < 0 else 'rises' if b - 2 * e > 0 else 'not resolved'


for study in STUDIES:
    runs = os.path.join(HERE, study, 'runs')
    if not os.path.isdir(runs):
        continue
    rows = []
    names = [n for n in os.listdir(runs) if n.startswith('fill') and n[4:].isdigit() and os.path.isdir(os.path.join(runs, n))]
    for name in sorted(names, key=lambda n: int(n[4:])):
        s = json.load(open(os.path.join(runs, name, 'summary.json')))
        rows.append((int(name.replace('fill', '')), s))
    print(f"{study}:")
    for key, unit in KEYS:
        x, y, se = [], [], []
        for fill, s in rows:
            v, m = s.get(key), s.get('measurements', {}).get(key, {})
            if v is None or m.get('se') is None:
                continue
            if key.startswith('theta_'):
                v = v if v >= 90 else v + 360
            x.append(fill), y.append(v), se.append(m['se'])
        if len(x) < 2:
            continue
        b, e0, e, r = fit(x, y, se)
        print(f"  {key:24s} {b:+.2f} +- {e:.2f} {unit} per % with lack of fit (chi2/dof {r:.1f}); +- {e0:.2f} from the points' errors alone: "
              f"{verdict(b, e)} (alone: {verdict(b, e0)})")
# The resolved study's batch means (6 blocks per run; report.md there, "The errors, checked by batch means").
x, y, se = [0, 5, 10, 15], [338.5, 343.0, 347.4, 383.1], [0.8, 0.3, 1.0, 11.9]
b, e0, e, r = fit(x, y, se)
print(f"study-resolved-dem batch means: theta_B {b:+.2f} +- {e:.2f} deg per % with lack of fit (chi2/dof {r:.1f}); +- {e0:.2f} alone: {verdict(b, e)}")
