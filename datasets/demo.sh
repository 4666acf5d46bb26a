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
$M info $R/*.csv | grep 'test ='
echo; echo "== DSC (CPLA: carbon-filled PLA, filler fraction assumed 0.2)"
$M dsc --write-params "$OUT/params.json" --material CPLA --batch reference --filler-fraction 0.2 $R/dsc.csv
echo; echo "== TMA"
$M tma --write-params "$OUT/params.json" $R/tma.csv
echo; echo "== Young's modulus: 50 specimens, 25-80 degC"
$M modulus --write-params "$OUT/params.json" --params "$OUT/params.json" $R/tensile/*.csv | sed -n '/^By temperature/,$p'
echo; echo "== the silicone (Ogden)"
$M ogden --write-params "$OUT/params.json" $R/silicone_uniaxial.csv
echo; echo "== resistivity"
$M resistivity --write-params "$OUT/params.json" --material CPLA --batch reference $R/resistance.csv
echo; echo "== Joule heating and cooling (4 recordings at 50 mA)"
$M joule --write-params "$OUT/params.json" $R/joule_50mA_*.csv | sed -n '/^== .*_1.csv/,/^== .*_2.csv/p' | sed '$d'
echo; echo "== the actuator: hinge heating at 12 V, bending, locking"
$M predict heating --params "$OUT/params.json" 2>/dev/null
$M predict bending --params "$OUT/params.json" --pressure 4,12,24 --active 1,123,none 2>/dev/null
$M predict lock --params "$OUT/params.json" 2>/dev/null
echo; echo "== the parameter file: $OUT/params.json"
$M params "$OUT/params.json"
