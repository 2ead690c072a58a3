#!/bin/sh
# The paper's own 10 mm coal, one revolution after start-up (duration 4.5 s: statistics over t = 1-4.5 s, 1.03
# revolutions), on a 0.09 m slice (1.5 x the largest ball; ~17 000 particles at 15 %): each engine's default
# against a reference finer in every knob (Bullet 1/5000 s with 50 iterations, against its automatic step with
# 20; the DEM dt_fraction 0.05 with every modulus x 4, against 0.1 and x 1), all four from one settled bed.
# Two lanes, one core each: the DEM reference (the longest) alone; Bullet default, Bullet reference, DEM default.
set -u
M=/work/campaign/bin2/millsim
S=/work/main/scenes/paper/fill15.toml
cd /work/campaign
while [ ! -f coal_compare/done.txt ]; do sleep 20; done
X="--set run.slice_length_m=0.09 --set run.duration_s=4.5"
mkdir -p conv10
$M run $S $X --set outputs.settled_bed=true --set run.duration_s=0 --set run.startup_s=0 --set run.spinup_s=0 --engine dem --quiet --out conv10/bed > conv10/bed.log 2>&1
B="--set run.bed=/work/campaign/conv10/bed/settled_bed.msf"
E=$(python3 -c "print(4*7.1e7)")
( $M run $S $X $B --engine dem --quiet --set engine.dem.threads=1 --set engine.dem.dt_fraction=0.05 --set materials.ball.youngs_modulus_Pa=$E --set materials.coal.youngs_modulus_Pa=$E --set materials.liner.youngs_modulus_Pa=$E --set outputs.checkpoint_every_s=0.5 --out conv10/dem_reference > conv10/dem_reference.log 2>&1 ) &
( $M run $S $X $B --engine bullet --quiet --set outputs.checkpoint_every_s=0.5 --out conv10/bullet_default > conv10/bullet_default.log 2>&1;
  $M run $S $X $B --engine bullet --quiet --set engine.dt_s=0.0002 --set engine.bullet.solver_iterations=50 --set outputs.checkpoint_every_s=0.5 --out conv10/bullet_reference > conv10/bullet_reference.log 2>&1;
  $M run $S $X $B --engine dem --quiet --set engine.dem.threads=1 --set outputs.checkpoint_every_s=0.5 --out conv10/dem_default > conv10/dem_default.log 2>&1 ) &
wait
echo done > conv10/done.txt
