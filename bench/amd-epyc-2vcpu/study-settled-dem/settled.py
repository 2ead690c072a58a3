#!/usr/bin/env python3
"""theta_B in the settled charge of the resolved DEM study, from t = 50 s.

Reads each fill level's flights from the resolved study's run (t = 1-73 s) and from its continuation
(run.sh: the same run carried on from its frame at t = 73 s to the end of the continuation) and gives:
- theta_B per fill level over detachments in [T0, end - median flight): the median with its IQR error,
  and the batch means (BLOCKS blocks of detachment time, the median of each; their mean and its
  standard error), and the weighted linear fits of both against fill, each slope's error with lack of
  fit (scaled by sqrt(chi2/dof) when the points scatter more than their errors) and without;
- the landings by class (toe side before C, past C, rising side): fraction, median and mode, and the
  toe-side median's slope;
- the continuation's own summaries (t = 73 s to its end): theta_B, the shell-impact peak and the power,
  each with its error, and their fits.
theta_B is on the tracker's branch [90, 450) deg: measured on the shell from the bottom point C in the
direction of rotation, 360 = C again.
  /usr/bin/python3 settled.py SRC CONT [T0] [BLOCKS]   (SRC = the resolved study, CONT = run.sh's OUT)
      also writes landings.csv.gz (the landings it uses) and fillN/summary.json, manifest.json (the
      continuation's) beside this script, so that
  /usr/bin/python3 settled.py --stored [T0] [BLOCKS]
      gives the same tables from those committed files alone.
Standard library only."""
import csv, gzip, json, math, os, shutil, statistics as st, sys

HERE = os.path.dirname(os.path.abspath(__file__))
STORED = sys.argv[1] == '--stored'
args = sys.argv[2:] if STORED else sys.argv[3:]
SRC, CONT = (HERE, HERE) if STORED else (sys.argv[1], sys.argv[2])
T0 = float(args[0]) if len(args) > 0 else 50.0
BLOCKS = int(args[1]) if len(args) > 1 else 6
FILLS = [0, 5, 10, 15]
MEDIAN_SE_PER_IQR = 1.2533141373155 / 1.3489795003921  # util/stats.h kMedianSePerIqr


def unwrap(t):
    return t if t >= 90 else t + 360


def quantile(v, q):  # linear interpolation between order statistics (util/stats.h quantile)
    s = sorted(v)
    h = (len(s) - 1) * q
    lo = math.floor(h)
    return s[lo] + (h - lo) * (s[min(lo + 1, len(s) - 1)] - s[lo])


def fit_full(x, y, se):
    """Weighted least squares y = a + b x (util/stats.h weighted_line_fit): returns b, its standard error
    from the weights alone, the same scaled by sqrt(chi2/dof) when chi2/dof > 1 (lack of fit), and chi2/dof
    (nan for two points)."""
    w = [1 / s ** 2 for s in se]
    S, Sx, Sy = sum(w), sum(a * b for a, b in zip(w, x)), sum(a * b for a, b in zip(w, y))
    Sxx, Sxy = sum(a * b * b for a, b in zip(w, x)), sum(a * b * c for a, b, c in zip(w, x, y))
    d = S * Sxx - Sx ** 2
    b = (S * Sxy - Sx * Sy) / d
    a = (Sy - b * Sx) / S
    se_b = math.sqrt(S / d)
    dof = len(x) - 2
    chi2 = sum(wi * (yi - a - b * xi) ** 2 for wi, xi, yi in zip(w, x, y))
    r = chi2 / dof if dof > 0 else float('nan')
    return b, se_b, se_b * math.sqrt(max(1.0, r)) if dof > 0 else se_b, r


def fit(x, y, se):
    """b and its standard error with lack of fit (the one a trend is judged on)."""
    b, _, e, _ = fit_full(x, y, se)
    return b, e


def slope_text(x, y, se, unit):
    b, e0, e, r = fit_full(x, y, se)
    lof = f"; chi2/dof {r:.1f}" if r == r else "; two points: lack of fit not judged"
    return f"{b:+.2f} +- {e:.2f} {unit} per % fill with lack of fit (+- {e0:.2f} from the points' own errors alone{lof})"


def mode(v, h=2.0, step=0.1):
    """Peak of a Gaussian kernel density (bandwidth h) on a `step` grid (observe/landing_classes.cpp)."""
    lo, hi = min(v), max(v)
    n = int((hi - lo) / step) + 1
    hist = [0] * n
    for a in v:
        hist[min(n - 1, int((a - lo) / step))] += 1
    reach = math.ceil(6 * h / step)
    ker = [math.exp(-0.5 * (k * step / h) ** 2) for k in range(-reach, reach + 1)]
    best, at = -1, 0
    for b_ in range(n):
        d = sum(hist[k] * ker[k - b_ + reach] for k in range(max(0, b_ - reach), min(n - 1, b_ + reach) + 1) if hist[k])
        if d > best:
            best, at = d, b_
    return lo + (at + 0.5) * step


CLASSES = [('toe side (before C)', 90, 360), ('past C (0-30 deg)', 360, 390), ('rising side (30-90 deg)', 390, 450)]


def flights(path):
    return [r for r in csv.DictReader(open(path)) if r['lands_below_axis'] == '1' and r['in_window'] == '1']


def summary(path):
    return json.load(open(path))


# Landings (lands below the axis, in the statistics window): fill -> [(t_G_s, theta_B_deg unwrapped)].
landings = {}
if STORED:
    for r in csv.DictReader(gzip.open(os.path.join(HERE, 'landings.csv.gz'), 'rt')):
        landings.setdefault(int(r['fill_pct']), []).append((float(r['t_G_s']), float(r['theta_B_deg'])))
else:
    for f in FILLS:
        rows_ = flights(f"{SRC}/runs/fill{f}/flights.csv") + flights(f"{CONT}/fill{f}/flights.csv")
        landings[f] = [(float(r['t_G_s']), unwrap(float(r['theta_B_deg']))) for r in rows_]
        os.makedirs(os.path.join(HERE, f"fill{f}"), exist_ok=True)
        for name in ('summary.json', 'manifest.json'):
            shutil.copy(f"{CONT}/fill{f}/{name}", os.path.join(HERE, f"fill{f}", name))
    with gzip.open(os.path.join(HERE, 'landings.csv.gz'), 'wt', newline='') as out:
        w = csv.writer(out)
        w.writerow(['fill_pct', 't_G_s', 'theta_B_deg'])
        for f in FILLS:
            for t, v in landings[f]:
                w.writerow([f, repr(t), repr(v)])
    CONT = HERE


print(f"theta_B (deg, from the bottom point C in the direction of rotation) over detachments from t = {T0:g} s")
print("sources: " + ("landings.csv.gz and fillN/summary.json beside this script" if STORED else
                     f"{SRC}/runs/fillN (t = 1-73 s) and its continuation {CONT}/fillN") + "\n")
rows = []
for f in FILLS:
    s = summary(f"{CONT}/fill{f}/summary.json")
    t_end = s['rotation_s'] - s['flight_time_median_s']
    th = [(t, v) for t, v in landings[f] if T0 <= t < t_end]
    vals = [v for _, v in th]
    med, q = st.median(vals), quantile(vals, 0.75) - quantile(vals, 0.25)
    width = (t_end - T0) / BLOCKS
    meds, counts = [], []
    for k in range(BLOCKS):
        blk = [v for t, v in th if T0 + k * width <= t < T0 + (k + 1) * width]
        counts.append(len(blk))
        meds.append(st.median(blk))
    rows.append(dict(fill=f, n=len(vals), median=med, iqr_se=MEDIAN_SE_PER_IQR * q / math.sqrt(len(vals)), blocks=meds, counts=counts,
                     block_mean=st.mean(meds), block_se=st.stdev(meds) / math.sqrt(BLOCKS), t_end=t_end, s=s))

print(f"| fill % | landings | median | IQR error | {BLOCKS} block medians (landings) | batch mean | batch-means error |")
print("|---|---|---|---|---|---|---|")
for r in rows:
    blk = ", ".join(f"{m:.1f} ({n})" for m, n in zip(r['blocks'], r['counts']))
    print(f"| {r['fill']} | {r['n']} | {r['median']:.1f} | {r['iqr_se']:.1f} | {blk} | {r['block_mean']:.1f} | {r['block_se']:.1f} |")
x = [r['fill'] for r in rows]
print(f"\ntheta_B slope, t = {T0:g} s to the end ({rows[0]['t_end']:.1f} s):")
print("  medians with IQR errors: " + slope_text(x, [r['median'] for r in rows], [r['iqr_se'] for r in rows], 'deg'))
print(f"  batch means ({BLOCKS} blocks):   " + slope_text(x, [r['block_mean'] for r in rows], [r['block_se'] for r in rows], 'deg'))
print("  batch means, 0-10 % only:  " + slope_text(x[:3], [r['block_mean'] for r in rows[:3]], [r['block_se'] for r in rows[:3]], 'deg'))

# B decomposed: the same landings by class (observe/landing_classes.h): fraction (binomial error), median
# (IQR error), mode (kernel density, 2 deg bandwidth).
print("\nThe landings by class (theta_B on the branch [90, 450); fraction +- binomial error; median +- IQR error; mode):")
print("| fill % | landings | " + " | ".join(c[0] for c in CLASSES) + " |")
print("|---|---|" + "---|" * len(CLASSES))
toe = []
for f in FILLS:
    t_end = next(r['t_end'] for r in rows if r['fill'] == f)
    vals = [v for t, v in landings[f] if T0 <= t < t_end]
    cells = []
    for name, lo, hi in CLASSES:
        cv = [v for v in vals if lo <= v < hi]
        p = len(cv) / len(vals)
        pe = math.sqrt(p * (1 - p) / len(vals))
        if cv:
            m = st.median(cv)
            me = MEDIAN_SE_PER_IQR * (quantile(cv, 0.75) - quantile(cv, 0.25)) / math.sqrt(len(cv))
            cells.append(f"{p:.2f} +- {pe:.2f}; {m:.1f} +- {me:.1f}; {mode(cv):.1f}")
            if lo == 90:
                toe.append((f, m, me))
        else:
            cells.append(f"{p:.2f}; -")
    print(f"| {f} | {len(vals)} | " + " | ".join(cells) + " |")
if len(toe) == len(FILLS):
    print("  toe-side median slope:   " + slope_text([t[0] for t in toe], [t[1] for t in toe], [t[2] for t in toe], 'deg'))

print(f"\nThe continuation alone (t = 73 s to {rows[0]['s']['rotation_s']:.0f} s), from its summary.json:")
print("| fill % | theta_B median | shell-impact peak | power, kW (full mill) | wall s |")
print("|---|---|---|---|---|")
L = rows[0]['s']['slice_length_m']
for r in rows:
    s = r['s']
    r['cont'] = dict(theta=unwrap(s['theta_B_median_deg']), theta_se=MEDIAN_SE_PER_IQR * s['theta_B_iqr_deg'] / math.sqrt(s['flights_landing']), peak=unwrap(s['theta_peak_shell_deg']), peak_se=s['theta_peak_shell_se_deg'],
                     power=s['power_kW_full_mill'], power_se=s['power_W_per_m_stderr'] * s['power_kW_full_mill'] / s['power_W_per_m'])
    c = r['cont']
    print(f"| {r['fill']} | {c['theta']:.1f} +- {c['theta_se']:.1f} | {c['peak']:.1f} +- {c['peak_se']:.1f} | {c['power']:.0f} +- {c['power_se']:.0f} | {s['wall_s']:.0f} |")
print("  theta_B slope (IQR errors): " + slope_text(x, [r['cont']['theta'] for r in rows], [r['cont']['theta_se'] for r in rows], 'deg'))
print("  shell-impact peak slope:    " + slope_text(x, [r['cont']['peak'] for r in rows], [r['cont']['peak_se'] for r in rows], 'deg'))
print("  power slope:                " + slope_text(x, [r['cont']['power'] for r in rows], [r['cont']['power_se'] for r in rows], 'kW'))
