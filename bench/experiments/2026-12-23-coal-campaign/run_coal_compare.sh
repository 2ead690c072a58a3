#!/bin/sh
# Bullet vs DEM vs LIGGGHTS on a coal scene: the paper's 15 % fill with 20 mm coal (2 976 balls, 5 551 coal),
# every engine settling its own charge (the same built charge), 1.5 s settling + 5 s rotation.
# LIGGGHTS runs millsim's Hertz-Mindlin exactly (E = 1e9 Pa for every material, so that mill impacts overlap
# a few % of a radius), millsim's DEM runs the same law, and its default linear law beside; Bullet its default.
set -u
M=/work/campaign/bin2/millsim
S=/work/main/scenes/paper/fill15.toml
C="--set charge.coal.radius_m=0.02"
H="--set engine.dem.contact_law=hertz_mindlin --set materials.ball.youngs_modulus_Pa=1e9 --set materials.coal.youngs_modulus_Pa=1e9 --set materials.liner.youngs_modulus_Pa=1e9"
cd /work/campaign/coal_compare || exit 1
$M export liggghts $S $C $H --dump-every 0.002 --out liggghts_case > export.log 2>&1
( time NP=2 sh liggghts_case/run.sh ) > liggghts_run.log 2>&1
$M analyse liggghts liggghts_case --out liggghts > analyse.log 2>&1
$M run $S $C $H --engine dem --quiet --set outputs.frames_every_s=0 --out dem_hertz > dem_hertz.log 2>&1
$M run $S $C --engine dem --quiet --out dem_linear > dem_linear.log 2>&1
$M run $S $C --engine bullet --quiet --out bullet > bullet.log 2>&1
echo done > done.txt
