#!/bin/sh
# Session 2026-12-23 evening: resume the DEM full study (fill10 from its t = 2.0 s checkpoint, fill15 from
# t = 2.5 s), then the three-code coal comparison, then the Bullet full study (checkpointed every 0.5 s).
set -u
cd /work/campaign
M=/work/campaign/bin2/millsim
( time $M study --engine dem --fidelity full --set outputs.checkpoint_every_s=0.5 --out full_dem ) > full_dem_2.log 2>&1
echo "dem rc $?" >> full_dem_2.log
./run_coal_compare.sh
mkdir -p full_bullet && cp -rn full_dem/beds full_bullet/ 2>/dev/null
( time $M study --engine bullet --fidelity full --set outputs.checkpoint_every_s=0.5 --out full_bullet ) > full_bullet.log 2>&1
echo "bullet rc $?" >> full_bullet.log
