#!/usr/bin/python3
"""Vibration maps of one run's whole band-passed accelerometer signal (shell_vibration.csv with signal_s covering the
window): the observer's mean-square map and statistics that weight the shell's transients more (the fourth power,
the 99th percentile of |y|, the rate of samples beyond 4 RMS), each with its FWHM and a jackknife error over 0.5 s
blocks; then the narrowest mean-square map a shell driven by the direct impacts alone would give: the run's
impact-energy map convolved with the shell's point spread (FWHM 15.2 deg over a mean-square floor of 0.032 of the
peak: the test "the shell's spread", 2 % damping, the 3 deg smoothing included). Usage: maps.py RUN_DIR"""
import sys, json
import numpy as np

d = sys.argv[1]
raw = np.loadtxt(d + "/shell_vibration.csv", delimiter=",", skiprows=1)
t = raw[:, 0]
ns = (raw.shape[1] - 1) // 3
th = np.concatenate([raw[:, 1 + 3 * k] for k in range(ns)])
y = np.concatenate([raw[:, 3 + 3 * k] for k in range(ns)])
tt = np.concatenate([t] * ns)
bins = np.floor(np.mod(th, 360.0)).astype(int)
blk = np.floor((tt - t[0]) / 0.5).astype(int)
nb = blk.max() + 1
rms = np.sqrt(np.mean(y * y))

def smooth(v, sigma=3.0):
    k = np.arange(-int(4 * sigma), int(4 * sigma) + 1)
    w = np.exp(-0.5 * (k / sigma) ** 2); w /= w.sum()
    out = np.zeros(360)
    for o, ww in zip(k, w): out += ww * np.roll(v, o)
    return out

def fwhm(v):
    i = int(np.argmax(v)); top = v[i]; half = top / 2
    def side(s):
        for dd in range(1, 360):
            a = v[(i + s * dd) % 360]
            if a < half:
                b = v[(i + s * (dd - 1)) % 360]
                return dd - (half - a) / (b - a)
        return np.nan
    return i + 0.5, side(-1) + side(1)

def stat_map(sel, kind):
    b, yy = bins[sel], y[sel]
    n = np.bincount(b, minlength=360).astype(float)
    if kind == "ms": v = np.bincount(b, yy * yy, minlength=360) / np.maximum(n, 1)
    elif kind == "p4": v = np.bincount(b, yy ** 4, minlength=360) / np.maximum(n, 1)
    elif kind == "exceed": v = np.bincount(b, (np.abs(yy) > 4 * rms).astype(float), minlength=360) / np.maximum(n, 1)
    elif kind == "p99":
        v = np.zeros(360)
        for i in range(360):
            s = np.abs(yy[b == i]); v[i] = np.percentile(s, 99) if s.size else 0
    return smooth(v)

out = {}
for kind in ["ms", "p4", "exceed", "p99"]:
    peak, w = fwhm(stat_map(np.ones_like(y, bool), kind))
    jk = np.array([fwhm(stat_map(blk != k, kind))[1] for k in range(nb)])
    se = np.sqrt((nb - 1) / nb * np.sum((jk - jk.mean()) ** 2))
    out[kind] = dict(peak_deg=peak, fwhm_deg=w, fwhm_se_deg=se)
    print(f"{kind:7s} peak {peak:6.1f} deg  FWHM {w:6.1f} +- {se:4.1f} deg  ({nb} blocks)")
m = np.genfromtxt(d + "/shell_impacts.csv", delimiter=",", names=True)
e = m["impact_energy_J"]
x = np.arange(-180, 180) + 0.0
def conv(v, k):
    return np.real(np.fft.ifft(np.fft.fft(v) * np.fft.fft(np.fft.ifftshift(k))))
g = np.exp(-0.5 * (x / (15.2 / (2 * np.sqrt(2 * np.log(2))))) ** 2)
spread = (1 - 0.032) * g + 0.032
print("impact map (3 deg smoothing): peak %.1f, FWHM %.1f deg" % fwhm(conv(e, np.exp(-0.5 * (x / 3.0) ** 2))))
print("impacts through the shell's spread: peak %.1f, FWHM %.1f deg" % fwhm(conv(e, spread)))
s = json.load(open(d + "/summary.json"))
for k in ["theta_peak_vibration_deg", "theta_peak_vibration_width_deg", "theta_peak_vibration_width_se_deg", "theta_peak_shell_deg",
          "theta_peak_width_deg", "theta_peak_width_se_deg"]:
    if k in s: print(k, s[k])
json.dump(out, open(d + "/maps.json", "w"), indent=1)
