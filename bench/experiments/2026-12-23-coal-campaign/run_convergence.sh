#!/bin/sh
# Both engines' convergence ladders on the 15 % fill with 20 mm coal (the study's coal), run side by side
# (Bullet on one core, the DEM on one thread), each from one bed it settles for its sweep.
set -u
M=/work/campaign/bin2/millsim
S=/work/main/scenes/paper/fill15.toml
cd /work/campaign
( time $M convergence $S --engine bullet --set charge.coal.radius_m=0.02 --set outputs.checkpoint_every_s=0.5 --out conv_bullet_c20 ) > conv_bullet_c20.log 2>&1 &
( time $M convergence $S --engine dem --set charge.coal.radius_m=0.02 --set engine.dem.threads=1 --set outputs.checkpoint_every_s=0.5 --out conv_dem_c20 ) > conv_dem_c20.log 2>&1 &
wait
echo done > conv_done.txt
