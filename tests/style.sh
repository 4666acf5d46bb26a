#!/bin/sh
# The house's comment rule (docs/LIBRARY.md, "How the code reads"): a
# static function of 60 lines or more carries an Inputs/Returns block in
# the comment above it, as GSL's long functions do.  Prints "N passed, N
# failed".
cd "$(dirname "$0")/.." || exit 1
MAX=${STYLE_LONG:-60}
awk -v max="$MAX" '
FNR == 1 { com = ""; incom = 0; start = 0 }
/^\/\*/ { com = ""; incom = 1 }
incom { com = com " " $0; if ($0 ~ /\*\//) incom = 0; next }
/^static[^;=]*\(/ && $0 !~ /;[[:space:]]*$/ && $0 !~ /}[[:space:]]*$/ { start = FNR; name = $0; sig = com; next }
/^[a-z].*\(/ && $0 !~ /;[[:space:]]*$/ { start = 0; com = ""; next }
/^}/ && start {
    if (FNR - start >= max) {
        if (sig ~ /Inputs|Returns|Outputs/) pass++
        else { fail++; sub(/\(.*/, "", name); printf "FAIL: %s:%d: %s (%d lines) has no Inputs/Returns block\n", FILENAME, start, name, FNR - start > "/dev/stderr" }
    }
    start = 0; com = ""; next
}
/^[^ \t\/*#]/ && !start { com = "" }
END { printf "style: %d passed, %d failed\n", pass, fail; exit fail > 0 }
' core/*.c read/*.c physics/*.c fit/*.c params/*.c model/*.c diagnose/*.c archive/*.c reports/*.c pipeline/*.c cli/*.c
