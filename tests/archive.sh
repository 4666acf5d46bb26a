#!/bin/sh
# The lot archive through the command line (docs/ARCHIVE.md), on SQLite
# and, where Debian's postgresql is installed (make deps installs it), on
# a PostgreSQL server this script starts in a scratch folder and stops:
# many processes adding at once, the same lot twice, list, show, export,
# trend with a known step, the gate of a new lot against the history,
# removal with its reason, usage and input errors; on SQLite as well a
# kill -9 during add (the database never corrupt, a lot whole or absent)
# and an archive of schema version 1 migrated.
# Usage: tests/archive.sh MATFIT [PYTHON]; prints "archive: N passed, N failed".
M=$1; PY=${2:-python3}
case "$M" in /*) ;; *) M="$(pwd)/$M" ;; esac
HERE=$(cd "$(dirname "$0")" && pwd)
T=$(mktemp -d /tmp/mf_archive_sh.XXXXXX)
PGDIR=""
cleanup() {
    if [ -n "$PGDIR" ]; then pg_as "$PGBIN/pg_ctl" -D "$PGDIR/data" -m immediate stop >/dev/null 2>&1; fi
    rm -rf "$T"
}
trap cleanup EXIT
pass=0; failn=0
ok() { pass=$((pass + 1)); }
bad() { failn=$((failn + 1)); echo "FAIL: $*" >&2; }
expect() { # expect RC DESCRIPTION -- command...
    want=$1; what=$2; shift 3
    "$@" > "$T/out" 2> "$T/err"; got=$?
    if [ "$got" -eq "$want" ]; then ok; else bad "$what: exit $got, expected $want ($(head -c 300 "$T/err"))"; fi
}
has() { # has FILE TEXT DESCRIPTION
    if grep -q -- "$2" "$1"; then ok; else bad "$3: '$2' not in $(head -c 300 "$1")"; fi
}
mkdir -p "$T/lots" "$T/more"
$PY "$HERE/archive_lots.py" "$HERE/../datasets/cpla-ref.reference.json" "$T/lots" 30 20 1.5 1 ||
    { echo "archive: 0 passed, 1 failed"; exit 1; }
$PY "$HERE/archive_lots.py" "$HERE/../datasets/cpla-ref.reference.json" "$T/more" 40 99 0 2 ||
    { echo "archive: 0 passed, 1 failed"; exit 1; }

# The suite on one archive (a file or a postgresql:// URI).
suite() {
    DB=$1; E=$2
    # 30 processes at once, then ten of them again at once
    pids=""
    for f in "$T"/lots/p*.json; do "$M" archive add --db "$DB" "$f" > "$f.$E.out" 2>&1 & pids="$pids $!"; done
    nfail=0; for p in $pids; do wait "$p" || nfail=$((nfail + 1)); done
    [ "$nfail" -eq 0 ] && ok || bad "$E: $nfail of 30 concurrent adds failed ($(cat "$T"/lots/*.$E.out | grep -v added | head -3))"
    pids=""
    for f in "$T"/lots/p0*.json; do "$M" archive add --db "$DB" "$f" > "$f.$E.again" 2>&1 & pids="$pids $!"; done
    nfail=0; for p in $pids; do wait "$p" || nfail=$((nfail + 1)); done
    [ "$nfail" -eq 0 ] && ok || bad "$E: adding a lot again failed"
    cat "$T"/lots/p0*.json.$E.again > "$T/again"
    [ "$(grep -c 'already on record' "$T/again")" -eq 10 ] && ok || bad "$E: a lot added twice is not said once on record"
    expect 0 "$E list" -- "$M" archive list --db "$DB" --json
    n=$($PY -c 'import json,sys; print(len(json.load(open(sys.argv[1]))))' "$T/out")
    [ "$n" = 30 ] && ok || bad "$E: $n lots listed, expected 30"
    first=$($PY -c 'import json,sys; print(json.load(open(sys.argv[1]))[0]["lot"])' "$T/out")
    [ "$first" = L00 ] && ok || bad "$E: the list is not in test order (first $first)"
    expect 0 "$E show" -- "$M" archive show --db "$DB" L07
    has "$T/out" "operator op1" "$E show: the operator"
    has "$T/out" "tg_dsc" "$E show: the quantities"
    expect 0 "$E export" -- "$M" archive export --csv --db "$DB"
    rows=$(wc -l < "$T/out")
    [ "$rows" -eq $((1 + 30 * 15 + 30 * 4 * 25)) ] || [ "$rows" -gt 300 ] && ok || bad "$E export: $rows lines"
    has "$T/out" "^lot,id,date,operator,status,material,quantity,parameter,value,stderr" "$E export header"
    # the step of 1.5 degC from L20: out of control, located
    expect 1 "$E trend with a step" -- "$M" trend tg_dsc --db "$DB" --svg "$T/chart.$E.svg"
    has "$T/out" "step located before lot L2[01]" "$E trend: the step"
    has "$T/out" "OUT OF CONTROL" "$E trend verdict"
    $PY -c 'import sys,xml.dom.minidom as m; m.parse(sys.argv[1])' "$T/chart.$E.svg" && ok || bad "$E: the chart is not well-formed SVG"
    expect 1 "$E trend of a function without --at" -- "$M" trend E --db "$DB"
    has "$T/err" "--at" "$E: the function's point asked for"
    expect 0 "$E trend of E at 25 by rule 1" -- "$M" trend E --at 25 --db "$DB" --json --rules 1
    # the step's lots removed (a new supplier), the history is in control:
    # a new lot against it, one of the process's, then one off by 3 degC
    for k in 20 21 22 23 24 25 26 27 28 29; do
        "$M" archive remove --db "$DB" "L$k" --reason "new resin supplier" > /dev/null 2>&1 || bad "$E: remove L$k"
    done
    expect 0 "$E trend after the removals" -- "$M" trend tg_dsc --db "$DB" --rules 1
    has "$T/out" "removed (not charted): L25" "$E: the removed lots listed apart"
    expect 0 "$E check an in-control lot" -- "$M" check "$T/more/p05.json" --against-history "$DB"
    has "$T/out" "IN CONTROL" "$E check verdict"
    $PY - "$T/more/p06.json" "$T/off.json" <<'PYEOF'
import json, sys
p = json.load(open(sys.argv[1])); p["quantities"]["tg_dsc"]["value"] += 3
json.dump(p, open(sys.argv[2], "w"))
PYEOF
    expect 1 "$E check a lot 3 degC off" -- "$M" check "$T/off.json" --against-history "$DB"
    has "$T/out" "tg_dsc .*OUT OF CONTROL" "$E check names the quantity"
    # removal with the reason kept
    expect 2 "$E remove without a reason" -- "$M" archive remove --db "$DB" L03
    expect 0 "$E remove" -- "$M" archive remove --db "$DB" L03 --reason "die contaminated"
    expect 1 "$E remove twice" -- "$M" archive remove --db "$DB" L03 --reason again
    has "$T/err" "already removed" "$E: removed twice said"
    expect 0 "$E show a removed lot" -- "$M" archive show --db "$DB" L03
    has "$T/out" "removed: die contaminated" "$E: the reason shown"
    expect 1 "$E show no such lot" -- "$M" archive show --db "$DB" L99
}

suite "$T/a.db" sqlite
# usage and input errors
expect 2 "archive without a subcommand" -- "$M" archive --db "$T/a.db"
expect 2 "an unknown subcommand" -- "$M" archive frob --db "$T/a.db"
expect 2 "list with an operand" -- "$M" archive list x --db "$T/a.db"
( unset MATFIT_DB; expect 2 "no archive given" -- "$M" archive list; [ "$failn" -eq 0 ] ) || failn=$((failn + 1))
MATFIT_DB="$T/a.db" expect 0 "MATFIT_DB names the archive" -- "$M" archive list
expect 1 "an archive in a missing folder" -- "$M" archive list --db "$T/no/such/dir/a.db"
has "$T/err" "no/such/dir/a.db" "the missing folder named"
expect 1 "add a file that is not a parameter file" -- "$M" archive add --db "$T/a.db" "$HERE/archive.sh"
expect 1 "add a bad date" -- "$M" archive add --db "$T/a.db" --date 2026-02-30x "$T/more/p00.json"
expect 2 "trend with bad rules" -- "$M" trend tg_dsc --db "$T/a.db" --rules 9
expect 1 "trend of no such quantity" -- "$M" trend nope --db "$T/a.db"
# add OUT/: the default archive beside the batch folder, with the fits' summaries
mkdir -p "$T/batches/b1"; cp "$T/more/p10.json" "$T/batches/b1/params.json"
printf '{"rsquared": 0.999, "summary": {"rmse": 0.01}}\n' > "$T/batches/b1/resistivity.json"
( unset MATFIT_DB; expect 0 "add a batch folder" -- "$M" archive add "$T/batches/b1" )
[ -f "$T/batches/matfit-archive.db" ] && ok || bad "the default archive is not beside the batch"
expect 0 "show the folder's lot" -- "$M" archive show --db "$T/batches/matfit-archive.db" L10 --json
has "$T/out" '"rmse"' "the fits' summary statistics recorded"

# the batch report with the lot's place in the history
expect 0 "batch --db" -- "$M" batch "$HERE/../datasets/cpla-ref" -o "$T/bout" --db "$T/a.db" -q
[ -f "$T/bout/figures/history_tg_dsc.svg" ] && ok || bad "batch --db drew no history chart of Tg"
has "$T/bout/report.html" "Lot history: tg_dsc" "the report's history section"
expect 1 "batch --db with no archive there" -- "$M" batch "$HERE/../datasets/cpla-ref" -o "$T/bout2" --db "$T/none.db" -q --no-report
has "$T/err" "no archive there" "batch says the archive is missing"
[ -f "$T/bout2/params.json" ] && ok || bad "batch --db with no archive wrote no parameter file"

# kill -9 during add: never corrupt, each lot whole or absent (the
# archive made first, so that the kills land in lots' transactions; a
# spread of delays, so that some land before, in and after them)
t0=$(date +%s%N)
expect 0 "the archive made" -- "$M" archive add --db "$T/k.db" "$T/more/p10.json"
t1=$(date +%s%N)
# the kills spread over 0 to 1.5 times one add's own duration on this
# machine (a sanitizer build or a loaded CI host is slower)
dur=$(( (t1 - t0) / 1000 ))
i=0
while [ $i -lt 24 ]; do
    f=$(printf '%s/more/p%02d.json' "$T" $((i + 11)))
    "$M" archive add --db "$T/k.db" "$f" > /dev/null 2>&1 &
    p=$!
    sleep "$(awk -v d="$dur" -v i="$i" 'BEGIN { printf "%.6f", d * 1.5 * i / 23 / 1e6 }')"
    kill -9 "$p" 2>/dev/null; wait "$p" 2>/dev/null
    i=$((i + 1))
done
$PY - "$T/k.db" <<'PYEOF' && ok || bad "a killed add left the archive corrupt or a lot in part"
import json, sqlite3, sys
c = sqlite3.connect(sys.argv[1])
assert c.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
for lid, text in c.execute("SELECT id, params FROM mf_lot"):
    nq = len(json.loads(text)["quantities"])
    got = c.execute("SELECT COUNT(*) FROM mf_quantity WHERE lot_id = ?", (lid,)).fetchone()[0]
    assert got == nq, (lid, got, nq)
orphans = c.execute("SELECT COUNT(*) FROM mf_quantity WHERE lot_id NOT IN (SELECT id FROM mf_lot)")
assert orphans.fetchone()[0] == 0
lots = c.execute("SELECT COUNT(*) FROM mf_lot").fetchone()[0]
print("kill -9: %d of 24 killed adds completed first" % (lots - 1), file=sys.stderr)
assert 1 < lots < 25, lots  # some killed in time, some not: the test saw both
PYEOF
expect 0 "the killed-into archive still takes lots" -- "$M" archive add --db "$T/k.db" "$T/more/p39.json"

# an archive of schema version 1, migrated
$PY -c 'import sqlite3,sys; c=sqlite3.connect(sys.argv[1]); c.executescript(open(sys.argv[2]).read()); c.commit()' \
    "$T/v1.db" "$HERE/data/archive_v1.sql"
expect 0 "a version-1 archive opened" -- "$M" archive list --db "$T/v1.db"
has "$T/err" "migrated from schema version 1 to 2" "the migration said"
has "$T/out" "old-b" "the old lots kept"

# PostgreSQL: a server of our own in the scratch folder
PGBIN=$(ls -d /usr/lib/postgresql/*/bin 2>/dev/null | sort -V | tail -1)
if [ -z "$PGBIN" ] || [ ! -x "$PGBIN/initdb" ]; then
    echo "archive: SKIPPED the PostgreSQL suite: Debian's postgresql is not installed (make deps installs it)" >&2
else
    pg_as() { if [ "$(id -u)" -eq 0 ]; then runuser -u postgres -- "$@"; else "$@"; fi; }
    PGDIR="$T/pg"; mkdir -p "$PGDIR"
    [ "$(id -u)" -eq 0 ] && chown postgres "$PGDIR" && chmod 755 "$T"
    PORT=$((20000 + $$ % 20000))
    if pg_as "$PGBIN/initdb" -D "$PGDIR/data" --auth=trust -U postgres > "$T/pginit" 2>&1 &&
       pg_as "$PGBIN/pg_ctl" -D "$PGDIR/data" -w -l "$PGDIR/log" \
           -o "-k $PGDIR -c listen_addresses= -p $PORT -c fsync=off" start > "$T/pgstart" 2>&1; then
        ok
        suite "postgresql:///postgres?host=$PGDIR&port=$PORT&user=postgres" postgresql
        expect 1 "a server that is not there" -- "$M" archive list --db "postgresql:///postgres?host=$PGDIR&port=$((PORT + 1))&user=postgres"
        has "$T/err" "cannot connect" "the connection failure said"
    else
        bad "the PostgreSQL server did not start: $(tail -3 "$T/pginit" "$T/pgstart" "$PGDIR/log" 2>/dev/null)"
    fi
fi
echo "archive: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
