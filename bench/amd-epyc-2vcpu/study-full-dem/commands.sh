#!/bin/sh
# The paper study at full fidelity with the DEM engine, 2026-12-23: the scenes as written (coal r = 0.01 m:
# 14 804 / 29 607 / 44 411 coal spheres at 5 / 10 / 15 %), 1.5 s settling, 5 s of rotation, statistics from
# t = 1 s, each fill level from a bed settled by the DEM; two runs at a time, one thread each, this 2-core
# machine (its other work: a documentation rewrite and, for 8 minutes, one build on the core fill15 left free).
#
# How it ran, as the logs say:
# 1. Started about 17:08 UTC with the build of 0d1297e (the DEM's stiffness from the materials, the study rule that
#    an unfinished run is no data point). The four beds were settled one after another (done 17:09, 17:12, 17:18, 17:27; fill15's 458 s).
#    fill10 stopped at t = 2.155 s on the speed check of that build (a coal sphere at 14.31 m/s against
#    1.6 x the ball bound 14.22 m/s), fill5 and fill0 finished, fill15 was stopped after t = 2.5 s when the
#    machine restarted, leaving a checkpoint (outputs.checkpoint_every_s = 0.5).
# 2. The same command again with the build of efea377 (coal held to the heaviest particle's kinetic-energy
#    speed, not a ball's), 18:34-19:07 UTC: it kept fill0 and fill5, resumed fill10 from its checkpoint at
#    t = 2.0 s and fill15 from t = 2.5 s, and exited 0 with every run complete. The physics of both builds is
#    the same; only the speed check differs. wall_s of a resumed run counts the work up to its checkpoint
#    plus the resumed part (fill10: 2416 s; the 0.155 s run again after the stop is not counted).
millsim study --engine dem --fidelity full --set outputs.checkpoint_every_s=0.5 --out full_dem
# Kept here: report.md, the tables, the figures with their scripts, study.log (both invocations), each run's
# summary.json, manifest.json and log.
