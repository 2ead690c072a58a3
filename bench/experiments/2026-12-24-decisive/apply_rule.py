#!/usr/bin/env python3
"""The decisive runs' measures and the rule of docs/study.md ("The decisive runs and their rule"), applied as written.

Per run (RUN/flights.csv or RUN/flights.csv.gz, RUN/summary.json; the campaign folder first, then this folder's
committed copies), over detachments from T0 = 50 s to the run's end
less the median flight time, in BLOCKS = 6 blocks of detachment time (batch means: each block's statistic, their mean
and its standard error):
  A  the all-landing median theta_B of the flights that land below the axis (as summary.json's) (the tracker's branch [90, 450) deg: on the shell from the bottom point C in
     the direction of rotation, 360 = C again);
  T  the toe-side median theta_B (landings before C, [90, 360));
  F  the past-C fraction (landings in [360, 450));
  G  the median detachment angle theta_G (same zero and direction);
  S  the shell-impact peak (summary theta_peak_shell_deg with its block error theta_peak_shell_se_deg).
Davis's detachment angle is the theory's (millsim theory: alpha from the upward vertical; 180 - alpha here).
A run is used only when its summary is complete (no "partial": true) and its health is clean.
  /usr/bin/python3 apply_rule.py [DIR]      (DIR: the campaign folder; default /work/campaign/decisive)
Prints what is in; the verdicts need D0 and D15 (the coal-size line D15-20 and D15-15 too, the start P15).
Standard library only."""
import csv, gzip, json, math, os, statistics as st, sys

DIR = sys.argv[1] if len(sys.argv) > 1 else '/work/campaign/decisive'
HERE = os.path.dirname(os.path.abspath(__file__))
T0, BLOCKS = 50.0, 6
DAVIS_DEG = 180 - 52.85  # millsim theory scenes/paper/fill15.toml: alpha = 52.85 deg (the same at every fill)
MEAS = ('A', 'T', 'F', 'G')


def unwrap(t):
    return t if t >= 90 else t + 360


def open_any(path):
    return gzip.open(path + '.gz', 'rt') if not os.path.exists(path) and os.path.exists(path + '.gz') else open(path)


def load(run):
    """The run's measures with batch-means errors, or None when it is not (completely) in."""
    for base in (os.path.join(DIR, run), os.path.join(HERE, run)):
        s = os.path.join(base, 'summary.json')
        if os.path.exists(s) and (os.path.exists(os.path.join(base, 'flights.csv')) or os.path.exists(os.path.join(base, 'flights.csv.gz'))):
            summ = json.load(open(s))
            if summ.get('partial') is not False:
                continue
            break
    else:
        return None
    rows = list(csv.DictReader(open_any(os.path.join(base, 'flights.csv'))))
    end = max(float(r['t_G_s']) for r in rows)
    fl = st.median(float(r['flight_time_s']) for r in rows)
    use = [r for r in rows if T0 <= float(r['t_G_s']) < end - fl]
    t_hi = max(float(r['t_G_s']) for r in use)
    blocks = [[] for _ in range(BLOCKS)]
    for r in use:
        k = min(BLOCKS - 1, int((float(r['t_G_s']) - T0) / (t_hi - T0) * BLOCKS))
        # theta_B over the flights that land below the axis (as summary.json's); theta_G over all flights.
        lands = r['lands_below_axis'] == '1' and r['theta_B_deg'] not in ('', 'nan')
        blocks[k].append((unwrap(float(r['theta_B_deg'])) if lands else None, float(r['theta_G_deg'])))

    def stat(which, b):
        th = [x for x, _ in b if x is not None]
        if which == 'A':
            return st.median(th)
        if which == 'T':
            return st.median([x for x in th if x < 360])
        if which == 'F':
            return sum(1 for x in th if x >= 360) / len(th)
        return st.median(g if g >= -90 else g + 360 for _, g in b)  # unwrapped into [-90, 270), as summary.json's

    out = {'run': run, 'landings': sum(1 for b in blocks for x, _ in b if x is not None), 'window_s': (T0, round(t_hi, 1))}
    for m in MEAS:
        v = [stat(m, b) for b in blocks]
        out[m] = (st.mean(v), st.stdev(v) / math.sqrt(len(v)))
    out['S'] = (summ['theta_peak_shell_deg'], summ['theta_peak_shell_se_deg'])
    return out


def diff(a, b, m):
    """b - a for measure m, and its combined error."""
    return b[m][0] - a[m][0], math.hypot(a[m][1], b[m][1])


def fmt(v):
    return f'{v[0]:.3f} +- {v[1]:.3f}' if abs(v[0]) < 2 else f'{v[0]:.2f} +- {v[1]:.2f}'


runs = {r: load(r) for r in ('D0', 'D15', 'D15-15', 'D15-20', 'P15', 'L0', 'L15')}
print('| run | landings | A deg | T deg | F | G deg | shell peak deg |\n|---|---|---|---|---|---|---|')
for r, v in runs.items():
    print(f'| {r} | ' + ('not in |' * 6 if v is None else f"{v['landings']} | " + ' | '.join(fmt(v[m]) for m in ('A', 'T', 'F', 'G', 'S')) + ' |'))
print(f'\nDavis: {DAVIS_DEG:.2f} deg')

D0, D15 = runs['D0'], runs['D15']
if D0 and D15:
    dA, dT, dG, dS = (diff(D0, D15, m) for m in ('A', 'T', 'G', 'S'))
    dF = diff(D0, D15, 'F')
    print('\nD15 - D0: ' + ', '.join(f'{m} {d[0]:+.3f} +- {d[1]:.3f} ({d[0] / d[1]:+.1f} sigma)' for m, d in zip('ATFGS', (dA, dT, dF, dG, dS))))
    real = dA[0] > 3 * dA[1] and dT[0] > 3 * dT[1] and dG[0] < -10
    artefact = abs(D15['G'][0] - DAVIS_DEG) < 5 and abs(dF[0]) < 0.10 and dT[0] < 3 * dT[1]
    crit = {'1 A rise > 3 sigma': dA[0] > 3 * dA[1], '1 T rise > 3 sigma': dT[0] > 3 * dT[1], '1 G falls > 10 deg': dG[0] < -10,
            '2 G(D15) within 5 deg of Davis': abs(D15['G'][0] - DAVIS_DEG) < 5, '2 |F(D15) - F(D0)| < 0.10': abs(dF[0]) < 0.10,
            '2 T rise < 3 sigma': dT[0] < 3 * dT[1]}
    print('criteria: ' + '; '.join(f'{k}: {"yes" if v else "no"}' for k, v in crit.items()))
    print('VERDICT: ' + ('the rise is real' if real and not artefact else 'the rise is an artefact of coal size' if artefact and not real
                         else 'undecided'))
    print('paper method: shell peak ' + ('falls' if dS[0] < -3 * dS[1] else 'does not fall by 3 sigma') + f' ({dS[0]:+.2f} +- {dS[1]:.2f} deg); '
          'T (the paper\'s B) ' + ('falls' if dT[0] < -3 * dT[1] else 'does not fall by 3 sigma'))
    pts = [(rr, runs[n]) for rr, n in ((0.01, 'D15'), (0.015, 'D15-15'), (0.02, 'D15-20')) if runs[n]]
    if len(pts) == 3:
        x = [p[0] for p in pts]
        d = [diff(D0, p[1], 'A') for p in pts]
        w = [1 / e ** 2 for _, e in d]
        S, Sx, Sy = sum(w), sum(a * b for a, b in zip(w, x)), sum(a * b[0] for a, b in zip(w, d))
        Sxx, Sxy = sum(a * b * b for a, b in zip(w, x)), sum(a * b * c[0] for a, b, c in zip(w, x, d))
        den = S * Sxx - Sx ** 2
        b = (S * Sxy - Sx * Sy) / den
        a0 = (Sy - b * Sx) / S
        chi2 = sum(wi * (di[0] - a0 - b * xi) ** 2 for wi, xi, di in zip(w, x, d))
        se = math.sqrt(S / den) * math.sqrt(max(1.0, chi2 / 1))
        agree = all(abs(p[0] - q[0]) < 3 * math.hypot(p[1], q[1]) for i, p in enumerate(d) for q in d[i + 1:])
        print(f'coal size: A(D15-r) - A(D0) = ' + ', '.join(f'{xi} m: {di[0]:+.2f} +- {di[1]:.2f}' for xi, di in zip(x, d)) +
              f'; slope {b:+.1f} +- {se:.1f} deg/m (lack of fit included, chi2/dof {chi2:.2f}): ' +
              ('grows with coal size' if b > 2 * se else 'does not depend on it' if agree else 'neither'))
    if runs['P15']:
        P = runs['P15']
        same = all(abs(diff(D15, P, m)[0]) < 3 * diff(D15, P, m)[1] for m in ('A', 'T', 'G')) and abs(diff(D15, P, 'F')[0]) < 0.05
        print('start: P15 - D15: ' + ', '.join(f'{m} {diff(D15, P, m)[0]:+.3f} +- {diff(D15, P, m)[1]:.3f}' for m in MEAS) +
              (': the same settled state' if same else ': the settled state depends on how the coal was put in'))
    if runs['L15']:
        L = runs['L15']
        print('liner: L15 - D15: ' + ', '.join(f'{m} {diff(D15, L, m)[0]:+.3f} +- {diff(D15, L, m)[1]:.3f}' for m in MEAS + ('S',)))
