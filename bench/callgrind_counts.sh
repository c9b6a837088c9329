#!/usr/bin/env bash
# Instructions per SURF run (valgrind callgrind), repeatable on a busy machine: Ir(3 runs) -
# Ir(1 run), halved, so start-up, image decoding and first-call allocations cancel out.
# Usage: bench/callgrind_counts.sh [BUILD_DIR] [SHARED_DIR]
set -euo pipefail
BUILD=${1:-build}
SHARED=${2:-../shared}
IMG="$SHARED/data/iss-real/m0000182.jpg"
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
for m in centre band boxes; do "$BUILD/bin/bench_surf" --mask $m "$TMP/$m.png" "$IMG"; done
ir() {  # ir RUNS COMMAND...: instructions of the whole command
  local n=$1; shift
  valgrind --tool=callgrind --callgrind-out-file="$TMP/cg.out" "$@" "$n" 2>&1 >/dev/null |
    sed -n 's/.*Collected : *\([0-9]*\).*/\1/p' | tail -1
}
per_run() { echo "scale=1; ($(ir 3 "$@") - $(ir 1 "$@")) / 2000000" | bc; }
printf "| configuration | keypoints | instructions per run (M) |\n|---|---|---|\n"
for cfg in "--features surf" "--features surf --upright" "--features surf --dynamic 1000:5000" \
           "--features sift"; do
  # shellcheck disable=SC2086
  n=$("$BUILD/bin/semloc" features "$IMG" $cfg | sed -n 's/^keypoints //p')
  # shellcheck disable=SC2086
  printf "| semloc features %s | %s | %s |\n" "$cfg" "$n" "$(per_run "$BUILD/bin/semloc" features "$IMG" $cfg --repeat)"
done
for what in detect upright-detect describe; do
  for m in none centre band boxes; do
    mask=none; [ $m = none ] || mask="$TMP/$m.png"
    n=$("$BUILD/bin/semloc" features "$IMG" --features surf $([ $m = none ] || echo --mask "$mask") | sed -n 's/^keypoints //p')
    label="SURF h400 $what"; [ $what = describe ] && label="SURF h400 detect+describe"
    [ $m = none ] || label="$label, 30% $m mask"
    printf "| %s | %s | %s |\n" "$label" "$n" "$(per_run "$BUILD/bin/bench_surf" --run $what "$IMG" "$mask")"
  done
done
