# 2026-12-22 (afternoon), 2-vCPU AMD EPYC, machine alone for every timed row. Builds: 7860fe9 (base,
# /tmp/m_base) and 838f9aa (this stop's DEM changes, build/millsim; this folder, crosscheck/, scaling/, busy-core/ and
# staves/ were run with it). The host flipped between its fast and slow states during the session (below).
set -x
B=build/millsim
# One invocation: both engines and LIGGGHTS 3.8 on 1 and 2 ranks, the DEM on 1 and 2 threads (this folder: host
# in its slow state; a final_fast/ of a second invocation in the fast state was not kept).
$B bench --engine dem,bullet --cases paper-balls,scale-1k --dem-threads 1,2 --liggghts --mixed --out bench/amd-epyc-2vcpu/engines --quiet
$B crosscheck scenes/paper/fill0.toml --out bench/amd-epyc-2vcpu/engines/crosscheck --quiet   # only crosscheck.csv kept
# 1 000 against 64 000 balls, one and two threads.
$B bench --engine dem --cases scale-1k,scale-64k --dem-threads 1,2 --mixed --out bench/amd-epyc-2vcpu/engines/scaling --quiet
# One core kept busy: one thread against the adaptive team.
$B bench --engine dem --cases paper-balls --dem-threads 1,auto --busy --mixed --out bench/amd-epyc-2vcpu/engines/busy-core --quiet
# 72 against 360 staves.
$B bench --engine dem --cases paper-balls,paper-balls-360 --dem-threads 2 --mixed --out bench/amd-epyc-2vcpu/engines/staves --quiet
# The base build and this one alternating, three rounds (not kept; the figures are in docs/benchmark.md
# "2026-12-22 (afternoon)"):
#   for k in 1 2 3; do for b in base new; do /tmp/m_$b bench --engine dem --cases paper-balls --dem-threads 1,2 --mixed --out /tmp/cmp/$b$k --quiet; done; done
# Whole runs in the study's configuration (tracker and profile on), two threads, base and new alternating:
#   /tmp/m_$b run scenes/paper/fill0.toml --set engine.kind=dem --set engine.dem.threads=2 --set engine.dem.thread_policy="fixed" \
#     --set run.settle_s=0.3 --set run.duration_s=0.4 --set run.startup_s=0.1 --set run.spinup_s=0.1 --out DIR
#   /tmp/m_$b run scenes/paper/fill5.toml (the same sets, settle 0.1 s, 0.2 s, startup and spin-up 0.05 s)
# Each change against the build before it (the figures in each commit message): pairs of
#   bench --engine dem --cases paper-balls --dem-threads 1 (or 2) --mixed
# and, for the list builds, the 5 % coal fill:
#   bench --engine dem --cases paper-balls --dem-threads 2 --mixed --set charge.coal.fill_pct=5 --set charge.coal.radius_m=0.01
# Where the time went: perf record (cpu-clock) of the run above with outputs.tracker=false and
# outputs.profile=false, one and two threads, and perf annotate of owner_block, partner_pass, add_particle
# and NeighborList::scan; barrier waits per thread with a throw-away omp_get_wtime() before and after
# each barrier of evaluate_passes (not in the tree).
