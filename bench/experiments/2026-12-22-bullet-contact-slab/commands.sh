#!/bin/sh
# Issue 16, 2026-12-22 (late): Bullet's contact slab (SlabDispatcher). Machine: 2-vCPU AMD EPYC, alone.
# Builds: /tmp/millsim_base = 95d8ac3 (before), /tmp/millsim_new = the slab with a second buffer (5b55bfd),
# /tmp/millsim_inplace = the slab relaid in place (the commit that lands). Run from the repository root.
#
# Scaling, each build's rows in one invocation, one after the other:
#   /tmp/millsim_new     bench --engine bullet --cases scale-1k,scale-16k,scale-64k --out bench/experiments/2026-12-22-bullet-contact-slab/bullet_scaling_double_buffer --quiet
#   /tmp/millsim_base    bench --engine bullet --cases scale-1k,scale-16k,scale-64k --out bench/experiments/2026-12-22-bullet-contact-slab/bullet_scaling_base --quiet
#   /tmp/millsim_inplace bench --engine bullet --cases scale-1k,scale-16k,scale-64k --out bench/experiments/2026-12-22-bullet-contact-slab/bullet_scaling_inplace --quiet
# The 15 % coal slice (47 387 bodies), each build:
#   /tmp/millsim_new     bench --engine bullet --cases paper-coal15 --out bench/experiments/2026-12-22-bullet-contact-slab/coal_slab_double_buffer --quiet
#   /tmp/millsim_base    bench --engine bullet --cases paper-coal15 --out bench/experiments/2026-12-22-bullet-contact-slab/coal_base --quiet
#   /tmp/millsim_inplace bench --engine bullet --cases paper-coal15 --out bench/experiments/2026-12-22-bullet-contact-slab/coal_inplace --quiet
# Paired whole runs (farm-bench; A the new build, B the old), paper slice and a 16k slice:
CMD='run scenes/paper/fill0.toml --set engine.kind=bullet --set run.settle_s=0.3 --set run.duration_s=0.4 --set run.startup_s=0.1 --set run.spinup_s=0.1 --set outputs.tracker=false --set outputs.profile=false'
#   farm-bench -n 6 --timeout 300 --vs "/tmp/millsim_base $CMD --out /tmp/fb_b" -- /tmp/millsim_new $CMD --out /tmp/fb_a
CMD16="$CMD --set run.slice_length_m=1.344 --set run.on_health=\"warn\""
#   farm-bench -n 4 --warmup 0 --timeout 600 --vs "/tmp/millsim_base $CMD16 --out /tmp/fb_b" -- /tmp/millsim_new $CMD16 --out /tmp/fb_a
#   farm-bench -n 4 --warmup 0 --timeout 600 --vs "/tmp/millsim_new $CMD16 --out /tmp/fb_b" -- /tmp/millsim_inplace $CMD16 --out /tmp/fb_a
# Profiles (perf record -e cpu-clock -F 999 -g), 64k and 1k:
#   perf record -e cpu-clock -F 999 -g -o /tmp/perf64k.data build/millsim run scenes/paper/fill0.toml --set engine.kind=bullet \
#     --set run.settle_s=0.3 --set run.spinup_s=0.2 --set run.startup_s=0.2 --set run.duration_s=0.7 --set run.on_health="warn" \
#     --set outputs.tracker=false --set outputs.profile=false --set run.slice_length_m=5.376 --out /tmp/p64k
#   (1k: run.slice_length_m=0.09, run.duration_s=20)
