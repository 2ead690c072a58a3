#!/bin/sh
# The decisive runs of docs/study.md ("The decisive runs and their rule"), as a campaign that spans stops: each run
# checkpoints every simulated second and is resumed by running this script again (millsim run --resume continues a
# run from DIR/checkpoint.msc). Frozen binary and scenes (a newer build may resolve the scenes to other text and
# refuse the checkpoints): BIN and SCENES below, copied from the commit named in README.md beside this script.
# D0 first (balls only, minutes), then the cheap points of the coal-size curve (D15-20 with 5 600 coal spheres,
# D15-15 with 13 000: each coal sphere's step grows with its radius, so they cost a tenth and a third of D15), then
# D15 (47 000 particles, hours); P15 and L15 follow once they are defined (P15 needs a premixed charge builder).
set -u
C=${CAMPAIGN:-/work/campaign/decisive}
BIN=${BIN:-$C/bin/millsim}
SC=${SCENES:-$C/scenes/paper}
cd "$C"
X="--engine dem --set engine.dem.dt_fraction=0.2 --set run.duration_s=110 --set run.startup_s=50 --set outputs.shell_impacts=true
   --set outputs.frames_every_s=10 --set outputs.vtk=false --set outputs.checkpoint_every_s=1 --quiet"
run() {  # name scene [extra --set ...]
  name=$1; scene=$2; shift 2
  if [ -f "$name/summary.json" ] && ! grep -q '"partial": true' "$name/summary.json"; then return 0; fi
  if [ -f "$name/checkpoint.msc" ]; then $BIN run --resume "$name" --quiet > "$name.log" 2>&1
  else $BIN run "$SC/$scene" $X "$@" --out "$name" > "$name.log" 2>&1; fi
}
run D0 fill0.toml
run D15-20 fill15.toml --set charge.coal.radius_m=0.02
run D15-15 fill15.toml --set charge.coal.radius_m=0.015
run D15 fill15.toml
for r in D0 D15-20 D15-15 D15; do
  if [ ! -f "$r/summary.json" ] || grep -q '"partial": true' "$r/summary.json"; then exit 1; fi
done
echo done > done.txt
