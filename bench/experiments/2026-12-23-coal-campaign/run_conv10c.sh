#!/bin/sh
# Lane 2 of run_conv10b.sh, reordered on 2026-12-23 19:51: after the Bullet default (already running), the DEM
# default (a quarter of the DEM reference's cost) before the Bullet reference, so that the DEM's pair is
# complete first; the Bullet reference checkpoints every 0.5 s and resumes with `millsim run --resume`.
set -u
M=/work/campaign/bin2/millsim
S=/work/main/scenes/paper/fill15.toml
cd /work/campaign
X="--set run.slice_length_m=0.09 --set run.duration_s=4.5"
B="--set run.bed=/work/campaign/conv10/bed/settled_bed.msf"
while kill -0 24663 2>/dev/null; do sleep 10; done
$M run $S $X $B --engine dem --quiet --set engine.dem.threads=1 --set outputs.checkpoint_every_s=0.5 --out conv10/dem_default > conv10/dem_default.log 2>&1
$M run $S $X $B --engine bullet --quiet --set engine.dt_s=0.0002 --set engine.bullet.solver_iterations=50 --set outputs.checkpoint_every_s=0.5 --out conv10/bullet_reference > conv10/bullet_reference.log 2>&1
echo done > conv10/lane2_done.txt
