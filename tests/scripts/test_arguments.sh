#!/usr/bin/env bash
# The long-run scripts refuse bad arguments before they prepare a bed or start a DEM run, say
# what was wrong, and leave no output behind (issue 18, item 8: every option validated before the
# bed is prepared). Each case: the command, the status expected (non-zero), a phrase its message
# must hold. GRFT: the grft binary under test; the scripts run from the source tree.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
: "${GRFT:?set GRFT to the grft binary}"
export GRFT
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export WORK="$tmp/work" BEDS="$tmp/beds"
failed=0 passed=0
refuses() {  # refuses PHRASE OUTFILE CMD...
  local phrase=$1 outfile=$2
  shift 2
  local err status
  err=$("$@" 2>&1 >/dev/null)
  status=$?
  if [ "$status" -eq 0 ]; then
    echo "FAILED: '$*' succeeded; expected a refusal naming '$phrase'"; failed=$((failed + 1)); return
  fi
  if [[ "$err" != *"$phrase"* ]]; then
    echo "FAILED: '$*' said '$err'; expected it to name '$phrase'"; failed=$((failed + 1)); return
  fi
  if [ -n "$outfile" ] && [ -e "$outfile" ]; then
    echo "FAILED: '$*' left $outfile behind"; failed=$((failed + 1)); return
  fi
  passed=$((passed + 1))
}
s=$root/scripts
refuses "ALPHA must be a number" "$tmp/sc.csv" "$s/dem-speed-cause" "$tmp/sc.csv" abc
BED=$tmp/none.grftdem refuses "no bed" "$tmp/sc.csv" "$s/dem-speed-cause" "$tmp/sc.csv"
touch "$tmp/fake.grftdem"  # (a bed file that exists: JOBS is checked next)
JOBS=0 BED=$tmp/fake.grftdem refuses "JOBS must be a whole number" "$tmp/sc.csv" "$s/dem-speed-cause" "$tmp/sc.csv"
TRAVEL=2 BED=$tmp/fake.grftdem refuses "TRAVEL must be a number of PD, at least 4" "$tmp/sc.csv" "$s/dem-speed-cause" "$tmp/sc.csv"
VARIANTS=5 BED=$tmp/fake.grftdem refuses "give variant numbers 1..4" "$tmp/sc.csv" "$s/dem-speed-cause" "$tmp/sc.csv"
VARIANTS=99 refuses "give variant numbers 1.." "$tmp/claims.csv" "$s/dem-claims" "$tmp/claims.csv" "$tmp/bed.grftdem"
VARIANTS=x refuses "give variant numbers 1.." "$tmp/claims.csv" "$s/dem-claims" "$tmp/claims.csv" "$tmp/bed.grftdem"
refuses "--alpha must be in (0, 180)" "$tmp/fp.csv" "$s/dem-finite-plate" --alpha 0 --out "$tmp/fp.csv" --work "$tmp/fp"
refuses "--travel must be at least" "$tmp/fp.csv" "$s/dem-finite-plate" --travel 1 --out "$tmp/fp.csv" --work "$tmp/fp"
refuses "--threads must be at least 1" "$tmp/fp.csv" "$s/dem-finite-plate" --threads 0 --out "$tmp/fp.csv" --work "$tmp/fp"
refuses "--runs must be at least 1" "$tmp/me.csv" "$s/model-error" --runs 0 --out "$tmp/me.csv" --work "$tmp/me" --grft "$GRFT"
refuses "--underside must be in (0, 1]" "$tmp/me.csv" "$s/model-error" --underside 0 --out "$tmp/me.csv" --work "$tmp/me" --grft "$GRFT"
refuses "unknown case 'nope'" "$tmp/me.csv" "$s/model-error" --cases nope --out "$tmp/me.csv" --work "$tmp/me" --grft "$GRFT"
refuses "--cached, and rod-cylinder has no DEM run 1" "$tmp/me.csv" "$s/model-error" --cached --cases rod-cylinder --out "$tmp/me.csv" --work "$tmp/me" --grft "$GRFT"
refuses "--wake-fade must be in [0, 1]" "$tmp/me.csv" "$s/model-error" --wake-fade 2 --out "$tmp/me.csv" --work "$tmp/me" --grft "$GRFT"
refuses "every --weights value must be in (0, 1]" "$tmp/cv.csv" "$s/model-cv" --weights 0.9,1.5 --out "$tmp/cv.csv"
refuses "--weights takes numbers" "$tmp/cv.csv" "$s/model-cv" --weights a,b --out "$tmp/cv.csv"
refuses "every --wake-grid value must be" "$tmp/cv.csv" "$s/model-cv" --wake-grid 0,-1 --out "$tmp/cv.csv"
refuses "every --scales value must be" "$tmp/cv.csv" "$s/model-cv" --scales 1,0 --out "$tmp/cv.csv"
refuses "invalid choice" "$tmp/mc.csv" "$s/model-choices" --choice nope --out "$tmp/mc.csv"
refuses "--plate $tmp/none.csv does not exist" "$tmp/mc.csv" "$s/model-choices" --plate "$tmp/none.csv" --out "$tmp/mc.csv" --grft "$GRFT"
refuses "--generic $tmp/none.csv does not exist" "$tmp/mc.csv" "$s/model-choices" --generic "$tmp/none.csv" --out "$tmp/mc.csv" --grft "$GRFT"
[ -d "$tmp/work" ] && { echo "FAILED: a refused dem-speed-cause made its work directory"; failed=$((failed + 1)); }
[ -d "$tmp/fp" ] && { echo "FAILED: dem-finite-plate made its work directory before refusing"; failed=$((failed + 1)); }
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
