#!/bin/sh
# The first-revolution liner study, run again on 2026-12-21 with the 16 liners and today's engine (DEM, 4 s of
# rotation per liner from its settled bed, statistics t = 1-4 s, two runs at a time on 2 cores, the machine
# otherwise idle). The 2026-12-15 table (13 liners) is in git history and quoted in docs/liners.md.
millsim liners scenes/paper/fill0.toml --out bench/amd-epyc-2vcpu/liners-first-revolution/run
# Kept here: liners.csv, liners.md, liners.png (+ .gp, .dat), and each run's summary.json and manifest.json.
