#!/bin/sh
# Verifies exported material cards against a real solver (CalculiX ccx):
# a one-element uniaxial test of the silicone's Ogden card, compared with
# matfit's own stress at several stretches (within 0.5 %), and a free
# thermal-expansion element with the CPLA's secant CTE (within 0.5 %).
# Usage: tests/ccx.sh MATFIT PARAMS WORKDIR; prints "ccx: N passed, N failed".
M=$1; P=$2; W=$3
pass=0; failn=0
ok() { pass=$((pass + 1)); }
bad() { failn=$((failn + 1)); echo "FAIL: $*" >&2; }
mkdir -p "$W" && cd "$W" || exit 1
case "$M" in /*) ;; *) M="$OLDPWD/$M" ;; esac
case "$P" in /*) ;; *) P="$OLDPWD/$P" ;; esac
if ! command -v ccx >/dev/null 2>&1; then
    echo "FAIL: ccx (calculix-ccx) is not installed; make deps installs it" >&2
    echo "ccx: 0 passed, 1 failed"; exit 1
fi
"$M" export --format calculix -o cards.inp "$P" || { echo "ccx: 0 passed, 1 failed"; exit 1; }
cube() { # the unit cube, symmetry on three faces
cat <<'INP'
*NODE, NSET=NALL
1, 0, 0, 0
2, 1, 0, 0
3, 1, 1, 0
4, 0, 1, 0
5, 0, 0, 1
6, 1, 0, 1
7, 1, 1, 1
8, 0, 1, 1
*ELEMENT, TYPE=C3D8, ELSET=EALL
1, 1, 2, 3, 4, 5, 6, 7, 8
*NSET, NSET=X0
1, 4, 5, 8
*NSET, NSET=X1
2, 3, 6, 7
*NSET, NSET=Y0
1, 2, 5, 6
*NSET, NSET=Z0
1, 2, 3, 4
*INCLUDE, INPUT=cards.inp
INP
}
# 1. uniaxial, stretch to 3 (the silicone's fitted range), 10 increments
LMAX=3.0
{ cube; cat <<INP
*SOLID SECTION, ELSET=EALL, MATERIAL=SILICONE
*BOUNDARY
X0, 1, 1, 0
Y0, 2, 2, 0
Z0, 3, 3, 0
*STEP, NLGEOM, INC=1000
*STATIC, DIRECT
0.1, 1.0
*BOUNDARY
X1, 1, 1, $(awk -v m="$LMAX" 'BEGIN {print m - 1}')
*NODE PRINT, NSET=X1, TOTALS=ONLY
RF
*END STEP
INP
} > uni.inp
ccx -i uni > uni.log 2>&1 || bad "ccx failed on the uniaxial deck (see $W/uni.log)"
# totals: the line after each "total force" header
awk '/total force/ {t=$NF; getline; getline; print t, $1}' uni.dat > uni.txt
n=0
while read -r t f; do
    l=$(awk -v t="$t" -v m="$LMAX" 'BEGIN {printf "%.6f", 1 + t * (m - 1)}')
    exp=$("$M" eval "$P" silicone "$l" 2>/dev/null | awk -F'\t' 'NR==2 {split($2, a, " "); print a[1]}')
    rel=$(echo "$f $exp" | awk '{d = ($1 - $2) / $2; print (d < 0 ? -d : d)}')
    if awk "BEGIN {exit !($rel <= 0.005)}"; then ok; else bad "uniaxial stretch $l: ccx $f Pa, matfit $exp Pa (rel. $rel)"; fi
    n=$((n + 1))
done < uni.txt
[ "$n" -ge 5 ] && ok || bad "uniaxial: only $n increments read from ccx"
# 2. free thermal expansion of the CPLA from ZERO = 25 to 70 degC
{ cube; cat <<'INP'
*SOLID SECTION, ELSET=EALL, MATERIAL=CPLA
*BOUNDARY
X0, 1, 1, 0
Y0, 2, 2, 0
Z0, 3, 3, 0
*INITIAL CONDITIONS, TYPE=TEMPERATURE
NALL, 25.
*STEP
*STATIC
*TEMPERATURE
NALL, 70.
*NODE PRINT, NSET=X1
U
*END STEP
INP
} > therm.inp
ccx -i therm > therm.log 2>&1 || bad "ccx failed on the expansion deck (see $W/therm.log)"
u=$(awk '/displacements/ {getline; getline; print $2; exit}' therm.dat)
cb=$("$M" eval "$P" cte_below | awk '{print $3}')
ca=$("$M" eval "$P" cte_above | awk '{print $3}')
tb=$("$M" eval "$P" tg_tma | awk '{print $3}')
exp=$(awk -v a="$cb" -v b="$ca" -v t="$tb" 'BEGIN {lo = (t < 70 ? t : 70); print a * (lo - 25) + (t < 70 ? b * (70 - t) : 0)}')
rel=$(echo "$u $exp" | awk '{d = ($1 - $2) / $2; print (d < 0 ? -d : d)}')
if awk "BEGIN {exit !($rel <= 0.005)}"; then ok; else bad "expansion 25->70 degC: ccx $u, matfit $exp (rel. $rel)"; fi
echo "ccx: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
