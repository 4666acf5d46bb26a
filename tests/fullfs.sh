#!/bin/sh
# A full disk, for real: a small tmpfs in a private mount namespace
# (unshare -m: invisible to the rest of the machine, gone with the test).
# On a disk that fills up, or under a file-size limit, every run exits 1
# saying what could not be written (the path and ENOSPC / EFBIG), the last
# good outputs stay as they were, the outputs of one run are committed
# together or not at all, and no temporary file is left behind.
# Prints "N passed, N failed"; says plainly when it cannot mount.
M=$(cd "$(dirname "${1:-build/matfit}")" && pwd)/$(basename "${1:-build/matfit}")
if [ -z "$FULLFS_INSIDE" ]; then
    FULLFS_INSIDE=1 unshare -m sh "$0" "$M"
    rc=$?
    [ "$rc" -ne 77 ] && exit "$rc"
    echo "SKIPPED: tests/fullfs.sh needs to mount a tmpfs (root, or unshare -Urm)" >&2
    echo "fullfs: 0 passed, 0 failed, 1 skipped"
    exit 0
fi
R=$(pwd)/datasets/cpla-ref
D=$(mktemp -d)
mount -t tmpfs -o size=2m tmpfs "$D" 2>/dev/null || exit 77
T=$(mktemp -d); trap 'umount "$D"; rm -rf "$T" "$D"' EXIT
pass=0; failn=0
ok() { pass=$((pass + 1)); }
bad() { failn=$((failn + 1)); echo "FAIL: $*" >&2; }
no_temps() { # no_temps DIR DESCRIPTION
    if find "$1" -name '*.tmp.*' | grep -q .; then bad "$2: temporaries left: $(find "$1" -name '*.tmp.*' | head -3)"; else ok; fi
}
fill() { # fill the tmpfs, leaving about $1 KiB
    rm -f "$D/fill"
    dd if=/dev/zero of="$D/fill" bs=1k 2>/dev/null
    [ "$1" -gt 0 ] && truncate -s -"$1"K "$D/fill"
    sync
}
# a first, good batch
"$M" batch --params-only "$R" -o "$D/out" >/dev/null 2>&1 && ok || bad "the first batch on the tmpfs failed"
sum0=$(sha256sum "$D/out/params.json" | cut -d' ' -f1)
# the disk full: the batch fails, says why, and the last params.json survives
fill 0
"$M" batch --params-only "$R" -o "$D/out" >"$T/out" 2>"$T/err"; rc=$?
[ "$rc" -eq 1 ] && ok || bad "batch on a full disk: exit $rc, expected 1"
grep -q "No space left on device" "$T/err" && ok || { bad "batch on a full disk does not say ENOSPC"; cat "$T/err" >&2; }
grep -q "no quantity could be fitted" "$T/err" && bad "batch on a full disk blames the fits" || ok
[ -f "$D/out/params.json" ] && [ "$(sha256sum "$D/out/params.json" | cut -d' ' -f1)" = "$sum0" ] && ok || bad "the previous params.json did not survive a full disk"
no_temps "$D" "batch on a full disk"
# a fit's three outputs on a full disk: none written, a message
rm -f "$D/fill"; mkdir -p "$D/fit"; fill 0
"$M" tma --write-params "$D/fit/p.json" --json-out "$D/fit/o.json" -o "$D/fit/t.txt" "$R/tma.csv" >"$T/out" 2>"$T/err"; rc=$?
[ "$rc" -eq 1 ] && ok || bad "a fit on a full disk: exit $rc, expected 1"
[ -s "$T/err" ] && ok || bad "a fit on a full disk says nothing"
[ ! -e "$D/fit/p.json" ] && [ ! -e "$D/fit/o.json" ] && [ ! -e "$D/fit/t.txt" ] && ok || bad "a fit on a full disk committed an output"
no_temps "$D" "a fit on a full disk"
# room for the small outputs and not the (large) parameter file it
# updates: all or nothing
rm -f "$D/fill"; cp "$D/out/params.json" "$D/fit/p.json"; fill 24
"$M" tma --write-params "$D/fit/p.json" --json-out "$D/fit/o.json" "$R/tma.csv" >"$T/out" 2>"$T/err"; rc=$?
[ "$rc" -eq 1 ] && ok || bad "a fit with room for part of its outputs: exit $rc, expected 1"
[ ! -e "$D/fit/o.json" ] && ok || bad "--json-out committed although the run failed"
[ "$(sha256sum "$D/fit/p.json" | cut -d' ' -f1)" = "$sum0" ] && ok || bad "the parameter file changed although the run failed"
no_temps "$D" "a fit with room for part of its outputs"
rm -f "$D/fill"
# a file-size limit: a write error with its message, not SIGXFSZ
(ulimit -f 40; "$M" batch --params-only "$R" -o "$D/lim" >"$T/out" 2>"$T/err"); rc=$?
[ "$rc" -eq 1 ] && ok || bad "batch under ulimit -f: exit $rc, expected 1 (not a signal)"
grep -q "File too large" "$T/err" && ok || { bad "batch under ulimit -f does not say EFBIG"; cat "$T/err" >&2; }
no_temps "$D" "batch under ulimit -f"
echo "fullfs: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
