#!/bin/sh
# Runs this LIGGGHTS case on NP MPI ranks (default 2); then: millsim analyse liggghts <this directory> --out OUT
set -e
cd "$(dirname "$0")"
mkdir -p dumps
rm -f dumps/dump.*.txt torque.txt
NP=${NP:-2}
FLAGS=""
if [ "$(id -u)" = 0 ]; then FLAGS=--allow-run-as-root; fi
exec mpirun $FLAGS -np "$NP" liggghts -in in.mill -log log.liggghts -echo none "$@"
