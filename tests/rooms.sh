#!/bin/sh
# The house's one-way rule (docs/LIBRARY.md): a room's sources include
# only the headers of rooms before it (or its own).  Each public header
# belongs to the room that defines it; a source that includes a header of
# a later room fails this check.  Prints "N passed, N failed".
cd "$(dirname "$0")/.." || exit 1
rank() {
    case $1 in
        core) echo 0 ;; read) echo 1 ;; physics) echo 2 ;; fit) echo 3 ;; params) echo 4 ;;
        model) echo 5 ;; diagnose) echo 6 ;; archive) echo 7 ;; reports) echo 8 ;;
        pipeline) echo 9 ;; cli) echo 10 ;;
        *) echo 99 ;;
    esac
}
T=$(mktemp); trap 'rm -f "$T"' EXIT
# header -> the room of the source that defines its first function
for h in include/matfit/*.h; do
    b=$(basename "$h" .h)
    fns=$(grep -oE '\bmf_[a-z0-9_]+[[:space:]]*\(' "$h" | tr -d ' (' | sort -u)
    # the room that defines most of its functions (core where none: macros)
    room=$(for fn in $fns; do
        grep -lE "^[a-z].*[^a-z_]$fn\(" core/*.c read/*.c physics/*.c fit/*.c params/*.c \
            model/*.c diagnose/*.c archive/*.c reports/*.c pipeline/*.c 2>/dev/null | head -1 | cut -d/ -f1
    done | sort | uniq -c | sort -rn | awk 'NR == 1 {print $2}')
    echo "$b ${room:-core}" >> "$T"
done
pass=0; failn=0
for f in core/*.c read/*.c physics/*.c fit/*.c params/*.c model/*.c diagnose/*.c archive/*.c \
         reports/*.c pipeline/*.c cli/*.c; do
    room=${f%%/*}; r=$(rank "$room"); bad=0
    for inc in $(sed -n 's/^#include "matfit\/\([a-z0-9_]*\)\.h".*/\1/p' "$f"); do
        hr=$(awk -v h="$inc" '$1 == h {print $2}' "$T")
        if [ "$(rank "$hr")" -gt "$r" ]; then
            echo "FAIL: $f ($room) includes matfit/$inc.h of $hr, a later room" >&2; bad=1
        fi
    done
    if [ "$bad" -eq 0 ]; then pass=$((pass + 1)); else failn=$((failn + 1)); fi
done
# The front end is parse, one library call, render: each cli/ source
# (with the cli headers it includes) imports at most three rooms besides
# core/.
incs() {
    for h in $(sed -n 's/^#include "\(cli[a-z_]*\.h\)".*/\1/p' "$1"); do incs "cli/$h"; done
    sed -n 's/^#include "matfit\/\([a-z0-9_]*\)\.h".*/\1/p' "$1"
}
for f in cli/*.c; do
    rooms=$(for inc in $(incs "$f" | sort -u); do awk -v h="$inc" '$1 == h {print $2}' "$T"; done |
            grep -v '^core$' | sort -u)
    n=$(printf '%s\n' "$rooms" | grep -c .)
    if [ "$n" -le 3 ]; then pass=$((pass + 1)); else
        failn=$((failn + 1)); echo "FAIL: $f imports $n rooms ($(echo $rooms)); at most 3" >&2; fi
done
echo "rooms: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
