#!/bin/bash
# Bed-size check of the 3D finite-body deficit (docs/model_error.md): two benchmark cases rerun
# with every margin of the auto-sized bed doubled (--margin-scale 2), seed 1, to compare with
# their committed runs in the benchmark's bed (data/dem/model_error/CASE[.run2].dem.json).
# Resumable: a case whose JSON exists is not run again.   GRFT=path/to/grft run.sh
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
G=${GRFT:-$here/../../../../build/release/grft}
D=$here/..
cd "$here"
run() {  # NAME ARGS...: the DEM run, its JSON written whole or not at all
  local name=$1; shift
  [ -f "$name.margin2.dem.json" ] && return 0
  echo "$name: $G dem intruder $* --seed 1 --auto-bed --margin-scale 2 --threads 2 --json --quiet" >&2
  "$G" dem intruder "$@" --seed 1 --auto-bed --margin-scale 2 --threads 2 --json --quiet > "$name.margin2.dem.json.tmp"
  mv "$name.margin2.dem.json.tmp" "$name.margin2.dem.json"
}
run disc-press --mesh "$D/disc.obj" --unit m --depth 3 --travel 6 --velocity 0,-0.1
run sphere-drag --mesh "$D/sphere48.obj" --unit m --depth 8 --travel 10 --speed 0.1
echo done >&2
