set -x
cd /work/main
B=build/millsim
$B bench --engine dem --cases paper-balls,paper-balls-360,scale-1k --dem-threads 1,2,auto --liggghts --out /tmp/fb/A --quiet
$B bench --engine dem --cases paper-balls --dem-threads 1,2,auto --busy --out /tmp/fb/D --quiet
$B bench --engine bullet --cases paper-balls,scale-1k,scale-16k --out /tmp/fb/C --quiet
$B bench --engine dem --cases scale-64k --dem-threads auto --out /tmp/fb/B --quiet
/tmp/millsim_base bench --engine dem --cases paper-balls,scale-1k --out /tmp/fb/OLD --quiet
/tmp/millsim_base bench --engine dem --cases paper-balls --set engine.dem.threads=1 --out /tmp/fb/OLD1 --quiet
