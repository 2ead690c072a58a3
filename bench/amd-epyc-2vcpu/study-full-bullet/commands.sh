#!/bin/sh
# The paper study at full fidelity with the Bullet engine, 2026-12-23/24: the scenes as written (coal r = 0.01 m:
# 14 804 / 29 607 / 44 411 coal spheres at 5 / 10 / 15 %), 1.5 s settling, 5 s of rotation, statistics from
# t = 1 s; Bullet's automatic step 1/2674 s (coal_step_fraction 0.25 of the 10 mm coal's radius at the impact
# speed) with coal in the mill, 1/668 s without; one core per run. The beds are the DEM study's
# (study-full-dem: its beds/ folder copied into full_bullet/ before the first invocation), so both engines start
# each fill level from the same settled charge.
#
# How it ran, as the logs say (study.log holds all five invocations):
# 1. 20:44 UTC (2026-12-23), one run at a time, with the frozen build of a05cf5b + the health change of efea377 (the
#    physics of main at that time): fill15 first (the largest), checkpointed every 0.5 s. The machine was shared
#    all evening (helper builds, the convergence ladders), the run was stopped twice (a SIGTERM at 23:10 with
#    t = 4.35 s reached, the session's end at 00:31 after fill15 had finished and fill10 had begun without a
#    checkpoint) and resumed each time by the same command.
# 2. 2026-12-24 00:47 UTC the same command with --jobs 2: fill15 kept; fill5 (1094 s), fill0 (22 s) and fill10
#    (2285 s, from its start) ran, one core each, beside a Bullet build of this project on the same machine.
#    Exit status 0, every run complete. A last invocation kept all four (exit 0).
# wall_s of fill15 (9414 s) counts all its segments on the shared machine; fill10's lost first start is not
# counted. The report here was rewritten from the stored runs with the build of main that fixed report.md's
# wall-time line for kept runs (`--report-only`); its numbers are the invocation's own (tables identical).
M=/work/campaign/bin2/millsim
$M study --engine bullet --fidelity full --jobs 1 --set outputs.checkpoint_every_s=0.5 --out full_bullet   # 1.
$M study --engine bullet --fidelity full --jobs 2 --set outputs.checkpoint_every_s=0.5 --out full_bullet   # 2.
millsim study --engine bullet --fidelity full --jobs 2 --set outputs.checkpoint_every_s=0.5 --report-only --out full_bullet
# Kept here: report.md, the tables, the figures with their scripts, study.log, each run's summary.json,
# manifest.json and log.
