#!/bin/sh
# The resolved DEM study of 2026-12-15 on the paper scenes' new liner (36 bars of 2 x 4 cm), 24 s of
# statistics per fill level, two runs at a time on 2 cores (one DEM thread each), while other work ran on
# the machine for its first half (load 3-4.5): 3616 s wall. Built with the commit of 2026-12-15 17:16
# (94b443b, before the presentation merge, so the CSVs and flights.csv carry that commit's column names).
millsim study scenes/paper/fill0.toml scenes/paper/fill5.toml scenes/paper/fill10.toml scenes/paper/fill15.toml \
  --engine dem --fidelity resolved --out bench/experiments/2026-12-15-resolved-study-2cm-bars/run
# Kept here: report.md, the tables, the figures with their scripts, each run's summary.json and manifest.json.
