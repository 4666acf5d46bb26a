#!/bin/sh
# The allocation-failure harness (SQLite's discipline): every command below
# runs once per allocation N with the Nth malloc/calloc/realloc failing
# (tests/oom/failmalloc.c, preloaded); each run must end cleanly (exit 0 or
# 1, never a signal), and a failed one must say why on stderr.  STRIDE > 1
# samples every STRIDE-th N of the long runs (at most 250 of each unless
# OOM_ALL=1: make check-full fails every one).  Prints "N passed, N failed".
M=${1:-build/matfit}; SHIM=${2:-build/failmalloc.so}; STRIDE=${STRIDE:-1}
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
pass=0; failn=0
run_all() { # run_all COMMAND...
    total=$(COUNT_ALLOC=1 LD_PRELOAD="$SHIM" "$M" "$@" 2>&1 >/dev/null | sed -n 's/^ALLOCS //p')
    [ -n "$total" ] || { failn=$((failn + 1)); echo "FAIL: cannot count the allocations of $*" >&2; return; }
    # at most 250 samples of a long run (make check, sized for its 8
    # minutes), every allocation with OOM_ALL=1 (make check-full)
    step=$STRIDE; [ -z "$OOM_ALL" ] && [ $((total / step)) -gt 250 ] && step=$((total / 250))
    n=1; crashes=0; silent=0
    while [ "$n" -le "$total" ]; do
        FAIL_AT=$n LD_PRELOAD="$SHIM" "$M" "$@" >/dev/null 2>"$T/err"; rc=$?
        if [ "$rc" -ge 2 ]; then
            crashes=$((crashes + 1))
            [ "$crashes" -le 3 ] && echo "FAIL: $* with allocation $n failing: exit $rc" >&2
        elif [ "$rc" -eq 1 ] && [ ! -s "$T/err" ]; then
            silent=$((silent + 1))
            [ "$silent" -le 3 ] && echo "FAIL: $* with allocation $n failing: exit 1 and no message" >&2
        fi
        n=$((n + step))
    done
    if [ "$crashes" -eq 0 ] && [ "$silent" -eq 0 ]; then pass=$((pass + 1)); else failn=$((failn + 1)); fi
}
R=datasets/cpla-ref
run_all info "$R/tma.csv"
run_all tma "$R/tma.csv"
run_all dsc "$R/dsc.csv"
run_all modulus "$R/tensile/tensile_25C_1.csv" "$R/tensile/tensile_55C_1.csv"
run_all resistivity "$R/resistance.csv"
run_all joule "$R/joule_50mA_1.csv"
# (NLopt 2.7's nlopt_set_local_optimizer copies the local optimizer with
# nlopt_copy, which dereferences its own failed allocation — a crash inside
# the library that no caller can prevent: the shim never fails an
# allocation NLopt makes, and fails the next one instead)
run_all ogden "$R/silicone_uniaxial.csv"
run_all diagnose "$R/joule_50mA_1.csv"
# the bending recording against the actuator model on a parameter file
"$M" batch --params-only "$R" -o "$T/p" >/dev/null 2>&1
run_all diagnose --no-limits --params "$T/p/params.json" "$R/bending.csv"
run_all tma --write-params "$T/p.json" "$R/tma.csv"
run_all batch --params-only "$R" -o "$T/batch"
# the actuator model with its intervals, the protocol in time, the
# consistency check, on the parameter file the batch wrote
"$M" batch --params-only "$R" -o "$T/pbatch" >/dev/null 2>&1
run_all predict lock --json --params "$T/pbatch/params.json"
run_all predict transient --json --dt 60 --params "$T/pbatch/params.json"
run_all check --consistency "$T/pbatch/params.json"
if [ -d "${MATFIT_SHARED:-../shared}/real" ]; then
    run_all info "${MATFIT_SHARED:-../shared}/real/tga/TAInstruments_example_file.txt"
    run_all info "${MATFIT_SHARED:-../shared}/real/tga/netzsch_example3.txt"
else
    echo "SKIPPED: ${MATFIT_SHARED:-../shared}/real is absent (CI always has it)" >&2
fi
echo "oom: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
