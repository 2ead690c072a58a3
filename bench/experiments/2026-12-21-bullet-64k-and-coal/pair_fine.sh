#!/bin/sh
# The two-level grid (coal in a fine grid of its own) against the one-level grid of 0613f32, on the 15 %
# coal slice with 10 mm coal, one after the other on the idle machine (default settle 0.5 s, 0.2 s timed).
# NEW and OLD are the two builds' millsim binaries. 2026-12-21.
set -eu
"$NEW" bench --engine bullet --cases paper-coal15 --out "${OUT:-.}/coal_two_level" --quiet
"$OLD" bench --engine bullet --cases paper-coal15 --out "${OUT:-.}/coal_one_level" --quiet
