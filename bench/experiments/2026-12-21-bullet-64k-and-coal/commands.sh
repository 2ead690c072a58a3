#!/bin/sh
# Bullet at 1k-64k particles and the 15 % coal slice (10 mm coal, 47 387 bodies) with the uniform-grid
# broadphase (the default since 2026-12-21) and with sweep-and-prune, one invocation after the other on
# the idle 2-vCPU AMD EPYC (default settle 0.5 s, spin-up, 0.2 s timed). 2026-12-21.
set -eu
MILLSIM=${MILLSIM:-millsim}
for bp in grid sap; do
  "$MILLSIM" bench --engine bullet --cases scale-1k,scale-16k,scale-64k,paper-coal15 \
    --set engine.bullet.broadphase=$bp --out "${OUT:-.}/$bp" --quiet
done
