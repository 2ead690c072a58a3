#!/bin/sh
# The liner study's wave rows and its chosen bars, each as the study runs a liner (12 s of rotation, statistics from
# t = 4 s, DEM on one thread, tracker, profile and shell impacts on), two at a time; each settles its own bed.
B=${BIN:-build/millsim}
C="--quiet --set outputs.tracker=true --set outputs.profile=true --set outputs.shell_impacts=true --set engine.kind=dem --set run.duration_s=12 --set run.startup_s=4 --set engine.dem.threads=1"
O=${OUT:-bench/amd-epyc-2vcpu/liners-wave}

$B run scenes/paper/fill0.toml $C --set mill.liner.kind=wave --set mill.liner.wave_count=36 --set mill.liner.wave_amplitude_m=0.02 --out $O/wave36_2cm > $O/wave36_2cm.log 2>&1 &
$B run scenes/paper/fill0.toml $C --set mill.liner.kind=wave --set mill.liner.wave_count=36 --set mill.liner.wave_amplitude_m=0.04 --out $O/wave36_4cm > $O/wave36_4cm.log 2>&1
wait
$B run scenes/paper/fill0.toml $C --set mill.liner.kind=wave --set mill.liner.wave_count=24 --set mill.liner.wave_amplitude_m=0.06 --out $O/wave24_6cm > $O/wave24_6cm.log 2>&1 &
$B run scenes/paper/fill0.toml $C --out $O/bars36_1.9x4cm > $O/bars36_1.9x4cm.log 2>&1
wait
