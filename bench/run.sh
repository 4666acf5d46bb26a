#!/bin/sh
# make bench: matfit against the Python stack (lmfit, SciPy), side by side
# on the same data from the same starts; scaling; the reader against wc -l;
# the batch pipeline's wall time and peak memory; callgrind instruction
# counts.  Prints a table and writes bench/RESULTS.md.  `run.sh --table`
# only tabulates again the measurements of the last run (build/bench).
TABLE_ONLY=""
[ "$1" = "--table" ] && { TABLE_ONLY=1; shift; }
M=${1:-build/matfit}
B=build/bench
mkdir -p "$B"
if [ -z "$TABLE_ONLY" ]; then
REF=datasets/cpla-ref
# The batch of the pipeline benchmark: the reference batch's files, its 50
# tensile specimens sampled to ~5,000 rows each (about 245,000 tensile
# rows, the shape of a real batch), made by the same generator.
SHAPE="$B/shape"
GEN=$(dirname "$M")/gen_reference
"$GEN" "$SHAPE" --tensile-hz 74 || { echo "bench: cannot make the benchmark batch" >&2; exit 1; }
SREF="$SHAPE/cpla-ref"
TRE=${MATFIT_SHARED:-../shared}/external/treloar
"$B/bench" "$REF" "$TRE" > "$B/matfit.jsonl" || { echo "bench: the C benchmarks failed" >&2; exit 1; }
# every fit on one recording of 10^4, 10^5, 10^6 and 5x10^6 rows
# (BENCH_ROWS lowers the top for a quick look)
"$B/bench" rows "${BENCH_ROWS:-5000000}" >> "$B/matfit.jsonl" || { echo "bench: the rows scaling failed" >&2; exit 1; }
# the Python package's cost over the library: one fit of 1000 points (the
# cheapest, a resistance sweep) through the package and through the same
# library calls in C
API="$B/api_resistance_1000.csv"
if /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
    /usr/bin/python3 bench/python_api.py make "$API" &&
    "$B/bench" api "$API" resistivity >> "$B/matfit.jsonl" &&
    MATFIT_LIBRARY="$(dirname "$M")/libmatfit.so.0" /usr/bin/python3 bench/python_api.py "$API" \
        resistivity >> "$B/matfit.jsonl" || echo "bench: the Python API timing failed" >&2
fi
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
done
# the pipeline: the reference batch through every fit to the parameter file
# (--params-only: the stages of the Python pipeline), and --no-report (with
# the actuator model and the diagnosis besides); timed around the process by
# Python's perf_counter (a shell's `date` costs more than the batch), peak
# memory by wait4, the same way for the Python pipeline
PYTHONPATH=bench /usr/bin/python3 - "$M" "$SREF" "$TRE" "$B" <<'PY' || { echo "bench: the pipeline timing failed" >&2; exit 1; }
import json, os, statistics, subprocess, sys, time
import timing
M, REF, TRE, B = sys.argv[1:5]
def run(cmd, reps):
    t, rss = timing.run(cmd, reps)
    if t is None:
        sys.exit(f"bench: {' '.join(cmd)} failed")
    return t, rss
nfiles = sum(f.endswith(".csv") for _, _, fs in os.walk(REF) for f in fs)
# the tensile rows of the batch (its shape: ~5,000 per specimen)
trows = 0
for f in os.listdir(os.path.join(REF, "tensile")):
    with open(os.path.join(REF, "tensile", f)) as fh:
        trows += sum(1 for l in fh if l[:1].isdigit() or l[:1] == "-")
with open(f"{B}/matfit.jsonl", "a") as out:
    # the reader on 1, 10 and 100 MB (`matfit info` reads and checks every
    # row), beside `wc -l` on the same file as the floor
    for mb in (1, 10, 100):
        f = f"{B}/reader_{mb}MB.csv"
        reps = 5 if mb < 100 else 3
        t, _ = run([M, "info", f], reps)
        w, _ = run(["wc", "-l", f], reps)
        out.write(json.dumps({"bench": f"reader_{mb}MB", "median_s": t, "wc_s": w,
                              "mb": mb}) + "\n")
    # the pipeline and the Python pipeline interleaved, round by round, so
    # that a machine whose speed drifts (a shared VM) weighs on both alike
    try:
        import lmfit, scipy  # noqa: F401
        have_py = True
    except ImportError:
        have_py = False
    cmds = {"batch_pipeline": [M, "batch", "--params-only", REF, "-o", f"{B}/batch"],
            "batch_no_report": [M, "batch", "--no-report", REF, "-o", f"{B}/batch"]}
    pycmd = ["/usr/bin/python3", "bench/python_fits.py", REF, TRE, "--pipeline"]
    for c in cmds.values():
        run(c, 3)  # warm the page cache
    ts = {k: [] for k in cmds}
    rss = {k: 0 for k in cmds}
    pts, prss = [], 0
    for _ in range(7):
        for k, c in cmds.items():
            t, r = run(c, 3)
            ts[k].append(t)
            rss[k] = max(rss[k], r)
        if have_py:
            t, r = run(pycmd, 1)
            pts.append(t)
            prss = max(prss, r)
    # the bending chain's Monte Carlo: 10^4 draws of one configuration
    # (heating to the hinge temperature, the section, the joints) with
    # every parameter's covariance, on the parameter file just made
    mc = [M, "predict", "bending", "--params", f"{B}/batch/params.json", "--pressure", "24",
          "--active", "123", "--uncertainty", "mc", "--draws", "10000", "--json"]
    t, _ = run(mc, 5)
    out.write(json.dumps({"bench": "predict_bending_mc_10k", "median_s": t}) + "\n")
    # 10^5 draws: the wall time beside the CPU time the process used (both
    # cores busy: CPU / wall near 2)
    mc5 = mc[:mc.index("--draws") + 1] + ["100000"] + mc[mc.index("--draws") + 2:]
    t0 = time.perf_counter()
    p = subprocess.Popen(mc5, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    out.write(json.dumps({"bench": "predict_bending_mc_100k", "median_s": wall,
                          "cpu_s": ru.ru_utime + ru.ru_stime}) + "\n")
    # a design with three varied dimensions and two targets (matfit design)
    dz = [M, "design", "--params", f"{B}/batch/params.json", "--target",
          "steady_current_A=0.05", "--target", "time_to_tg_s=60", "--vary",
          "hinge_width_mm=2:10", "--vary", "hinge_thickness_mm=0.5:2", "--vary", "voltage=6:15",
          "--json"]
    t, _ = run(dz, 3)
    out.write(json.dumps({"bench": "design_3dims_2targets", "median_s": t}) + "\n")
    for k in cmds:
        out.write(json.dumps({"bench": k, "median_s": statistics.median(ts[k]),
                              "peak_rss_kB": rss[k], "files": nfiles,
                              "tensile_rows": trows}) + "\n")
if not have_py:
    sys.exit(0)
with open(f"{B}/python.jsonl", "a") as out:
    out.write(json.dumps({"bench": "batch_pipeline", "median_s": statistics.median(pts),
                          "peak_rss_kB": prss, "reps": len(pts)}) + "\n")
PY
# every fit kind on one file of 10^4, 10^5 and 10^6 rows (BENCH_SIDE_ROWS
# lowers the top), the whole matfit process beside the whole notebook
# process (bench/python_rows.py: loadtxt and curve_fit, least_squares or
# polyfit on the same model), medians and peak RSS; and the reader alone
# (`matfit info`) beside loadtxt on the 10^6-row DSC file
if /usr/bin/python3 -c 'import scipy' 2>/dev/null; then
PYTHONPATH=bench /usr/bin/python3 - "$M" "$B" "${BENCH_SIDE_ROWS:-1000000}" <<'PY' || echo "bench: the side-by-side rows failed" >&2
import json, os, subprocess, sys
from timing import run
M, B, top = sys.argv[1], sys.argv[2], int(float(sys.argv[3]))
gen = os.path.join(B, "bench")
cmd = {"dsc": "dsc", "tma": "tma", "resistivity": "resistivity", "joule": "joule",
       "tensile": "modulus", "ogden": "ogden"}
mf = open(f"{B}/matfit.jsonl", "a")
py = open(f"{B}/python.jsonl", "a")
for kind, sub in cmd.items():
    for rows in (10000, 100000, 1000000):
        if rows > top:
            continue
        f = f"{B}/side_{kind}_{rows}.csv"
        if not os.path.exists(f):
            subprocess.run([gen, "write", kind, str(rows), f], check=True)
        reps = 3 if rows < 1000000 else 1
        name = f"side_{kind}_{rows}"
        t, r = run([M, sub, "-q", f], reps)
        pt, pr = run(["/usr/bin/python3", "bench/python_rows.py", kind, f], reps)
        if t is not None:
            mf.write(json.dumps({"bench": name, "median_s": t, "peak_rss_kB": r, "rows": rows}) + "\n")
        else:
            mf.write(json.dumps({"bench": name + "_failed", "median_s": 0, "rows": rows}) + "\n")
        if pt is not None:
            py.write(json.dumps({"bench": name, "median_s": pt, "peak_rss_kB": pr}) + "\n")
        mf.flush(); py.flush()
f = f"{B}/side_dsc_{min(top, 1000000)}.csv"
mb = os.path.getsize(f) / 1e6
t, r = run([M, "info", "-q", f], 3)
pt, pr = run(["/usr/bin/python3", "bench/python_rows.py", "read", f], 3)
# the numbers the file holds: three columns of doubles
with open(f) as fh:
    n = sum(1 for l in fh if l[:1].isdigit() or l[:1] == "-")
mf.write(json.dumps({"bench": "read_contract", "median_s": t, "peak_rss_kB": r, "mb": mb,
                     "data_kB": n * 3 * 8 / 1024}) + "\n")
if pt is not None:
    py.write(json.dumps({"bench": "read_contract", "median_s": pt, "peak_rss_kB": pr}) + "\n")
# the same numbers as a generic export (no metadata, an instrument's
# header), read with the metadata given on the command line
fx = f"{B}/side_dsc_export.csv"
with open(f) as src, open(fx, "w") as dst:
    for l in src:
        if l.startswith("#"):
            continue
        if l[:1].isalpha():
            l = "Time (s),Temperature (C),Heat Flow (mW)\n"
        dst.write(l)
t, r = run([M, "info", "-q", "--kind", "dsc", "--meta", "mass_mg=8", "--meta", "rate_C_per_min=10",
            fx], 3)
mf.write(json.dumps({"bench": "read_export", "median_s": t, "peak_rss_kB": r,
                     "mb": os.path.getsize(fx) / 1e6, "data_kB": n * 3 * 8 / 1024}) + "\n")
PY
fi
if command -v valgrind >/dev/null 2>&1; then
    # the benchmark batch, both threads counted (one process)
    rm -f "$B"/callgrind.*.out
    valgrind --tool=callgrind --callgrind-out-file="$B/callgrind.%p.out" "$M" batch --params-only "$SREF" -o "$B/batch" > /dev/null 2>&1
fi
fi # the measurements
ir=""
ls "$B"/callgrind.*.out > /dev/null 2>&1 &&
    ir=$(cat "$B"/callgrind.*.out | awk '/^summary:|^totals:/ {s += $2} END {if (s) printf "%.0f\n", s}')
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
        extra = (f"`batch --params-only` on the benchmark batch: {r['files']} files, "
                 f"{r.get('tensile_rows', 0):,} tensile rows, two threads, peak RSS "
                 f"{r['peak_rss_kB'] / 1024:.1f} MB")
        if p:
            extra += f" (Python {p['peak_rss_kB'] / 1024:.1f} MB; its DSC is read, not analysed)"
    if name == "batch_no_report":
        extra = "`batch --no-report`: also the actuator model and the diagnosis of the 4 Joule recordings"
        if p:
            extra += f"; {p['median_s'] / r['median_s']:.1f}x the Python pipeline"
    if "samples" in r:
        extra = f"{r['samples']} samples"
    if name.startswith("rows_"):
        extra = f"{r['rows']} rows"
    if name.startswith("side_") or name in ("read_contract", "read_export"):
        extra = (f"{r['rows']:,} rows, " if "rows" in r else f"{r['mb']:.1f} MB, {r['mb'] / r['median_s']:.0f} MB/s, ") + \
                f"peak RSS {r['peak_rss_kB'] / 1024:.1f} MB" + \
                (f" vs {p['peak_rss_kB'] / 1024:.1f} MB" if p else "")
    if name.endswith("_failed"):
        continue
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
    md.append(f"Instruction count of `matfit batch --params-only` on the benchmark batch "
              f"(valgrind --tool=callgrind, both threads, the portable SHA-256): {int(ir):,}.")
md += ["", "Goals (issues): the batch pipeline (reading, every fit, the parameter file) on the "
       "benchmark batch (the reference batch with ~5,000 rows per tensile specimen) at least 20x "
       "the Python pipeline, and with the actuator model and the diagnosis (--no-report) at "
       "least 15x, the Python package's overhead over the C library under 1 ms for a fit on 1000 "
       "points, Monte Carlo intervals of 10^4 draws of the bending chain under 1 s, each fit "
       "at least as fast as SciPy's "
       "curve_fit, a 1000-sample diagnosis under 0.5 s, and with the second-mechanism search "
       "and the detection limits still under 0.5 s, cost linear in the points, every "
       "fit linear or n log n in rows up to 5 M rows.", ""]
# the goals, judged from this run's numbers
def med(name, side=res):
    r = side.get(name)
    return r["median_s"] if r else None
verdict = []
bp, pp = med("batch_pipeline"), med("batch_pipeline", py)
if bp is not None:
    ok = pp is not None and pp / bp >= 20
    verdict.append(f"- pipeline: {bp * 1e3:.1f} ms" + (f", {pp / bp:.1f}x Python" if pp else "")
                   + (" — met" if ok else " — NOT met"))
bn = med("batch_no_report")
if bn is not None and pp:
    verdict.append(f"- with the actuator model and the diagnosis: {bn * 1e3:.1f} ms, "
                   f"{pp / bn:.1f}x Python" + (" — met" if pp / bn >= 15 else " — NOT met"))
slow = [n for n in ("et_logistic", "tma_segmented", "ogden2_treloar_lm20", "ogden3_treloar_lm20",
                    "joule_fit") if med(n) and med(n, py) and med(n, py) < med(n)]
verdict.append("- every fit at least as fast as SciPy: " + ("met" if not slow else "NOT met: " + ", ".join(slow)))
d1 = med("diagnose_x1")
if d1 is not None:
    verdict.append(f"- 1000-sample diagnosis: {d1 * 1e3:.1f} ms" + (" — met" if d1 < 0.5 else " — NOT met"))
for name, what in (("diagnose_full_pair", "two effects at once, named as the pair"),
                   ("diagnose_full_clean", "a clean recording")):
    d = med(name)
    if d is not None:
        verdict.append(f"- 1000-sample diagnosis with the second-mechanism search and the "
                       f"detection limits, {what} (verdict {res[name].get('verdict')}): "
                       f"{d * 1e3:.1f} ms" + (" — met" if d < 0.5 else " — NOT met"))
d5 = med("diagnose_full_pair_5000")
if d5 is not None:
    verdict.append(f"- 5000-sample diagnosis with two effects, the pair search and the "
                   f"detection limits, on 2 cores (verdict "
                   f"{res['diagnose_full_pair_5000'].get('verdict')}): {d5:.2f} s"
                   + (" — met" if d5 < 1 else " — NOT met (goal 1 s)"))
for base in ("joule_fit", "diagnose"):
    t = [med(f"{base}_x{m}") for m in (1, 2, 4, 8)]
    if all(t):
        steps = ", ".join(f"{t[i + 1] / t[i]:.2f}" for i in range(3))
        verdict.append(f"- {base}: 8x the points, {t[3] / t[0]:.1f}x the time "
                       f"(each doubling: {steps})")
# every fit in rows: the time per row from 10^5 rows up, against 10^4..10^5
for kind in ("dsc", "tma", "resistivity", "joule", "tensile", "ogden"):
    pts = sorted((r["rows"], r["median_s"]) for r in mf
                 if r["bench"].startswith(f"rows_{kind}_") and "rows" in r)
    if len(pts) < 3:
        continue
    failed = [r for r in mf if r["bench"].startswith(f"rows_{kind}_") and r["bench"].endswith("_failed")]
    import math
    # the scaling exponent of each step, log(time ratio)/log(rows ratio):
    # 1 for a linear cost, 2 for a quadratic one; the top step decides
    # (exponents a little above 1 there are the memory hierarchy: the
    # Jacobian's n x p arrays and GSL's copies of them leave the caches and
    # fault in fresh pages)
    ex = [math.log(pts[i + 1][1] / pts[i][1]) / math.log(pts[i + 1][0] / pts[i][0])
          for i in range(len(pts) - 1)]
    steps = ", ".join(f"{pts[i + 1][1] / pts[i][1]:.1f}x for {pts[i + 1][0] / pts[i][0]:.0f}x"
                      for i in range(len(pts) - 1))
    lin = ex[-1] <= 1.5
    verdict.append(f"- {kind}: {pts[0][0]:,} to {pts[-1][0]:,} rows, {pts[-1][1]:.3g} s at the top "
                   f"({steps}; exponents " + ", ".join(f"{e:.2f}" for e in ex) + ") — "
                   + ("linear (top exponent at most 1.5)" if lin and not failed
                      else "NOT linear" if not failed else "a fit FAILED"))
m5 = res.get("predict_bending_mc_100k")
if m5:
    use = m5["cpu_s"] / m5["median_s"]
    # one core busy is CPU/wall <= 1; both, up to 2 (the draws' setup and
    # the percentiles are serial)
    verdict.append(f"- Monte Carlo, 10^5 draws of the bending chain: {m5['median_s']:.2f} s wall, "
                   f"{m5['cpu_s']:.2f} s CPU ({use:.2f} cores busy)"
                   + (" — met (both cores)" if use >= 1.3 else " — NOT met (one core)"))
mc = med("predict_bending_mc_10k")
if mc is not None:
    verdict.append(f"- Monte Carlo intervals, 10^4 draws of the bending chain: {mc:.3f} s "
                   "(the whole process)" + (" — met (under 1 s)" if mc < 1 else " — NOT met"))
dz = med("design_3dims_2targets")
if dz is not None:
    verdict.append(f"- a design, three varied dimensions and two targets: {dz:.2f} s (the whole "
                   "process)" + (" — met (under 10 s)" if dz < 10 else " — NOT met"))
for how in ("path", "arrays"):
    c, p = med(f"api_resistivity_c_{how}"), med(f"api_resistivity_py_{how}")
    if c and p:
        over = p - c
        verdict.append(f"- the Python package, a fit of 1000 points from {how}: {p * 1e3:.3f} ms "
                       f"against {c * 1e3:.3f} ms for the same library calls in C, an overhead of "
                       f"{over * 1e3:.3f} ms" + (" — met (under 1 ms)" if over < 1e-3 else
                                                " — NOT met"))
# large files, the whole process side by side (issue: every fit at least
# 2x its numpy/SciPy equivalent at 10^4-10^6 rows with less memory; the
# reader at 300 MB/s or more holding at most twice its numbers)
for r in mf:
    name = r["bench"]
    if name.endswith("_failed") and name.startswith("side_"):
        verdict.append(f"- {name[5:-7]}: matfit FAILED on the file")
    if not name.startswith("side_") or name.endswith("_failed"):
        continue
    p = py.get(name)
    if not p:
        continue
    ratio = p["median_s"] / r["median_s"]
    ok = ratio >= 2 and r["peak_rss_kB"] < p["peak_rss_kB"]
    verdict.append(f"- {name[5:]}: matfit {r['median_s']:.3g} s, {r['peak_rss_kB'] / 1024:.0f} MB; "
                   f"numpy/SciPy {p['median_s']:.3g} s, {p['peak_rss_kB'] / 1024:.0f} MB; "
                   f"{ratio:.1f}x" + (" — met" if ok else " — NOT met (goal 2x, less memory)"))
re_ = res.get("read_export")
if re_:
    rate = re_["mb"] / re_["median_s"]
    mem = re_["peak_rss_kB"] / re_["data_kB"]
    verdict.append(f"- the reader, `matfit info` on the same numbers as a {re_['mb']:.1f} MB generic "
                   f"export: {rate:.0f} MB/s, peak RSS {mem:.2f}x the doubles it holds"
                   + (" — met" if rate >= 300 and mem <= 2 else " — NOT met (goal 300 MB/s, 2x)"))
rc = res.get("read_contract")
if rc:
    rate = rc["mb"] / rc["median_s"]
    mem = rc["peak_rss_kB"] / rc["data_kB"]
    p = py.get("read_contract")
    verdict.append(f"- the reader, `matfit info` on a {rc['mb']:.1f} MB contract file: {rate:.0f} MB/s, "
                   f"peak RSS {mem:.2f}x the doubles it holds"
                   + (f" (loadtxt {p['median_s']:.3g} s, {p['peak_rss_kB'] / 1024:.0f} MB)" if p else "")
                   + (" — met" if rate >= 300 and mem <= 2 else " — NOT met (goal 300 MB/s, 2x)"))
a, b = med("tensile_x10"), med("tensile_x1000")
if a and b:
    verdict.append(f"- tensile: 100x the specimens, {b / a:.1f}x the time")
md += verdict
open("bench/RESULTS.md", "w").write("\n".join(md) + "\n")
PY
