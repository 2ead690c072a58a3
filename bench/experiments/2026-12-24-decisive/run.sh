#!/bin/sh
# The decisive runs of docs/study.md ("The decisive runs and their rule"), as a campaign that spans stops: each run
# checkpoints every simulated second and is resumed by running this script again (millsim run --resume continues a
# run from DIR/checkpoint.msc). Frozen binary and scenes (a newer build may resolve the scenes to other text and
# refuse the checkpoints): BIN and SCENES below, copied from the commit named in README.md beside this script.
# D0 first (balls only, minutes), then the cheap points of the coal-size curve (D15-20 with 5 600 coal spheres,
# D15-15 with 13 000: each coal sphere's step grows with its radius, so they cost a tenth and a third of D15), then
# D15 (47 000 particles, hours); then L0 and L15 (36 bars 4 cm tall, twice the coal's diameter, at 0 % and 15 %),
# and P15 beside L15, the premixed start: charge.coal.placement came after the first binary, so P15 runs on a second frozen
# binary and scene copy (BINP, SCENESP: the commit in bin_p/COMMIT).
set -u
C=${CAMPAIGN:-/work/campaign/decisive}
BIN=${BIN:-$C/bin/millsim}
SC=${SCENES:-$C/scenes/paper}
BINP=${BINP:-$C/bin_p/millsim}
SCP=${SCENESP:-$C/scenes_p/paper}
cd "$C"
X="--engine dem --set engine.dem.dt_fraction=0.2 --set run.duration_s=110 --set run.startup_s=50 --set outputs.shell_impacts=true
   --set outputs.frames_every_s=10 --set outputs.vtk=false --set outputs.checkpoint_every_s=1 --quiet"
run() {  # name scene [extra --set ...]  (BIN and SC as set)
  name=$1; scene=$2; shift 2
  if [ -f "$name/summary.json" ] && ! grep -q '"partial": true' "$name/summary.json"; then return 0; fi
  if [ -f "$name/checkpoint.msc" ]; then $BIN run --resume "$name" --quiet > "$name.log" 2>&1
  else $BIN run "$SC/$scene" $X "$@" --out "$name" > "$name.log" 2>&1; fi
}
# Stopping the campaign: kill this script first (pkill -f "sh ./run.sh" also takes the two background lanes of L15
# and P15, which show the same command line), then millsim (SIGTERM: it writes its checkpoint), or the next run
# starts.
run D0 fill0.toml
run D15-20 fill15.toml --set charge.coal.radius_m=0.02
run D15-15 fill15.toml --set charge.coal.radius_m=0.015
run D15 fill15.toml
run L0 fill0.toml --set mill.liner.lifter_height_m=0.04
# L15 and P15 side by side, one core each (since 2026-12-25): the DEM's adaptive team falls back to one thread when
# the other core is taken, and two threads gain only 1.66x one on the 20 mm coal slice (study-coal15 in
# bench/amd-epyc-2vcpu/side-by-side/; the 10 mm coal was not timed on one thread), so two one-thread runs side by
# side should finish both about 20 % sooner than one after the other on two threads. Each run writes only its own
# folder and log.
run L15 fill15.toml --set mill.liner.lifter_height_m=0.04 &
(BIN=$BINP SC=$SCP run P15 fill15.toml --set 'charge.coal.placement="premixed"') &
wait
for r in D0 D15-20 D15-15 D15 L0 L15 P15; do
  if [ ! -f "$r/summary.json" ] || grep -q '"partial": true' "$r/summary.json"; then exit 1; fi
done
echo done > done.txt
