#!/bin/sh
# Idle paired rows: sweep-and-prune, then the grid, back to back.
B=${B:-millsim}
run() { # tag cases extra...
  tag=$1; cases=$2; shift 2
  for bp in sap grid; do
    $B bench --engine bullet --cases $cases --set engine.bullet.broadphase=$bp "$@" --out ./${tag}_$bp --quiet >/dev/null 2>&1
    grep -E "^\| (scale|paper)" ./${tag}_$bp/bench.md | sed "s/^/$tag $bp /"
  done
}
for k in 1 2 3; do run balls$k paper-balls; done
for k in 1 2; do run coal20_$k paper-coal15 --set charge.coal.radius_m=0.02; done
run s16k_3 scale-16k
