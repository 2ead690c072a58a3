#!/bin/sh
# The tables of bench/experiments/2026-12-21-cell-order (2026-12-21, AMD EPYC, 2 vCPUs, nothing else running except the --busy rows).
# OLD (the before-* tables) = the commit before this work (6861c3c), NEW (the after-* tables) = a0bec78,
# both Release builds. Each OLD row is
# run right before the same NEW row (the machine's speed drifts by up to ~30 % over minutes: compare the
# rows of one pair). OLD has no --mixed: its mixed rows ran a build of 6861c3c with a temporary patch that
# shuffles the charge's particles after build_charge (MILLSIM_SHUFFLE=1; not part of millsim), the same
# as --mixed on these ball-only cases.
set -x
OLD=/tmp/millsim_base NEW=/tmp/millsim_new SHUF=/tmp/millsim_shuf D=bench/experiments/2026-12-21-cell-order
for c in paper-balls scale-1k scale-16k; do
  $OLD bench --engine dem --cases $c --dem-threads 1,2 --out $D/before-$c --quiet
  $NEW bench --engine dem --cases $c --dem-threads 1,2,auto --out $D/after-$c --quiet
  MILLSIM_SHUFFLE=1 $SHUF bench --engine dem --cases $c --dem-threads 1,2 --out $D/before-mixed-$c --quiet
  $NEW bench --engine dem --cases $c --dem-threads 1,2,auto --mixed --out $D/after-mixed-$c --quiet
done
$NEW bench --engine dem --cases paper-balls --dem-threads 1,2,auto --mixed --busy --out $D/after-busy-core --quiet
$NEW bench --engine dem --cases paper-balls,scale-1k --dem-threads auto --mixed --liggghts --out $D/after-liggghts --quiet
$NEW bench --engine dem --cases scale-64k --dem-threads auto --mixed --out $D/after-mixed-scale-64k --quiet
# Physics before and after (each from its own shared bed, settled by that commit's DEM), run first, alone,
# with OLD and the renumbering commit (c3c8d0d plus the skin):
$OLD crosscheck scenes/paper/fill0.toml --out $D/crosscheck_before --quiet
$NEW crosscheck scenes/paper/fill0.toml --out $D/crosscheck_after --quiet
