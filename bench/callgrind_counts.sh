#!/usr/bin/env bash
# Instructions per detect+describe (valgrind callgrind), repeatable on a busy machine:
# Ir(2 runs) - Ir(1 run) of `semloc features` (start-up and image decoding cancel out).
# Usage: bench/callgrind_counts.sh [BUILD_DIR] [SHARED_DIR]
set -euo pipefail
BUILD=${1:-build}
SHARED=${2:-../shared}
IMG="$SHARED/data/iss-real/m0000182.jpg"
MASK=$(mktemp --suffix=.png)
trap 'rm -f "$MASK" /tmp/semloc_cg.$$' EXIT
# 30% mask: a centred rectangle of 0.6 x 0.5 of the image (as bench_surf).
"$BUILD/bin/bench_surf" --write-mask "$MASK" "$IMG" >/dev/null
ir() {
  valgrind --tool=callgrind --callgrind-out-file=/tmp/semloc_cg.$$ "$BUILD/bin/semloc" features "$IMG" "$@" \
    2>&1 >/dev/null | sed -n 's/.*Collected : *\([0-9]*\).*/\1/p; s/.*refs: *\([0-9,]*\).*/\1/p' | tr -d , | tail -1
}
printf "| configuration | keypoints | instructions per run (M) |\n|---|---|---|\n"
for cfg in "--features surf" "--features surf --upright" "--features surf --dynamic 1000:5000" \
           "--features surf --mask $MASK" "--features sift"; do
  # shellcheck disable=SC2086
  one=$(ir $cfg --repeat 1); two=$(ir $cfg --repeat 2)
  # shellcheck disable=SC2086
  n=$("$BUILD/bin/semloc" features "$IMG" $cfg | sed -n 's/^keypoints //p')
  label=${cfg//$MASK/MASK30}
  printf "| %s | %s | %.1f |\n" "$label" "$n" "$(echo "($two - $one) / 1000000" | bc -l)"
done
