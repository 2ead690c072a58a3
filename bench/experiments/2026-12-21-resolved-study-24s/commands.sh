#!/bin/sh
# The resolved DEM study of 2026-12-21 on the paper scenes' liner of that day (36 bars of 1.9 x 4 cm), 24 s
# of statistics per fill level, two runs at a time on 2 cores (one DEM thread each); a fresh-clone CI run
# shared the machine for its first ~16 minutes. Built with 9781314.
millsim study --engine dem --fidelity resolved --out bench/experiments/2026-12-21-resolved-study-24s
# Kept here: report.md, the tables, the figures with their scripts, each run's summary.json and manifest.json.
