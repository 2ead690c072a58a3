#!/bin/sh
# The campaign folder (run.sh's CAMPAIGN, /work/campaign/decisive) is outside the repository and a new machine
# does not have it. This script makes it again from the repository, and saves into the repository what a later
# machine needs to continue:
#   setup.sh restore   the frozen binaries built from their commits (bin/: 7ac4dda, the commit that added this
#                      folder, whose sources the first runs' binary was built from; bin_p/: ea32310, for P15),
#                      the frozen scenes of those commits, the finished runs' summary.json (so run.sh skips
#                      them) and, for a run under way, its committed checkpoint (RUN/checkpoint.msc.gz here).
#                      Nothing already there is replaced.
#   setup.sh save      copies the checkpoint of every run under way into RUN/checkpoint.msc.gz here, to commit.
# A checkpoint holds the whole state of a run, the text of its tables so far included: `millsim run --resume`
# needs nothing else from the folder.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(git -C "$here" rev-parse --show-toplevel)
C=${CAMPAIGN:-/work/campaign/decisive}
runs="D0 D15-20 D15-15 D15 L0 L15 P15"

finished() { [ -f "$1/summary.json" ] && ! grep -q '"partial": true' "$1/summary.json"; }

frozen() {  # folder commit scenes-folder: the binary and the scenes of one commit
  if [ ! -x "$C/$1/millsim" ]; then
    src=$C/src_$1
    [ -d "$src" ] || git -C "$repo" worktree add -f --detach "$src" "$2"
    cmake -S "$src" -B "$src/build" -DCMAKE_BUILD_TYPE=Release > "$C/$1.cmake.log" 2>&1
    cmake --build "$src/build" -j2 --target millsim >> "$C/$1.cmake.log" 2>&1
    mkdir -p "$C/$1" && cp "$src/build/millsim" "$C/$1/" && echo "$2" > "$C/$1/COMMIT"
  fi
  [ -d "$C/$3" ] || { mkdir -p "$C/$3" && git -C "$repo" archive "$2:scenes" | tar -x -C "$C/$3"; }
}

case "${1:-}" in
restore)
  mkdir -p "$C"
  frozen bin 7ac4dda scenes
  frozen bin_p ea32310 scenes_p
  cp -n "$here/run.sh" "$C/run.sh"
  for r in $runs; do
    if finished "$here/$r" && ! finished "$C/$r"; then mkdir -p "$C/$r" && cp "$here/$r/summary.json" "$C/$r/"; fi
    if [ -f "$here/$r/checkpoint.msc.gz" ] && ! finished "$C/$r" && [ ! -f "$C/$r/checkpoint.msc" ]; then
      mkdir -p "$C/$r" && gzip -dc "$here/$r/checkpoint.msc.gz" > "$C/$r/checkpoint.msc.part" && mv "$C/$r/checkpoint.msc.part" "$C/$r/checkpoint.msc"
    fi
  done
  echo "restored $C: start the campaign with: cd $C && (nohup ./run.sh > run.log 2>&1 &)"
  ;;
save)
  for r in $runs; do
    if [ -f "$C/$r/checkpoint.msc" ] && ! finished "$C/$r"; then
      mkdir -p "$here/$r" && gzip -9c "$C/$r/checkpoint.msc" > "$here/$r/checkpoint.msc.gz.part" && mv "$here/$r/checkpoint.msc.gz.part" "$here/$r/checkpoint.msc.gz"
      echo "saved $r's checkpoint ($(du -h "$here/$r/checkpoint.msc.gz" | cut -f1))"
    fi
  done
  ;;
*)
  echo "usage: setup.sh restore|save" >&2
  exit 2
  ;;
esac
