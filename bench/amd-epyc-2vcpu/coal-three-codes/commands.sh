#!/bin/sh
# Bullet against the DEM against LIGGGHTS 3.8 on a coal scene, 2026-12-23: the paper's 15 % fill with the
# study's 20 mm coal (2 976 balls, 5 551 coal spheres, a 0.25 m slice), 1.5 s settling, 5 s of rotation,
# statistics over t = 1-5 s. Every code settles its own charge from the same built charge (seed 1).
# LIGGGHTS runs millsim's Hertz-Mindlin exactly (in.mill states the mapping): E = 1e9 Pa for every material,
# so that mill impacts overlap a few % of a radius; millsim's DEM runs the same law and its default linear law
# beside it; Bullet its defaults. Built from efea377 (a05cf5b + the health change). The machine was shared
# throughout (the runs overlapped each other and a DEM study), so the wall times are not a benchmark.
set -u
M=millsim
S=scenes/paper/fill15.toml
C="--set charge.coal.radius_m=0.02"
H="--set engine.dem.contact_law=hertz_mindlin --set materials.ball.youngs_modulus_Pa=1e9 --set materials.coal.youngs_modulus_Pa=1e9 --set materials.liner.youngs_modulus_Pa=1e9"
$M export liggghts $S $C $H --dump-every 0.002 --out liggghts_case > export.log 2>&1
NP=2 sh liggghts_case/run.sh > liggghts_run.log 2>&1        # 1867 s on 2 ranks, sharing the machine
$M analyse liggghts liggghts_case --out liggghts > analyse.log 2>&1
$M run $S $C $H --engine dem --quiet --set outputs.frames_every_s=0 --out dem_hertz > dem_hertz.log 2>&1
$M run $S $C --engine dem --quiet --out dem_linear > dem_linear.log 2>&1
$M run $S $C --engine bullet --quiet --out bullet > bullet.log 2>&1
python3 compare.py > compare.md
# Kept here: each run's summary.json and manifest.json, the logs, the LIGGGHTS input (in.mill, run.sh,
# millsim_case.json, log.liggghts; not its dumps or particles.data), compare.py and its output compare.md.
