#!/bin/sh
# make demo: the main job on the bundled reference batch (datasets/cpla-ref),
# fit by fit, into one parameter file.
M=${1:-build/matfit}
OUT=${DEMO_OUT:-build/demo}
set -e
mkdir -p "$OUT"
rm -f "$OUT/params.json"
R=datasets/cpla-ref
echo "== matfit $($M --version | cut -d' ' -f2) on the reference CPLA batch ($R)"
$M batch "$R" -o "$OUT" --batch reference
echo
echo "== the parameter file"
$M params "$OUT/params.json"
echo
echo "== the actuator at 12 V, from the new parameters"
$M predict heating --params "$OUT/params.json" 2>/dev/null
$M predict bending --params "$OUT/params.json" --pressure 4,12,24 --active 1,123,none 2>/dev/null
$M predict lock --params "$OUT/params.json" 2>/dev/null
echo
echo "== the fit reports are in $OUT/*.txt; the report page: $OUT/report.html"
