#!/bin/sh
# The tracker's three coal rules on one trajectory: the 15 % fill with 20 mm coal, DEM, one thread each,
# same seed and bed (state hashes must agree), 6 s of rotation (statistics t = 1-6 s).
set -u
M=${M:-build/millsim}
S=scenes/paper/fill15.toml
# Run from the repository's top; M and OUT may be given. Committed beside this script: the three runs' summary.json
# and manifest.json (run with 1b36972's tracker, the state hash fc0ef0e538eb1dc2 in all three).
M=$(realpath "$M"); S=$(realpath "$S")
mkdir -p "${OUT:-out/tracker-coal-rules}" && cd "${OUT:-out/tracker-coal-rules}"
X="--engine dem --set charge.coal.radius_m=0.02 --set engine.dem.threads=1 --set run.duration_s=6 --quiet"
$M run $S $X --set outputs.settled_bed=true --set run.duration_s=0 --set run.startup_s=0 --set run.spinup_s=0 --out bed > bed.log 2>&1
B="--set run.bed=$PWD/bed/settled_bed.msf"
( $M run $S $X $B --set 'outputs.tracker_contacts="coal_holds"' --out coal_holds > coal_holds.log 2>&1;
  $M run $S $X $B --set 'outputs.tracker_contacts="all"' --out all > all.log 2>&1 ) &
( $M run $S $X $B --set 'outputs.tracker_contacts="balls_walls"' --out balls_walls > balls_walls.log 2>&1 ) &
wait
echo done > done.txt
