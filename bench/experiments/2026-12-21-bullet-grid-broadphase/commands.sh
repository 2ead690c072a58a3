#!/bin/sh
# Bullet's broadphase, sweep-and-prune against millsim's uniform grid (2026-12-21), one binary (1cd925c's
# code; at that time the option already existed, the default was still sap). Every pair of rows is the same
# bench run twice back to back, --set engine.bullet.broadphase=sap then =grid.
# pair.sh (busy-core-sap-1, busy-core-grid-1, busy-core-sap-2, busy-core-grid-2): scale-1k, -4k, -16k and paper-balls while one core ran the last
#   run of the resolved DEM study.
# pair2.sh (balls1-3_*, coal20_*_*, s16k_3_*): the machine alone.
# coal10_sap, coal10_grid: the full-fidelity 15 % slice (47 387 bodies), the two run side by side:
millsim bench --engine bullet --cases paper-coal15 --settle 0.2 --measure 0.05 --set engine.bullet.broadphase=sap --out coal10_sap &
millsim bench --engine bullet --cases paper-coal15 --settle 0.2 --measure 0.05 --set engine.bullet.broadphase=grid --out coal10_grid
wait
# fill0_sap, fill0_grid: the paper fill-0 slice with each, side by side (summary.json kept):
millsim run scenes/paper/fill0.toml --engine bullet --set engine.bullet.broadphase=sap --out fill0_sap &
millsim run scenes/paper/fill0.toml --engine bullet --set engine.bullet.broadphase=grid --out fill0_grid
