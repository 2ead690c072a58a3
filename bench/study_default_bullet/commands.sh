#!/bin/sh
# The README's main job on 2026-12-21: the default study (Bullet, 20 mm coal, 5 s per fill level) on the
# paper scenes' 36 bars of 1.9 x 4 cm with the uniform-grid broadphase; 245 s wall on 2 cores, the machine
# alone. Built with 1cd925c's code (plus the resolution-plan wording of 5c04bd2's parent).
millsim study --out bench/study_default_bullet
# Report rewritten with the batch-means check (theta_B's landings per block of detachment time):
millsim study --out bench/study_default_bullet --report-only
# Kept here: report.md, the tables, the figures with their scripts, each run's summary.json and manifest.json.
