#!/bin/sh
# The README's main job on 2026-12-23: the default study (Bullet, 20 mm coal, 5 s per fill level, each fill
# level from a bed settled by the DEM engine) on the paper scenes' 36 bars of 1.9 x 4 cm; 302 s wall on 2 cores
# (the other core partly taken by a helper's Bullet experiments). Built with 3be92bf's code: coal's own
# Bullet step (a quarter of its radius at the impact speed: 1/1337 s with 20 mm coal), the DEM's stiffness
# from the materials (its settled beds), the study's rule that a run that did not finish is no data point.
# Run from a fresh directory, as the README writes it (the mainjob test does the same):
millsim study --out out/study
# Kept here: report.md, the tables, the figures with their scripts, study.log, each run's summary.json and
# manifest.json.
