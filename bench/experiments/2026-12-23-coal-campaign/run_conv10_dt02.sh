#!/bin/sh
# The 10 mm coal pair's DEM default (dt_fraction 0.1) against twice its step (0.2), from the same settled bed and
# frozen binary as conv10/ (bench/experiments/2026-12-23-coal-campaign): is the decisive run's step converged at 0.2?
set -u
M=/work/campaign/bin2/millsim
S=/work/campaign/scenes_frozen/scenes/paper/fill15.toml
cd /work/campaign
X="--set run.slice_length_m=0.09 --set run.duration_s=4.5"
B="--set run.bed=/work/campaign/conv10/bed/settled_bed.msf"
$M run $S $X $B --engine dem --quiet --set engine.dem.threads=1 --set engine.dem.dt_fraction=0.2 --set outputs.checkpoint_every_s=0.5 --out conv10/dem_dt02 > conv10/dem_dt02.log 2>&1
echo done > conv10/dt02_done.txt
