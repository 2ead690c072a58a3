#!/bin/sh
# Bullet with two solver domains while one core is kept busy (--busy): the adaptive thread policy against the
# fixed one, each invocation beside a one-thread row. Run 2026-12-25 10:1x UTC with the machine's long run
# paused (SIGSTOP), three rounds in the order below, then one round without the busy process.
# ad1..ad3: one thread, and two domains adaptive, in one invocation; fx1..fx3: two domains fixed, right after.
set -eu
M=${MILLSIM:-./build/millsim}
for k in 1 2 3; do
  $M bench --engine bullet --cases paper-balls --bullet-threads 1,2 --busy --measure 1.0 --set 'engine.bullet.thread_policy="adaptive"' --out ad$k --quiet
  $M bench --engine bullet --cases paper-balls --bullet-threads 2 --busy --measure 1.0 --out fx$k --quiet
done
$M bench --engine bullet --cases paper-balls --bullet-threads 1,2 --measure 1.0 --set 'engine.bullet.thread_policy="adaptive"' --out idle_ad --quiet
