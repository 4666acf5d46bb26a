#!/bin/sh
# Runs each cmocka test binary; prints a closing "N passed, N failed" line.
# Tests run from the checkout so that ../shared/ is found.
pass=0; failn=0; failed=""
for t in "$@"; do
    if "$t" >"$t.log" 2>&1; then
        pass=$((pass + 1))
        grep -h 'SKIPPED' "$t.log" >&2 || true
    else
        failn=$((failn + 1)); failed="$failed $t"
        cat "$t.log" >&2
    fi
    tail -n 3 "$t.log" | grep -E 'PASSED|FAILED' | sed "s|^|$(basename "$t"): |" >&2
done
echo "unit: $pass passed, $failn failed"
[ "$failn" -eq 0 ] || { echo "failed:$failed" >&2; exit 1; }
