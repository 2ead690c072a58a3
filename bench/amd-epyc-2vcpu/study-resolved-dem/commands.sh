#!/bin/sh
# The resolved DEM study of 2026-12-21 (72 s of statistics per fill level, the paper scenes' 36 bars of
# 1.9 x 4 cm), two runs at a time on 2 cores (one DEM thread each), costliest first; 4139 s wall. The
# machine also ran a Bullet profile and a rebuild beside it for about 40 of those minutes. Built with e49949b.
millsim study --engine dem --fidelity resolved --out bench/amd-epyc-2vcpu/study-resolved-dem
# The report was then rewritten with 5bfc27e (the 15 % median, 7.1 deg, is 367.1 on the tracker's branch;
# e49949b's report had fitted 7.1 and printed a fall of -2.28 deg per %):
millsim study --engine dem --fidelity resolved --out bench/amd-epyc-2vcpu/study-resolved-dem --report-only
# Kept here: report.md, the tables, the figures with their scripts, each run's summary.json and manifest.json.
# Rewritten again with the batch-means check of theta_B's errors (report.md, "The errors, checked by batch
# means": 0.93 +- 0.12 deg per % with 6 time blocks per run):
millsim study --engine dem --fidelity resolved --out bench/amd-epyc-2vcpu/study-resolved-dem --report-only
