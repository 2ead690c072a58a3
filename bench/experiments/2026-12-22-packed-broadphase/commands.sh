# 2026-12-22 (evening), 2-vCPU AMD EPYC, machine alone (busy-core/: a spinning process on one core, started by --busy).
# Builds: 9b61425 (base, the session's start) -> 5cadb44 (Bullet: GridBroadphase packed pair tests, drum bodies
# by cell) -> 2f5a08d (DEM: pair results in the partners' incidence order; the build measured below).
set -x
B=build/millsim
$B bench --engine dem --cases paper-balls,scale-1k --dem-threads 1,2 --mixed --out bench/experiments/2026-12-22-packed-broadphase/dem-1-2-threads --quiet
$B bench --engine dem,bullet --cases paper-balls,scale-1k --liggghts --mixed --out bench/experiments/2026-12-22-packed-broadphase/liggghts --quiet
$B bench --engine dem --cases paper-balls --dem-threads 1,auto,1,auto,1,auto --busy --mixed --out bench/experiments/2026-12-22-packed-broadphase/busy-core --quiet
$B crosscheck scenes/paper/fill0.toml --out bench/experiments/2026-12-22-packed-broadphase/crosscheck --quiet   # only crosscheck.csv kept
# Bullet, each build's scaling rows one after the other (bullet_scaling_new: 5cadb44, bullet_scaling_base: 9b61425):
#   /tmp/millsim_new bench --engine bullet --cases scale-1k,scale-16k,scale-64k --out bench/experiments/2026-12-22-packed-broadphase/bullet_scaling_new --quiet
#   /tmp/millsim_base bench --engine bullet --cases scale-1k,scale-16k,scale-64k --out bench/experiments/2026-12-22-packed-broadphase/bullet_scaling_base --quiet
# DEM 1k and 64k, two threads, one invocation (dem_1k_64k_1k: 2f5a08d); then the base build and this one, pair:
#   build/millsim bench --engine dem --cases scale-1k,scale-64k,scale-1k --dem-threads 2 --mixed --out bench/experiments/2026-12-22-packed-broadphase/dem_1k_64k_1k --quiet
#   /tmp/millsim_base bench --engine dem --cases scale-64k,scale-1k --dem-threads 2 --mixed --out bench/experiments/2026-12-22-packed-broadphase/dem_64k_base --quiet
#   build/millsim bench --engine dem --cases scale-64k,scale-1k --dem-threads 2 --mixed --out bench/experiments/2026-12-22-packed-broadphase/dem_64k_new --quiet
# Paired whole runs of the paper slice (farm-bench, median wall ratio new/old), DEM at 1 and 2 threads and Bullet:
#   CMD="run scenes/paper/fill0.toml --set engine.kind=dem --set engine.dem.threads=2 --set engine.dem.thread_policy=\"fixed\" \
#        --set run.settle_s=0.3 --set run.duration_s=0.4 --set run.startup_s=0.1 --set run.spinup_s=0.1 \
#        --set outputs.tracker=false --set outputs.profile=false --out"   (engine.kind=bullet for Bullet)
#   farm-bench -n 8 --timeout 300 --vs "/tmp/millsim_base $CMD /tmp/fb_b" -- /tmp/millsim_new $CMD /tmp/fb_a
