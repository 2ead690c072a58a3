# 2026-12-22 (later), 2-vCPU AMD EPYC, machine alone (busy-core/: a spinning process on one core, started by --busy).
# This session's builds: 2027d91 (base, the session's start) -> c89dbfb (vector kernel) -> bc09ce6 (threads split
# by work) -> 2642727 (frame totals) -> 3dfb0f3 (drum torque and wall contacts on all threads) -> 8f8ab7a (kernel
# batch stride and spring prefetch; the build measured here).
set -x
B=build/millsim
$B bench --engine dem --cases paper-balls,scale-1k --dem-threads 1,2 --mixed --out bench/experiments/2026-12-22-vector-kernel/dem-1-2-threads --quiet
$B bench --engine dem --cases paper-balls --dem-threads 1,auto,1,auto,1,auto --busy --mixed --out bench/experiments/2026-12-22-vector-kernel/busy-core --quiet
$B bench --engine dem --cases paper-balls,scale-1k --liggghts --mixed --out bench/experiments/2026-12-22-vector-kernel/liggghts --quiet
$B crosscheck scenes/paper/fill0.toml --out bench/experiments/2026-12-22-vector-kernel/crosscheck --quiet   # only crosscheck.csv kept
# scale-64k, two threads, this build then the base build (scale-64k-pair/new.*, old.*):
#   for b in final base; do /tmp/millsim_$b bench --engine dem --cases scale-64k --dem-threads 2 --mixed --out /tmp/s64_$b --quiet; done
# Paired whole runs, each commit against the one before (and the last against the base), eight pairs:
#   CMD="run scenes/paper/fill0.toml --set engine.kind=dem --set engine.dem.threads=2 --set engine.dem.thread_policy=\"fixed\" \
#        --set run.settle_s=0.3 --set run.duration_s=0.4 --set run.startup_s=0.1 --set run.spinup_s=0.1 \
#        --set outputs.tracker=false --set outputs.profile=false --out"
#   farm-bench -n 8 --timeout 300 --vs "/tmp/millsim_base $CMD /tmp/fb_b" -- /tmp/millsim_final $CMD /tmp/fb_a
#   (and engine.dem.threads=1)
# 360 staves against 72, two threads (staves/):
$B bench --engine dem --cases paper-balls,paper-balls-360 --dem-threads 2 --mixed --out bench/experiments/2026-12-22-vector-kernel/staves --quiet
