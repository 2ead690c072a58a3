# 2026-12-22, 2-vCPU AMD EPYC, machine alone (busy-core/: a spinning process on one core, started by --busy).
# liggghts/: the head before the phase clock (59f1b5f; same engines bit for bit), the rest: this commit.
set -x
B=build/millsim
$B bench --engine bullet,dem --cases paper-balls,scale-1k --liggghts --mixed --out bench/experiments/2026-12-22-dem-step-phases/liggghts --quiet
$B bench --engine dem --cases paper-balls,scale-1k,scale-64k --dem-threads 1,2 --mixed --out bench/experiments/2026-12-22-dem-step-phases/phases --quiet
$B bench --engine dem --cases paper-balls --dem-threads 1,auto,1,auto,1,auto --busy --mixed --out bench/experiments/2026-12-22-dem-step-phases/busy-core --quiet
# After the PREFETCHW drift (7a1a942) and the ball-charge skin of one smallest radius (this commit):
$B bench --engine dem --cases paper-balls,scale-1k --dem-threads 1,2 --mixed --out bench/experiments/2026-12-22-dem-step-phases/after-prefetch-skin --quiet
# Pairs, previous build (pf) against this one, stretch wall s per simulated s, three times:
#   for b in pf skin; do /tmp/millsim_$b bench --engine dem --cases paper-balls --dem-threads 1,2 --mixed --out /tmp/sk2_$b --quiet; done
# Crosscheck before / after the skin change:
#   millsim crosscheck scenes/paper/fill0.toml --out /tmp/cx_before (and cx_after; kept as crosscheck_before/, crosscheck_after/)
# scale-64k, two threads, the skin build then the build before it (skin64k/new.md, old.md):
#   for b in skin pf; do /tmp/millsim_$b bench --engine dem --cases scale-64k --dem-threads 2 --mixed --out /tmp/s64b_$b --quiet; done
# Morton order at 64k (morton64k/): the Morton build (mor2, every grid) against row order (skin), two pairs
# (Morton first, then row first); the paper slice, three pairs, 1 and 2 threads: Morton 1.02-1.06 / 1.00-1.03
# slower, so the Morton curve is taken only for layers of more than 1024 cells (mor3 = this commit; the
# paper slice's state hash is unchanged by it):
#   for b in mor2 skin; do /tmp/millsim_$b bench --engine dem --cases scale-64k --dem-threads 2 --mixed --out /tmp/m64_$b --quiet; done
#   for b in skin mor2; do /tmp/millsim_$b bench --engine dem --cases scale-64k --dem-threads 2 --mixed --out /tmp/m64b_$b --quiet; done
