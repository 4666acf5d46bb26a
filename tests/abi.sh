#!/bin/sh
# The shared library's exported names against the public headers: every
# function or object it exports is declared in an installed header, none of
# the internal ones (guard, slurp, sha256, memtext, stats, bigalloc) is exported, and
# no public header includes an internal one.  Prints "N passed, N failed".
so=$1; shift
pass=0; failn=0
T=$(mktemp); trap 'rm -f "$T"' EXIT
grep -ohE '\bmf_[a-z0-9_]+\b' "$@" | sort -u > "$T"
for s in $(nm -D --defined-only "$so" | awk '$2 ~ /[TDRB]/ {print $3}' | sed 's/@.*//'); do
    case $s in
        mf_*) if grep -qx "$s" "$T"; then pass=$((pass + 1)); else
                  failn=$((failn + 1)); echo "FAIL: $so exports $s, declared in no public header" >&2; fi ;;
        _init|_fini|_edata|_end|__bss_start) ;;
        *) failn=$((failn + 1)); echo "FAIL: $so exports $s, not matfit's name" >&2 ;;
    esac
done
for h in "$@"; do
    if grep -qE '#include "matfit/(guard|slurp|sha256|memtext|stats|bigalloc)\.h"' "$h"; then
        failn=$((failn + 1)); echo "FAIL: public $h includes an internal header" >&2
    else pass=$((pass + 1)); fi
done
echo "abi: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
