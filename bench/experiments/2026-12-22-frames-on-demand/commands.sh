# 2026-12-22 (night), 2-vCPU AMD EPYC, machine alone. Builds: 2b08ade (base, /tmp/millsim_base);
# b0b8a4b (the charge-motion sums in the frame's totals, e36f530; the frame's wall contacts from the owner
# pass, b0b8a4b); 2cbbc74 (frames on demand; engines-liggghts/ and crosscheck/ were run with it).
set -x
B=build/millsim
# One invocation: both engines and LIGGGHTS 3.8 on 1 and 2 ranks, the DEM on 1 and 2 threads (engines-liggghts/).
$B bench --engine dem,bullet --cases paper-balls,scale-1k --dem-threads 1,2 --liggghts --mixed --out bench/experiments/2026-12-22-frames-on-demand/engines-liggghts --quiet
$B crosscheck scenes/paper/fill0.toml --out bench/experiments/2026-12-22-frames-on-demand/crosscheck --quiet   # only crosscheck.csv kept
# The base build and this one alternating, two rounds each, DEM 1 and 2 threads (stretch, not kept: the
# figures are in docs/benchmark.md "2026-12-22 (night)"):
#   for k in 1 2; do for b in base new; do /tmp/millsim_$b bench --engine dem --cases paper-balls --dem-threads 1,2 --mixed --out /tmp/bd_$b$k --quiet; done; done
# Bullet the same way:
#   for k in 1 2; do for b in base new; do /tmp/millsim_$b bench --engine bullet --cases paper-balls --mixed --out /tmp/bb_$b$k --quiet; done; done
# Paired whole runs (farm-bench, 8 pairs), DEM two threads:
#   CMD="run scenes/paper/fill0.toml --set engine.kind=dem --set engine.dem.threads=2 --set engine.dem.thread_policy=\"fixed\" \
#        --set run.settle_s=0.3 --set run.duration_s=0.4 --set run.startup_s=0.1 --set run.spinup_s=0.1 \
#        --set outputs.tracker=false --set outputs.profile=false --out"
#   farm-bench -n 8 --timeout 300 --vs "/tmp/millsim_base $CMD /tmp/fb_b" -- /tmp/millsim_new $CMD /tmp/fb_a
# The Bullet solver's sweeps (docs/bullet.md "The solver's sweeps, measured"): a throw-away subclass of
# btSequentialImpulseConstraintSolver timing solveGroupCacheFriendlyIterations (not in the tree), in
#   millsim run scenes/paper/fill0.toml --set engine.kind=bullet --set run.settle_s=0.3 --set run.duration_s=0.4 \
#     --set run.startup_s=0.1 --set run.spinup_s=0.1 --set outputs.tracker=false --set outputs.profile=false \
#     --set run.on_health="warn" --set run.slice_length_m=0.09 (and 5.376) --out DIR
# Frames on demand (2cbbc74 against the base), alternating, two rounds:
#   for k in 1 2; do for b in base new3; do /tmp/millsim_$b bench --engine dem --cases paper-balls --dem-threads 1,2 --mixed --out /tmp/be_$b$k --quiet; done; done
# and the study's configuration (tracker and profile on), farm-bench 6 pairs: the CMD above without the two outputs.* sets.
# The measure that led to it: the same build with the frame's copy switched off by a throw-away environment
# switch (not in the tree), alternating with it on, bench as above.
