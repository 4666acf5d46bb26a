#!/bin/sh
# Smoke runs of the fuzz targets: SECONDS each, on a scratch copy of the
# seed corpus the target names (libFuzzer adds what it finds to its first
# corpus folder: the committed seeds stay as they are).  Prints a closing
# "N passed, N failed" line.
secs=$1; shift
pass=0; failn=0
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
for t in "$@"; do
    name=$(basename "$t")
    case $name in
        fuzz_dataset|fuzz_fits) seeds="tests/fuzz/corpus_dataset tests/fuzz/corpus_import" ;;
        fuzz_import) seeds="tests/fuzz/corpus_import" ;;
        fuzz_params) seeds="tests/fuzz/corpus_params tests/data" ;;
        fuzz_json) seeds="tests/fuzz/corpus_json" ;;
        *) seeds="" ;;
    esac
    mkdir -p "$T/$name"
    for d in $seeds; do cp "$d"/* "$T/$name/" 2>/dev/null; done
    if "$t" -max_total_time="$secs" -max_len=4096 -timeout=20 -rss_limit_mb=2048 \
        -artifact_prefix="$T/$name-" "$T/$name" > "$T/$name.log" 2>&1; then
        pass=$((pass + 1))
        grep -h '^Done' "$T/$name.log" | sed "s|^|$name: |" >&2
    else
        failn=$((failn + 1))
        echo "FAIL: $name" >&2
        grep -E 'ERROR|SUMMARY|runtime error' "$T/$name.log" | head -20 >&2
        ls "$T"/"$name"-* >&2 2>/dev/null
    fi
done
echo "fuzz: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
