#!/bin/sh
# The settled state of the resolved DEM study: each fill level's run of `millsim study --engine dem
# --fidelity resolved` (72 s of statistics, ending at t = 73 s) is continued from its last frame
# (frames/frame_000073.msf, t = 73 s) to t = END s with run.bed, the same keys the study gave it, and
# the same binary (the 0 % scene has no coal, so no coal radius). settled.py then measures theta_B from t = 50 s over both segments.
#   sh run.sh SRC OUT [END]    SRC = the resolved study's directory, OUT = where the continued runs go
# 2026-12-21: SRC = /tmp/study_resolved_72 (bench/amd-epyc-2vcpu/study-resolved-dem), END = 118, 2 runs at a time.
set -eu
SRC=$1; OUT=$2; END=${3:-118}; MILLSIM=${MILLSIM:-millsim}
mkdir -p "$OUT"
for f in 15 10 5 0; do echo $f; done | xargs -P 2 -I{} sh -c '
  f={}; "$0" run scenes/paper/fill$f.toml --quiet --out "$2/fill$f" \
    --set outputs.tracker=true --set outputs.profile=true --set outputs.shell_impacts=true \
    --set outputs.collision_spectrum=true --set outputs.frames_every_s=1.0 --set outputs.vtk=false \
    --set engine.kind=dem --set engine.dem.threads=1 $([ $f = 0 ] || echo --set charge.coal.radius_m=0.020000) \
    --set run.duration_s=$3 --set run.bed="$1/runs/fill$f/frames/frame_000073.msf" > "$2/fill$f.log" 2>&1
  echo "fill $f: exit $?"' "$MILLSIM" "$SRC" "$OUT" "$END"
