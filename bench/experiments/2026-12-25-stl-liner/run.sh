#!/bin/sh
# The STL liner's proof (docs/liners.md, "Liners from CAD"): the paper's 0 % mill with its parametric liner (36 bars
# of 1.9 x 4 cm on 72 staves, scenes/paper/fill0.toml) and with the same liner read from its STL
# (scenes/paper/fill0_stl.toml, liner_bars36.stl), in both engines, four seeds each: 14 s of rotation, statistics
# from t = 4 s. Two runs at a time. Then compare.py writes results.md. Usage: run.sh [OUT] (default out/stl-liner).
set -eu
HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(cd "$HERE/../../.." && pwd)
BIN=${BIN:-$ROOT/build/millsim}
OUT=${1:-out/stl-liner}
mkdir -p "$OUT"
jobs=""
for engine in dem bullet; do
  for liner in bars stl; do
    scene=$ROOT/scenes/paper/fill0.toml
    [ "$liner" = stl ] && scene=$ROOT/scenes/paper/fill0_stl.toml
    for seed in 1 2 3 4; do
      d=$OUT/$engine-$liner-$seed
      if [ -f "$d/summary.json" ] && ! grep -q '"partial": true' "$d/summary.json"; then continue; fi
      rm -rf "$d"
      echo "$BIN run $scene --engine $engine --set run.seed=$seed --set run.duration_s=14 --set run.startup_s=4 --out $d --quiet" >> "$OUT/commands.txt"
      "$BIN" run "$scene" --engine $engine --set run.seed=$seed --set run.duration_s=14 --set run.startup_s=4 --out "$d" --quiet > "$d.log" 2>&1 &
      jobs="$jobs $!"
      if [ "$(echo $jobs | wc -w)" -ge 2 ]; then wait $jobs; jobs=""; fi
    done
  done
done
wait
/usr/bin/python3 "$HERE/compare.py" "$OUT" > "$HERE/results.md"
cat "$HERE/results.md"
