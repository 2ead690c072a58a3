# 2026-12-22, 2-vCPU AMD EPYC, machine alone (busy/: a spinning process on one core, started by --busy).
# liggghts/: the head before the phase clock (59f1b5f; same engines bit for bit), the rest: this commit.
set -x
B=build/millsim
$B bench --engine bullet,dem --cases paper-balls,scale-1k --liggghts --mixed --out bench/issue16e/liggghts --quiet
$B bench --engine dem --cases paper-balls,scale-1k,scale-64k --dem-threads 1,2 --mixed --out bench/issue16e/phases --quiet
$B bench --engine dem --cases paper-balls --dem-threads 1,auto,1,auto,1,auto --busy --mixed --out bench/issue16e/busy --quiet
