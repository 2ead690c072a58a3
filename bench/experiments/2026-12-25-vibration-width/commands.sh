#!/bin/sh
# The runs behind docs/vibration.md, "The peak's width, with its error" (2026-12-25, the 2-core AMD EPYC shared
# with a niced long run: no timing is taken from them). The paper's fill-0 scene on the DEM, 30 s of rotation,
# statistics from 6 s (48 blocks of 0.5 s), one thread, dt_fraction 0.2. MILLSIM: a build of this commit or later.
# The S runs write the whole window's signal (signal_s = 24) for maps.py; the V runs give the summary's maps with
# their jackknife errors (theta_peak_*width_se_deg) and the fourth-moment peak; summaries.csv collects them.
set -eu
MILLSIM=${MILLSIM:-millsim}
SC=${SCENES:-scenes/paper}
X="--engine dem --set engine.dem.threads=1 --set run.duration_s=30 --set run.startup_s=6 --set outputs.shell_impacts=true
   --set outputs.vtk=false --set outputs.vibration.enabled=true --set engine.dem.dt_fraction=0.2 --quiet"
SOFT="--set materials.ball.youngs_modulus_Pa=1.775e7 --set materials.liner.youngs_modulus_Pa=1.775e7 --set outputs.vibration.sample_rate_hz=3200"
r() { n=$1; shift; [ -f "$n/summary.json" ] || $MILLSIM run "$SC/fill0.toml" $X "$@" --out "$n" > "$n.log" 2>&1; }
r S-default --set outputs.vibration.sample_rate_hz=2100 --set outputs.vibration.signal_s=24
r S-z20 --set outputs.vibration.sample_rate_hz=2100 --set outputs.vibration.signal_s=24 --set mill.shell.damping_ratio=0.20
r S-soft $SOFT --set outputs.vibration.signal_s=24
r S-soft-z20 $SOFT --set outputs.vibration.signal_s=24 --set mill.shell.damping_ratio=0.20
r V-default --set outputs.vibration.sample_rate_hz=2100 --set outputs.shell_sensor=true
r V-soft $SOFT --set outputs.shell_sensor=true
for n in S-default S-z20 S-soft S-soft-z20; do /usr/bin/python3 maps.py "$n" > "$n.maps.txt"; done
# Part II's claims on both vibration readings (the RMS peak and the fourth moment's): the calibration of
# 2026-12-24 again, with the reading vibration4_peak (cal/: report.md, the tables, figures and each run's summary).
$MILLSIM calibrate $SC/mill.toml --engine dem --fill 0,5,10,15 --robustness --set run.duration_s=7 --set run.startup_s=2 --quiet --out cal
