#!/bin/sh
# The DEM's stiffness from the materials (2026-12-23), against the build before (410ce46, the contact-time rule),
# 2 threads, the machine shared with one single-threaded Bullet experiment. docs/dem.md, "Contact stiffness".
# base = 410ce46's millsim, new = 516d4a6's (the modulus rule, defaults).
for v in base new; do
  millsim_$v run scenes/paper/fill0.toml --engine dem --quiet --out fill0_dem_$v
  millsim_$v run scenes/paper/fill10.toml --engine dem --quiet --set charge.coal.radius_m=0.02 --out fill10c20_dem_$v
done
# The paper's 10 mm coal (new only). It stopped at t = 2.17 s on the speed check, before the check allowed for a
# light sphere struck by a heavy ball (3be92bf): kept for its overlap table over t = 1-2.17 s, marked partial.
millsim_new run scenes/paper/fill10.toml --engine dem --quiet --out fill10c10_dem_new
# compare.txt: the table of the summaries (power, detachment, theta_B with their standard errors, overlaps).
