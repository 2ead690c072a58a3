#!/bin/sh
# The liner study of 2026-12-25 with its three wave rows (DEM, 12 s of rotation per liner from its settled bed,
# statistics t = 4-12 s, two runs at a time on 2 cores, niced beside a CI run and a niced campaign for its first
# beds). Kept here: liners.csv, liners.md, liners.png (+ .gp, .dat), and each run's summary.json and manifest.json.
millsim liners scenes/paper/fill0.toml --out bench/amd-epyc-2vcpu/liners-full-2026-12-25 --set run.startup_s=4 --duration 12
