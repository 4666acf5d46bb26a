#!/bin/sh
# Runs each cmocka test binary, two at a time (the machine's two cores;
# each writes its own log); prints a closing "N passed, N failed" line.
# Tests run from the checkout so that ../shared/ is found.
[ "$#" -gt 0 ] || { echo "unit: 0 passed, 0 failed"; exit 0; }
printf '%s\n' "$@" | xargs -P 2 -I {} sh -c \
    'if "$1" >"$1.log" 2>&1; then echo ok >"$1.status"; else echo fail >"$1.status"; fi' \
    sh {}
pass=0; failn=0; failed=""
for t in "$@"; do
    if [ "$(cat "$t.status" 2>/dev/null)" = ok ]; then
        pass=$((pass + 1))
        grep -h 'SKIPPED' "$t.log" >&2 || true
    else
        failn=$((failn + 1)); failed="$failed $t"
        cat "$t.log" >&2
    fi
    rm -f "$t.status"
    tail -n 3 "$t.log" | grep -E 'PASSED|FAILED' | sed "s|^|$(basename "$t"): |" >&2
done
echo "unit: $pass passed, $failn failed"
[ "$failn" -eq 0 ] || { echo "failed:$failed" >&2; exit 1; }
