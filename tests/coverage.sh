#!/bin/sh
# The predictions' 95 % intervals against the scatter of the predictions
# themselves (issue: "coverage of 95 % intervals within 85-99 % over >= 40
# replicates"): N replicate batches drawn from one truth (gen_reference
# --replicate K: the same truth, other noise), each fitted (batch
# --params-only) and run through the actuator model with its intervals
# (linearisation, the default; bending and lock also by Monte Carlo,
# bending also with the silicone's Ogden terms); for
# each output, the share of the replicates whose interval holds the mean
# prediction over all of them, held within 85-99 %, and the interval's
# standard deviation (its median half width over 1.96) within 0.67-1.5
# times the replicates' scatter: an interval is neither narrower than the
# scatter nor wider.  (The mean, not the truth's own
# prediction: the fits' models are the paper's — the linear resistivity,
# the E(T) forms — and miss the generator's curvature and hysteresis by a
# bias, the same in every replicate, that the intervals do not claim to
# hold: docs/ACTUATOR.md, "Uncertainty".)
# A second truth (gen_reference --truth other: a filament whose hinge runs
# near 110 degC, its Tg 8 K higher) holds the same bounds: the intervals
# are not tuned to the reference's values.
# usage: tests/coverage.sh build/matfit build/gen_reference [N [reference|other]]
M=$1 G=$2 N=${3:-60} TRUTH=${4:-reference}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
# the replicates differ in their materials only: the made dimensions are
# held exact (their default standard errors, a printer's tolerance, would
# widen every interval by a scatter these replicates do not have)
cat > "$T/exact.json" <<'EOF'
{"hinge_width_mm": {"value": 6, "se": 0}, "hinge_thickness_mm": {"value": 5, "se": 0},
 "hinge_length_mm": {"value": 10, "se": 0}, "sheet_thickness_mm": {"value": 5, "se": 0},
 "sheet_width_mm": {"value": 20, "se": 0}, "encap_below_mm": {"value": 2, "se": 0},
 "encap_above_mm": {"value": 2, "se": 0}}
EOF
k=1
while [ "$k" -le "$N" ]; do
    "$G" "$T/r$k" --replicate "$k" --truth "$TRUTH" >/dev/null || { echo "coverage: gen_reference failed" >&2; exit 1; }
    "$M" batch --params-only "$T/r$k/cpla-ref" -o "$T/o$k" >/dev/null 2>&1 ||
        { echo "coverage: replicate $k: batch failed" >&2; exit 1; }
    P="$T/o$k/params.json"
    { "$M" predict heating --params "$P" --geometry "$T/exact.json" --json &&
      "$M" predict bending --params "$P" --geometry "$T/exact.json" --pressure 24 --active 1,123 --json &&
      "$M" predict lock --params "$P" --geometry "$T/exact.json" --json &&
      "$M" predict bending --params "$P" --geometry "$T/exact.json" --pressure 24 --active 1,123 --json \
          --uncertainty mc --draws 2000 --seed "$k" &&
      "$M" predict lock --params "$P" --geometry "$T/exact.json" --json --uncertainty mc --draws 2000 --seed "$k" &&
      "$M" predict bending --params "$P" --geometry "$T/exact.json" --pressure 24 --active 1,123 --json --nonlinear; } \
        > "$T/p$k.json" 2>/dev/null ||
        { echo "coverage: replicate $k: predict failed" >&2; exit 1; }
    rm -rf "$T/r$k" "$T/o$k"
    k=$((k + 1))
done
/usr/bin/python3 - "$T" "$N" <<'PY'
import json, statistics, sys
T, N = sys.argv[1], int(sys.argv[2])
dec = json.JSONDecoder()
def docs(path):
    s, i, out = open(path).read(), 0, []
    while i < len(s):
        while i < len(s) and s[i].isspace():
            i += 1
        if i < len(s):
            d, i = dec.raw_decode(s, i)
            out.append(d)
    return out
samples = {}
for k in range(1, N + 1):
    heat, bend, lock, bend_mc, lock_mc, bend_nl = docs(f"{T}/p{k}.json")
    out = {}
    for key in ("steady_C", "surface_C", "steady_current_A", "time_to_tg_s", "cooling_time_s"):
        out["heating " + key] = (heat[key], heat[key + "_ci95"])
    for how, b, l in (("", bend, lock), (" (mc)", bend_mc, lock_mc)):
        out["bending hinge_temperature_C" + how] = (b["hinge_temperature_C"], b["hinge_temperature_C_ci95"])
        for r in b["rows"]:
            out[f"bending {r['active']} joint1{how}"] = (r["joint_deg"][0], r["joint_deg_ci95"][0])
            out[f"bending {r['active']} tip_angle{how}"] = (r["tip_angle_deg"], r["tip_angle_deg_ci95"])
        out["lock locked joint1" + how] = (l["locked_joint_deg"][0], l["locked_joint_deg_ci95"][0])
        out["lock max_payload_g" + how] = (l["max_payload_g"], l["max_payload_g_ci95"])
    # the Ogden section balance: the silicone's terms with their covariance
    for r in bend_nl["rows"]:
        out[f"bending {r['active']} joint1 (ogden)"] = (r["joint_deg"][0], r["joint_deg_ci95"][0])
    for name, v in out.items():
        samples.setdefault(name, []).append(v)
bad = 0
for name, vs in samples.items():
    mean = sum(v for v, _ in vs) / len(vs)
    cover = sum(1 for _, ci in vs if ci and ci[0] <= mean <= ci[1]) / len(vs)
    sd = statistics.pstdev([v for v, _ in vs])
    hw = statistics.median([(ci[1] - ci[0]) / 3.92 for _, ci in vs if ci])
    # and the interval's width against the scatter: 0.67-1.5 times it
    ratio = hw / sd if sd > 0 else float("nan")
    ok = 0.85 <= cover <= 0.99 and 0.67 <= ratio <= 1.5
    print(f"coverage: {name:36s} {100 * cover:5.1f} % of {len(vs)} (scatter sd {sd:.3g}, "
          f"interval sd {hw:.3g})" + ("" if cover >= 0.85 else "  UNDER 85 %: narrower than the scatter")
          + ("" if cover <= 0.99 else "  OVER 99 %: wider than the scatter")
          + ("" if 0.67 <= ratio <= 1.5 else f"  WIDTH {ratio:.2f} x the scatter"))
    bad += not ok
sys.exit(1 if bad else 0)
PY
