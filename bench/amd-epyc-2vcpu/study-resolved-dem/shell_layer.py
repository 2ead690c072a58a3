#!/usr/bin/python3
# Who rides the shell: per stored frame of a run, the balls and the coal spheres within one own diameter of
# the shell on the rising side (0 <= theta < 180 deg), and the tracked landings by second of detachment.
# usage: shell_layer.py RUNDIR [RUNDIR ...]   (needs the run's frames/ and flights.csv; python/millsim_io.py)
import csv, sys
from pathlib import Path
sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "python"))
import numpy as np
import millsim_io as m

for run in sys.argv[1:]:
    R = 1.75  # the paper mill's radius. m
    for f in sorted(Path(run, "frames").glob("frame_*.msf")):
        F = m.read_frame(f)
        if F.time_s > 6.5 and round(F.time_s) % 12: continue
        pos, r = np.asarray(F.positions), np.asarray(F.radius)
        ball = r > 0.021
        rho = np.hypot(pos[:, 1], pos[:, 2])
        th = np.degrees(np.arctan2(-pos[:, 1], -pos[:, 2])) % 360
        near = ((R - rho - r) < 2 * r) & (th < 180)
        print(f"{run}: t = {F.time_s:5.1f} s: balls {int((near & ball).sum())}, coal {int((near & ~ball).sum())} within a diameter of the rising shell")
    per_s = {}
    for row in csv.DictReader(open(Path(run, "flights.csv"))):
        if row["in_window"] == "1" and row["lands_below_axis"] == "1" and float(row["t_G_s"]) < 12:
            k = int(float(row["t_G_s"]))
            per_s[k] = per_s.get(k, 0) + 1
    print(f"{run}: landings by second of detachment: {dict(sorted(per_s.items()))}")
