# 2026-12-15, 2-vCPU AMD EPYC: the adaptive thread team, contiguous per-thread ranges, the 0.1 default step
# (docs/benchmark.md "2026-12-15"). build/millsim = the new build, /tmp/millsim_base = the commit before (fa357bc).
# The outputs went to /tmp/fb and are kept here as: A -> after-dem-idle/ (with the LIGGGHTS rows),
# B -> after-dem-scale-64k/, C -> after-bullet/, D -> after-dem-busy-core/, OLD -> before-dem/,
# OLD1 -> before-dem-one-thread/. crosscheck_before/ and crosscheck_after/ are `millsim crosscheck
# scenes/paper/fill0.toml` with each build (not in this script).
set -x
cd /work/main
B=build/millsim
$B bench --engine dem --cases paper-balls,paper-balls-360,scale-1k --dem-threads 1,2,auto --liggghts --out /tmp/fb/A --quiet
$B bench --engine dem --cases paper-balls --dem-threads 1,2,auto --busy --out /tmp/fb/D --quiet
$B bench --engine bullet --cases paper-balls,scale-1k,scale-16k --out /tmp/fb/C --quiet
$B bench --engine dem --cases scale-64k --dem-threads auto --out /tmp/fb/B --quiet
/tmp/millsim_base bench --engine dem --cases paper-balls,scale-1k --out /tmp/fb/OLD --quiet
/tmp/millsim_base bench --engine dem --cases paper-balls --set engine.dem.threads=1 --out /tmp/fb/OLD1 --quiet
