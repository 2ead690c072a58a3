# 2026-12-24, 2-vCPU AMD EPYC, the machine alone for every timed row; build 5be3261 (the study-coal15 case added
# to d0e8cdd; same physics). Every charge in a random index order (--mixed). Each invocation runs its cases'
# engines and LIGGGHTS 3.8 one after another, so the "x LIGGGHTS" ratios are of one invocation.
set -x
B=build/millsim
# The paper ball slice and the study's 20 mm coal: both engines, the DEM on 1 and 2 threads, Bullet on one
# thread and on two solver domains (this folder).
$B bench --engine dem,bullet --cases paper-balls,study-coal15 --dem-threads 1,2 --bullet-threads 1,2 --liggghts --mixed --out bench/amd-epyc-2vcpu/side-by-side
# The paper's 10 mm coal at 15 % (modulus stiffness) and 64 000 balls: the DEM on 2 threads, Bullet on one.
$B bench --engine dem,bullet --cases paper-coal15,scale-64k --dem-threads 2 --bullet-threads 1 --liggghts --mixed --out bench/amd-epyc-2vcpu/side-by-side/coal10-64k
# One core kept busy: the DEM on one thread and with its adaptive team, Bullet on one thread and on two domains.
$B bench --engine dem,bullet --cases paper-balls --dem-threads 1,auto --bullet-threads 1,2 --busy --mixed --out bench/amd-epyc-2vcpu/side-by-side/busy-core
# 1 000 balls, for Bullet's cost per body-step against the 64k row above.
$B bench --engine bullet,dem --cases scale-1k --dem-threads 2 --mixed --out bench/amd-epyc-2vcpu/side-by-side/scale-1k
# (The first invocation also listed paper-coal15 and scale-64k; it stopped at paper-coal15 when a scene file it
# reads was edited under it, and those two cases were run again as the second invocation.)
