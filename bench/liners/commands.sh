#!/bin/sh
# The liner study of 2026-12-15 (DEM, 4 s of rotation per liner from its settled bed, two runs at a time
# on 2 cores while two builds ran beside it: wall times are inflated, the physics is not).
millsim liners scenes/paper/fill0.toml --out bench/liners/run
# Kept here: liners.csv, liners.md, liners.png (+ .gp, .dat), and each run's summary.json and manifest.json.
