#!/bin/sh
# make bench: matfit against the Python stack (lmfit, SciPy), side by side
# on the same data from the same starts; scaling; the reader against wc -l;
# the batch pipeline's wall time and peak memory; callgrind instruction
# counts.  Prints a table and writes bench/RESULTS.md.
M=${1:-build/matfit}
B=build/bench
mkdir -p "$B"
REF=datasets/cpla-ref
TRE=${MATFIT_SHARED:-../shared}/external/treloar
"$B/bench" "$REF" "$TRE" > "$B/matfit.jsonl" || { echo "bench: the C benchmarks failed" >&2; exit 1; }
if /usr/bin/python3 -c 'import lmfit, scipy' 2>/dev/null; then
    /usr/bin/python3 bench/python_fits.py "$REF" "$TRE" > "$B/python.jsonl" 2> "$B/python.err" ||
        echo "bench: the Python side failed (see $B/python.err)" >&2
else
    echo "bench: python3-lmfit and python3-scipy are not installed (make bench installs them as root)" >&2
    : > "$B/python.jsonl"
fi
# the reader on 1, 10, 100 MB files, against wc -l
for mb in 1 10 100; do
    f="$B/reader_${mb}MB.csv"
    [ -s "$f" ] || awk -v mb="$mb" 'BEGIN {
        print "# test = joule"; print "# length_mm = 10"; print "# width_mm = 10"
        print "# thickness_mm = 2"; print "# density_kg_m3 = 1210"; print "# ambient_C = 22"
        print "time_s,current_A,voltage_V,temperature_C"
        n = int(mb * 1048576 / 40)
        for (i = 0; i < n; i++) printf "%.3f,0.05,%.5f,%.4f\n", i * 0.1, 12.5 + (i % 97) / 1000, 22 + (i % 1000) / 10 }' > "$f"
    s=$(date +%s.%N); "$M" info "$f" > /dev/null; e=$(date +%s.%N)
    w0=$(date +%s.%N); wc -l "$f" > /dev/null; w1=$(date +%s.%N)
    echo "{\"bench\": \"reader_${mb}MB\", \"median_s\": $(echo "$e $s" | awk '{print $1 - $2}'), \"wc_s\": $(echo "$w1 $w0" | awk '{print $1 - $2}'), \"mb\": $mb}" >> "$B/matfit.jsonl"
done
# the pipeline: the reference batch through every fit to the parameter file
best=""
for i in 1 2 3 4 5; do
    s=$(date +%s.%N); "$M" batch --no-report "$REF" -o "$B/batch" > /dev/null 2>&1; e=$(date +%s.%N)
    best="$best $(echo "$e $s" | awk '{print $1 - $2}')"
done
med=$(echo $best | tr ' ' '\n' | sort -g | sed -n 3p)
rss=$(/usr/bin/time -v "$M" batch --no-report "$REF" -o "$B/batch" 2>&1 >/dev/null | awk -F: '/Maximum resident/ {print $2 + 0}')
echo "{\"bench\": \"batch_pipeline\", \"median_s\": $med, \"peak_rss_kB\": ${rss:-0}, \"files\": $(find "$REF" -name '*.csv' | wc -l)}" >> "$B/matfit.jsonl"
# the same stages in one Python process
if /usr/bin/python3 -c 'import lmfit, scipy' 2>/dev/null; then
    pt=""
    for i in 1 2 3; do
        s=$(date +%s.%N); /usr/bin/python3 bench/python_fits.py "$REF" "$TRE" --pipeline; e=$(date +%s.%N)
        pt="$pt $(echo "$e $s" | awk '{print $1 - $2}')"
    done
    pmed=$(echo $pt | tr ' ' '\n' | sort -g | sed -n 2p)
    prss=$(/usr/bin/time -v /usr/bin/python3 bench/python_fits.py "$REF" "$TRE" --pipeline 2>&1 >/dev/null | awk -F: '/Maximum resident/ {print $2 + 0}')
    echo "{\"bench\": \"batch_pipeline\", \"median_s\": $pmed, \"peak_rss_kB\": ${prss:-0}, \"reps\": 3}" >> "$B/python.jsonl"
fi
ir=""
if command -v valgrind >/dev/null 2>&1; then
    valgrind --tool=callgrind --callgrind-out-file="$B/callgrind.out" "$M" batch --no-report "$REF" -o "$B/batch" > /dev/null 2>&1
    ir=$(awk '/^summary:|^totals:/ {print $2; exit}' "$B/callgrind.out")
fi
/usr/bin/python3 - "$B" "$ir" <<'PY' || awk 'BEGIN{print "bench: python3 is needed to tabulate"}'
import json, sys, platform, os, subprocess
B, ir = sys.argv[1], sys.argv[2]
mf = [json.loads(l) for l in open(f"{B}/matfit.jsonl") if l.strip()]
py = {}
for l in open(f"{B}/python.jsonl"):
    if l.strip():
        r = json.loads(l); py[r["bench"]] = r
cpu = ""
try:
    cpu = [l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")][0]
except Exception:
    pass
rows = ["| benchmark | matfit (s) | lmfit/SciPy (s) | ratio | same answer |", "|---|---|---|---|---|"]
def agree(a, b):
    pa, pb = a.get("parameters"), b.get("parameters")
    if not pa or not pb:
        return "n/a"
    worst = max(abs(pa[k] - pb[k]) / max(abs(pb[k]), 1e-300) for k in pa if k in pb)
    return ("yes" if worst <= 1e-6 else "NO") + f" (max rel. diff {worst:.1e})"
res = {r["bench"]: r for r in mf}
for r in mf:
    name = r["bench"]
    if name.endswith("_result"):
        continue
    p = py.get(name)
    other = res.get(name + "_result", r)
    extra = ""
    if name.startswith("ogden") and p:
        extra = f"rel. rms {other.get('relative_rms', float('nan')):.4f} vs {p['parameters']['relative_rms']:.4f}"
    elif p:
        extra = agree(other if "parameters" in other else r, p)
    if name.startswith("reader"):
        extra = f"{r['mb'] / r['median_s']:.0f} MB/s; wc -l {r['wc_s']:.3f} s"
    if name == "batch_pipeline":
        extra = f"{r['files']} files, peak RSS {r['peak_rss_kB'] / 1024:.1f} MB"
        if p:
            extra += f" (Python {p['peak_rss_kB'] / 1024:.1f} MB; its DSC is read, not analysed)"
    if "samples" in r:
        extra = f"{r['samples']} samples"
    if "rows_each" in r:
        extra = f"{r['rows_each']} rows each"
    ratio = f"{p['median_s'] / r['median_s']:.1f}x" if p else ""
    rows.append(f"| {name} | {r['median_s']:.4g} | {p['median_s']:.4g} | {ratio} | {extra} |" if p
                else f"| {name} | {r['median_s']:.4g} | | | {extra} |")
if "python_import" in py:
    rows.append(f"| python_import (numpy, lmfit, scipy) | | {py['python_import']['median_s']:.3g} | | |")
table = "\n".join(rows)
print(table)
if ir:
    print(f"\ncallgrind: {int(ir):,} instructions for the batch pipeline")
md = ["# matfit benchmarks", "",
      f"Machine: {platform.machine()}, {os.cpu_count()} cores, {cpu}; {platform.platform()}.",
      "Produced by `make bench` (bench/run.sh); medians over repeated runs.", "", table, ""]
if ir:
    md.append(f"Instruction count of `matfit batch --no-report datasets/cpla-ref` "
              f"(valgrind --tool=callgrind): {int(ir):,}.")
md += ["", "Goals (issue): the batch pipeline under 50 ms, each fit at least as fast as "
       "SciPy's curve_fit, a 1000-sample diagnosis under 0.5 s, cost linear in the points. "
       "The table says where matfit stands."]
open("bench/RESULTS.md", "w").write("\n".join(md) + "\n")
PY
