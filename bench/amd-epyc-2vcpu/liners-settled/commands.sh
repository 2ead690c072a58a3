#!/bin/sh
# The settled liner study of 2026-12-21 (DEM, 12 s of rotation per liner from its settled bed, statistics
# t = 4-12 s, two runs at a time on 2 cores; the machine otherwise idle, except a Bullet run beside the last
# liner). Run in three goes as the table grew (13 liners, then 36 bars of 1.5 and 1.75 cm, then 1.9 cm);
# each go kept the finished runs. The same in one go:
millsim liners scenes/paper/fill0.toml --out bench/amd-epyc-2vcpu/liners-settled --set run.startup_s=4 --duration 12
# The Bullet check of the chosen liner (bullet_bars36_1.9x4cm/):
millsim run scenes/paper/fill0.toml --engine bullet --set mill.liner.lifters=36 --set mill.liner.lifter_height_m=0.019 \
  --set mill.liner.lifter_width_m=0.04 --set run.startup_s=4 --set run.duration_s=12 --set outputs.shell_impacts=true --out bench/amd-epyc-2vcpu/liners-settled/bullet_bars36_1.9x4cm
# Kept here: liners.csv, liners.md, liners.png (+ .gp, .dat), and each run's summary.json and manifest.json.
