#!/bin/sh
# The runs behind docs/vibration.md, "Measured", in the order they ran (2026-12-24, the 2-core AMD EPYC shared
# with other runs: no timing is taken from them). MILLSIM: a build of branch vibration; the fill-0 runs used
# 6834960, the calibration 6834960 with the calibration reading and robustness errors of 9ac56c4 (the same
# tables). Each fill-0 run: the paper's fill-0 scene on the DEM, 30 s (96 s for the long pair) of rotation,
# statistics from 6 s, one thread; a sample every 3 steps at dt_fraction 0.2 and every 6 at 0.1 (2108 Hz both).
set -eu
MILLSIM=${MILLSIM:-millsim}
SC=${SCENES:-scenes/paper}
X="--engine dem --set engine.dem.threads=1 --set run.duration_s=30 --set run.startup_s=6 --set outputs.shell_impacts=true
   --set outputs.vtk=false --set outputs.vibration.enabled=true --set outputs.vibration.sample_rate_hz=2100 --quiet"
r() { n=$1; shift; [ -f "$n/summary.json" ] || $MILLSIM run "$SC/fill0.toml" $X "$@" --out "$n" > "$n.log" 2>&1; }
r F0-dt2 --set engine.dem.dt_fraction=0.2
r F0-dt1 --set engine.dem.dt_fraction=0.1
r F0-z05 --set engine.dem.dt_fraction=0.2 --set mill.shell.damping_ratio=0.05
r F0-z10 --set engine.dem.dt_fraction=0.2 --set mill.shell.damping_ratio=0.10
r F0-z20 --set engine.dem.dt_fraction=0.2 --set mill.shell.damping_ratio=0.20
r F0-h20 --set engine.dem.dt_fraction=0.2 --set mill.shell.thickness_m=0.020
r F0-h50 --set engine.dem.dt_fraction=0.2 --set mill.shell.thickness_m=0.050
r F0-b200-500 --set engine.dem.dt_fraction=0.2 --set outputs.vibration.band_low_hz=200 --set outputs.vibration.band_high_hz=500
r F0-b50-200 --set engine.dem.dt_fraction=0.2 --set outputs.vibration.band_low_hz=50 --set outputs.vibration.band_high_hz=200
r F0-uni --set engine.dem.dt_fraction=0.2 --set 'outputs.vibration.load="uniform"'
# The force sensor on the same charges (no shell model).
r S0-dt2 --set engine.dem.dt_fraction=0.2 --set outputs.vibration.enabled=false --set outputs.shell_sensor=true
r S0-dt1 --set engine.dem.dt_fraction=0.1 --set outputs.vibration.enabled=false --set outputs.shell_sensor=true
# The contact stiffness: the DEM modulus x 4 and / 4 (balls and liner; a sample every step at / 4, the step being
# longer than the 2100 Hz interval); and the calibration's 5 s window from 2 s on two seeds.
r F0-E4 --set engine.dem.dt_fraction=0.2 --set materials.ball.youngs_modulus_Pa=2.84e8 --set materials.liner.youngs_modulus_Pa=2.84e8
r F0-Eq --set engine.dem.dt_fraction=0.2 --set materials.ball.youngs_modulus_Pa=1.775e7 --set materials.liner.youngs_modulus_Pa=1.775e7 \
  --set outputs.vibration.sample_rate_hz=3200
r F0-HM --set engine.dem.dt_fraction=0.2 --set 'engine.dem.contact_law="hertz_mindlin"' --set materials.ball.youngs_modulus_Pa=2.0e11 \
  --set materials.liner.youngs_modulus_Pa=2.0e11 --set run.duration_s=12 --set run.startup_s=4 --set outputs.vibration.sample_rate_hz=0
r F0-s2 --set run.duration_s=7 --set run.startup_s=2 --set outputs.vibration.sample_rate_hz=0
r F0-s2b --set run.duration_s=7 --set run.startup_s=2 --set outputs.vibration.sample_rate_hz=0 --set run.seed=2
# The long pair: 90 s windows at both steps, shell model and force sensor together.
r F0L-dt2 --set engine.dem.dt_fraction=0.2 --set run.duration_s=96 --set outputs.shell_sensor=true
r F0L-dt1 --set engine.dem.dt_fraction=0.1 --set run.duration_s=96 --set outputs.shell_sensor=true
/usr/bin/python3 fill0_table.py > fill0.csv
# Part II's claims: fill 0-15 % (20 mm coal, calibrate's default), 30 t and 45 t of balls, wet coal; 7 s runs,
# statistics from 2 s; every DEM run simulates the shell.
$MILLSIM calibrate "$SC/mill.toml" --engine dem --fill 0,5,10,15 --robustness --jobs 1 \
  --set run.duration_s=7 --set run.startup_s=2 --out cal > cal.log 2>&1
