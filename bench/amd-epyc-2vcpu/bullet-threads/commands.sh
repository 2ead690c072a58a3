#!/bin/sh
# Bullet on two threads (engine.bullet.solver_domains), 2026-12-24, the 2-core AMD EPYC otherwise idle.
# What each file holds: README.md.
set -eu
M=${MILLSIM:-./build/millsim}
D=bench/amd-epyc-2vcpu/bullet-threads
# The benchmark rows: Bullet as before (one domain) and two domains on two threads.
$M bench --engine bullet --cases paper-balls,paper-coal15 --bullet-threads 1,2 --out $D
# The physics, one domain against two (the DEM the same in both).
$M crosscheck scenes/paper/fill0.toml --quiet --out /tmp/xc_d1 && cp /tmp/xc_d1/crosscheck.csv $D/crosscheck-fill0-1-domain.csv
$M crosscheck scenes/paper/fill0.toml --set engine.bullet.solver_domains=2 --quiet --out /tmp/xc_d2 && cp /tmp/xc_d2/crosscheck.csv $D/crosscheck-fill0-2-domains.csv
# Single whole runs, in turn, twice (single-runs.txt: wall s, user s, state hash).
C="scenes/paper/fill15.toml --engine bullet --set run.slice_length_m=0.09 --set run.settle_s=0.2 --set run.startup_s=0.1 --set run.spinup_s=0.1 --set run.duration_s=0.3 --quiet"
for round in 1 2; do
  for v in "1 1" "1 2" "2 1" "2 2"; do
    set -- $v
    /usr/bin/time -f "%e %U" $M run $C --set engine.bullet.solver_domains=$1 --set engine.bullet.threads=$2 \
      --set engine.bullet.thread_policy='"fixed"' --out /tmp/bt_$1$2_$round
  done
done
