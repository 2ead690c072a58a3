#!/bin/sh
# Paired rows: sweep-and-prune, then the grid, same binary, back to back, twice.
B=${B:-millsim}
for k in 1 2; do
  for bp in sap grid; do
    $B bench --engine bullet --cases scale-1k,scale-4k,scale-16k,paper-balls --set engine.bullet.broadphase=$bp --out ./busy-core-${bp}-$k --quiet >/dev/null 2>&1
    grep -E "^\| (scale|paper)" ./busy-core-${bp}-$k/bench.md | sed "s/^/$bp $k /"
  done
done
