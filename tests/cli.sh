#!/bin/sh
# Command-line tests: exit codes, help, output files, and the bad-input
# suite (each malformed file: exit 1, a message naming the file and line,
# and no output file left behind).
M=${1:-build/matfit}
SHARED=${MATFIT_SHARED:-../shared}
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
pass=0; failn=0
ok() { pass=$((pass + 1)); }
bad() { failn=$((failn + 1)); echo "FAIL: $*" >&2; }

# expect CODE DESCRIPTION -- COMMAND...
expect() {
    want=$1; shift; desc=$1; shift
    "$@" >"$T/out" 2>"$T/err"; got=$?
    if [ "$got" -eq "$want" ]; then ok; else
        bad "$desc: exit $got, expected $want"; cat "$T/err" >&2; fi
    sanitized "$desc"
}
# Under the sanitizers (make check-asan) a report fails the check whatever
# the exit status: a command expected to fail must fail cleanly.
sanitized() {
    [ -n "$MATFIT_SANITIZED" ] || return 0
    if grep -qE 'AddressSanitizer|LeakSanitizer|runtime error:' "$T/err"; then
        bad "$1: a sanitizer report"; head -20 "$T/err" >&2
    fi
}
has() { # has FILE TEXT DESCRIPTION
    if grep -q -- "$2" "$1"; then ok; else bad "$3: '$2' not in $1"; fi
}

expect 2 "no arguments" "$M"
expect 0 "--help" "$M" --help;            has "$T/out" "Usage: matfit" "--help"
expect 0 "--version" "$M" --version;      has "$T/out" "matfit 0.1.0" "--version"
expect 2 "unknown command" "$M" frobnicate; has "$T/err" "unknown command" "unknown"
expect 0 "help info" "$M" help info;      has "$T/out" "Usage: matfit info" "help"
expect 2 "help unknown" "$M" help nonesuch
expect 0 "info --help" "$M" info --help;  has "$T/out" "Usage: matfit info" "--help"
expect 2 "unknown option" "$M" info --bogus tests/data/good_tensile.csv
expect 2 "option without value" "$M" info tests/data/good_tensile.csv -o
expect 2 "no files" "$M" info
expect 2 "bad option value" "$M" strd --start 3 x.csv
expect 1 "missing file" "$M" info "$T/does-not-exist.csv"
has "$T/err" "does-not-exist.csv" "missing file message"

expect 0 "info good" "$M" info tests/data/good_tensile.csv
has "$T/out" "test = tensile" "info text"
has "$T/out" "not used" "ignored column reported"
expect 0 "info --json" "$M" info --json tests/data/good_tensile.csv
has "$T/out" '"test": "tensile"' "info json"
expect 0 "info -o" "$M" info -o "$T/info.txt" tests/data/good_tensile.csv
[ -s "$T/info.txt" ] && ok || bad "info -o wrote nothing"
[ ! -s "$T/out" ] && ok || bad "info -o still printed on stdout"
# one bad file among good ones: exit 1 and no output file
expect 1 "info mixed" "$M" info -o "$T/mixed.txt" tests/data/good_tensile.csv tests/bad/05_text_number.csv
[ ! -e "$T/mixed.txt" ] && ok || bad "output left behind after failure"

expect 0 "params" "$M" params tests/data/sample_params.json
has "$T/out" "resistivity" "params list"
expect 1 "params bad version" "$M" params tests/data/bad_version_params.json
has "$T/err" "schema_version 9 is not supported" "version message"
expect 0 "eval" "$M" eval tests/data/sample_params.json resistivity 25 35
has "$T/out" "0.021" "eval value at 35"
expect 0 "eval json" "$M" eval --json tests/data/sample_params.json resistivity 45
has "$T/out" '"value": 0.02199999' "eval json value"
expect 0 "eval scalar" "$M" eval tests/data/sample_params.json density
has "$T/out" "^density	1210	NA	kg/m^3$" "eval scalar: quantity, value, stderr (NA: none), unit, each a field"
expect 1 "eval unknown quantity" "$M" eval tests/data/sample_params.json nope 1
expect 2 "eval bad number" "$M" eval tests/data/sample_params.json resistivity warm
expect 2 "eval function without x" "$M" eval tests/data/sample_params.json resistivity

# The bad-input suite.
n=0
while IFS='|' read -r f line frag; do
    case "$f" in ''|\#*) continue ;; esac
    n=$((n + 1))
    "$M" info -o "$T/bad-out.txt" "tests/bad/$f" >"$T/out" 2>"$T/err"; got=$?
    sanitized "bad input $f"
    [ "$got" -eq 1 ] && ok || bad "$f: exit $got, expected 1"
    grep -q "tests/bad/$f$line" "$T/err" && ok || { bad "$f: message does not name tests/bad/$f$line"; cat "$T/err" >&2; }
    [ -z "$frag" ] || { grep -q -- "$frag" "$T/err" && ok || bad "$f: message lacks '$frag'"; }
    ls "$T" | grep -q 'bad-out' && bad "$f: output file left behind" || ok
done < tests/bad/EXPECT
[ "$n" -ge 25 ] && ok || bad "bad-input suite has only $n files"

if [ -d "$SHARED/external/nist" ]; then
    expect 0 "strd all NIST problems" "$M" strd -o "$T/strd.json" --json "$SHARED"/external/nist/*.csv
    has "$T/strd.json" '"problem": "MGH09"' "strd json"
    c=$(grep -c '"ok": true' "$T/strd.json"); [ "$c" -eq 54 ] && ok || bad "strd: $c of 54 fits ok"
else
    echo "SKIPPED: $SHARED/external/nist is absent (CI always has it)" >&2
fi

# The reference batch is exactly the generator's output (never edited by hand).
if [ -x build/gen_reference ] || make -s build/gen_reference >/dev/null 2>&1; then
    build/gen_reference "$T/gen" && ok || bad "gen_reference failed"
    for f in datasets/cpla-ref/*.csv datasets/cpla-ref.truth.json datasets/concealed/*.csv \
             datasets/concealed.truth.json datasets/actuator/*.csv datasets/actuator.truth.json; do
        g="$T/gen/${f#datasets/}"
        cmp -s "$f" "$g" && ok || bad "$f differs from the generator's output"
    done
    n_gen=$(ls "$T/gen/cpla-ref" | wc -l); n_ds=$(ls datasets/cpla-ref | wc -l)
    [ "$n_gen" -eq "$n_ds" ] && ok || bad "datasets/cpla-ref has $n_ds files, the generator writes $n_gen"
fi
# docs/FORMATS.md holds the shared contract (every line of it but the old
# --col sentence, which --map replaced) and the exports section after it
grep -v -- '--col' "$SHARED/FORMATS.md" > "$T/contract.md"
missing_lines=0
while IFS= read -r line; do
    grep -qxF -- "$line" docs/FORMATS.md || { missing_lines=$((missing_lines + 1)); echo "docs/FORMATS.md lacks: $line" >&2; }
done < "$T/contract.md"
[ "$missing_lines" -eq 0 ] && ok || bad "docs/FORMATS.md is not in step with $SHARED/FORMATS.md"
grep -q -- '--col' docs/FORMATS.md && bad "docs/FORMATS.md still names --col" || ok
has docs/FORMATS.md "## Instrument exports" "FORMATS.md documents the exports"

# Instrument exports, read in place from ../shared/real/ as recorded.
RD="$SHARED/real"
if [ -d "$RD" ]; then
    expect 0 "info TA container" "$M" info "$RD/tga/TAInstruments_example_file.txt"
    has "$T/out" "format: TA Instruments" "TA format named"
    has "$T/out" "encoding UTF-16LE" "TA encoding named"
    has "$T/out" "marker rows" "TA marker rows said"
    has "$T/out" "not a matfit test kind" "tga read, not fitted"
    expect 0 "info NETZSCH" "$M" info "$RD/tga/netzsch_example3.txt"
    has "$T/out" "delimiter ';'" "NETZSCH delimiter"
    has "$T/out" "temperature_C          <- 'Temp.' in °C" "NETZSCH mapping with the 0x9B degree sign"
    expect 0 "info Mettler" "$M" info "$RD/tga/MT_example_file.txt"
    expect 0 "info PerkinElmer" "$M" info "$RD/tga/PerkinElmer_example_file.txt"
    has "$T/out" "segments: " "PerkinElmer stages listed"
    expect 0 "info Setaram" "$M" info "$RD/dsc/sample_dsc_setaram.txt"
    has "$T/out" "the last heating" "DSC default segment said"
    has "$T/out" "heat_flow_mW           <- 'HeatFlow' in mW" "Setaram default units"
    # what an export lacks: said, exit 1; supplied, exit 0
    expect 1 "info P85 without its mass" "$M" info "$RD/dsc/P85_4"
    has "$T/err" "P85_4:2: metadata 'mass_mg' is required" "missing mass located"
    has "$T/err" "--meta KEY=VALUE" "missing mass: the option named"
    expect 0 "info P85 with --meta" "$M" info --meta mass_mg=45.1 "$RD/dsc/P85_4"
    expect 0 "dsc P85" "$M" dsc --meta mass_mg=45.1 "$RD/dsc/P85_4"
    has "$T/out" "peak   27" "P85 peak at 27 degC"
    expect 0 "modulus testXpert" "$M" modulus --meta temperature_C=23 "$RD/tensile/example.csv"
    has "$T/out" "1127" "testXpert E-Modul 1127 MPa"
    expect 0 "tma DIL 805" "$M" tma --meta initial_height_mm=10 "$RD/dilatometry/dilation_file_example.asc"
    has "$T/out" "CTE below  14.9" "DIL 805 CTE 1.5e-5 1/K"
    expect 0 "tma DIL 805 cooling" "$M" tma "$RD/dilatometry/ejemplo_enfriamiento.asc"
    # the diagnosis of a real dilatometer run (steel's phase change: physics
    # outside the TMA registry): a pair fitted but not chosen out-weighs the
    # best single mechanism, and the weights stay finite and sum to one
    expect 0 "diagnose DIL 805" "$M" diagnose --no-limits --json --meta initial_height_mm=10 "$RD/dilatometry/dilation_file_example.asc"
    /usr/bin/python3 - "$T/out" <<'PY' && ok || bad "diagnose DIL 805: the Akaike weights"
import json, math, sys
d = json.load(open(sys.argv[1]))
w = [c["akaike_weight"] for c in d["candidates"]]
assert all(isinstance(x, float) and math.isfinite(x) for x in w), w
assert abs(sum(w) - 1) < 1e-9 and d["verdict"] == "unexplained" and d["empirical"]
PY
    expect 1 "tma DIL 805 no heating segment" "$M" tma --segment heating "$RD/dilatometry/ejemplo_enfriamiento.asc"
    has "$T/err" "no heating segment" "no heating segment said"
    expect 0 "ogden Ecoflex" "$M" ogden "$RD/hyperelastic/Ecoflex 00-30.csv"
    # pulled to failure ("Type of test = Pull-to-failure"): its tensile
    # strength, the curve's largest nominal stress (the README: 1.36 MPa at
    # strain 16), one recording: no standard error
    has "$T/out" "Tensile strength (ASTM D412, 1 recording pulled to break): 1.359 MPa at stretch 17.07" "Ecoflex tensile strength"
    expect 0 "ogden Ecoflex params" "$M" ogden "$RD/hyperelastic/Ecoflex 00-30.csv" --write-params "$T/eco.json"
    /usr/bin/python3 - "$T/eco.json" <<'PY' && ok || bad "Ecoflex: silicone_strength and its stretch at break in the parameter file"
import json, sys
q = json.load(open(sys.argv[1]))["quantities"]
s, l = q["silicone_strength"], q["silicone_break_stretch"]
assert abs(s["value"] - 1.35949e6) < 1 and s["unit"] == "Pa" and s["stderr"] is None, s
assert abs(l["value"] - 17.06818) < 1e-6 and l["stderr"] is None, l
PY
    expect 1 "resistance log without --map" "$M" resistivity --kind resistance "$RD/resistance/"*.dsv
    has "$T/err" "is required for test = resistance" "what the log lacks named"
    expect 0 "resistance log with --map" "$M" resistivity --kind resistance --map resistance_ohm=val4 \
        --map temperature_C=dut_temp --meta length_mm=1 --meta width_mm=1 --meta thickness_mm=1 "$RD/resistance/"*.dsv
    expect 1 "--map to a column that is not there" "$M" resistivity --kind resistance --map resistance_ohm=nope "$RD/resistance/"*.dsv
    has "$T/err" "no column 'nope'" "bad --map named"
    expect 0 "info --json export" "$M" info --json --meta temperature_C=20 "$RD/tensile/example4.csv"
    has "$T/out" '"format": "MTS TestSuite (MPT export)"' "info json format"
    has "$T/out" '"conversion": "kN x 1000' "info json conversion"
    # a folder of exports, each with a sidecar for what it lacks: the batch
    # runs unattended (links, not copies: the files are read in place, so
    # the links that leave the folder are followed as asked)
    mkdir "$T/exports"
    ln -s "$(cd "$RD" && pwd)/tensile/example.csv" "$T/exports/film17.csv"
    printf 'temperature_C = 23\n' > "$T/exports/film17.csv.meta"
    ln -s "$(cd "$RD" && pwd)/dilatometry/dilation_file_example.asc" "$T/exports/sa540.asc"
    printf '# DIL 805 specimen\ninitial_height_mm = 10\n' > "$T/exports/sa540.asc.meta"
    ln -s "$(cd "$RD" && pwd)/resistance/mi6010rfm_rs_t5685_10r_rx_xg9330_100_tcr_3458a_sr1010_r2_jan2025.dsv" "$T/exports/tcr.dsv"
    printf 'kind = resistance\nmap resistance_ohm = val4\nmap temperature_C = dut_temp\nlength_mm = 1\nwidth_mm = 1\nthickness_mm = 1\n' > "$T/exports/tcr.dsv.meta"
    ln -s "$(cd "$RD" && pwd)/hyperelastic/Ecoflex 00-30.csv" "$T/exports/ecoflex.csv"
    "$M" batch --params-only --follow-links "$T/exports" -o "$T/exports-out" >"$T/out" 2>"$T/err"
    "$M" params "$T/exports-out/params.json" > "$T/exports-params" 2>&1
    for q in resistivity_alpha silicone; do
        has "$T/exports-params" "$q" "batch of exports: $q in params.json"
    done
    cat "$T/out" "$T/err" > "$T/both"
    # the steel's austenite transformation is no glass transition: said,
    # and no tg_tma written
    has "$T/both" "a transformation, not a glass transition" "batch of exports: the steel's transformation said"
    grep -q tg_tma "$T/exports-params" && bad "batch of exports wrote a tg_tma for steel" || ok
    has "$T/both" "4 raw files" "batch of exports found every export"
else
    echo "SKIPPED: $RD is absent (CI always has it)" >&2
fi

# only regular files, up to a limit: a FIFO is refused before it is opened
# (opening one would block), a device too, a file over --max-bytes said
mkfifo "$T/fifo.csv"
expect 1 "FIFO refused" timeout 10 "$M" info "$T/fifo.csv"
has "$T/err" "not a regular file" "FIFO named as not a regular file"
expect 1 "device refused" timeout 10 "$M" info /dev/zero
expect 1 "over --max-bytes" "$M" info --max-bytes 100 tests/data/good_tensile.csv
has "$T/err" "over the limit of 100; --max-bytes raises it" "limit named"
expect 0 "under --max-bytes" "$M" info --max-bytes 100000 tests/data/good_tensile.csv
expect 2 "--max-bytes 0" "$M" info --max-bytes 0 tests/data/good_tensile.csv
rm -f "$T/fifo.csv"

# a contract file written in Latin-1 (a Windows editor): its metadata kept,
# as UTF-8, in info and in the provenance
printf '# test = tma\n# initial_height_mm = 1.5\n# operator = J\374rgen M\374ller\ntemperature_C,dimension_change_um\n' > "$T/latin1.csv"
awk 'BEGIN { srand(3); for (i = 0; i <= 60; i++) printf "%d,%.4f\n", 20 + i, (i < 30 ? 0.3 * i : 9 + 0.9 * (i - 30)) + 0.01 * (rand() - 0.5) }' >> "$T/latin1.csv"
expect 0 "info Latin-1 contract" "$M" info --json "$T/latin1.csv"
has "$T/out" '"operator": "Jürgen Müller"' "Latin-1 metadata kept as UTF-8"
expect 0 "tma Latin-1 contract" "$M" tma --write-params "$T/latin1.json" "$T/latin1.csv"
has "$T/latin1.json" "Jürgen Müller" "Latin-1 metadata in the provenance"

# two quantities for one input: the one used is said with both values
sed 's/^# density_kg_m3 = .*/&\n# mass_g = 0.30/' datasets/cpla-ref/joule_50mA_1.csv > "$T/joule_mass.csv"
"$M" joule "$T/joule_mass.csv" > "$T/out" 2>&1
has "$T/out" "mass_g = 0.3 g and density_kg_m3 x volume" "mass against density said"
"$M" joule datasets/cpla-ref/joule_50mA_1.csv > "$T/out" 2>&1
grep -q "WARNING" "$T/out" && bad "a clean Joule recording warned" || ok

# outputs take the mode a plain create would (the umask's), and keep the
# mode of a file they replace
(umask 022; "$M" info -o "$T/mode.txt" tests/data/good_tensile.csv)
[ "$(stat -c %a "$T/mode.txt")" = 644 ] && ok || bad "output mode $(stat -c %a "$T/mode.txt"), expected 644 under umask 022"
chmod 640 "$T/mode.txt"
"$M" info -o "$T/mode.txt" tests/data/good_tensile.csv
[ "$(stat -c %a "$T/mode.txt")" = 640 ] && ok || bad "a replaced output lost its mode 640"
# a run that fails commits none of its outputs: the parameter file unchanged
cp tests/data/sample_params.json "$T/keep.json"
expect 1 "failed --json-out" "$M" tma --json-out "$T/no/such/dir/f.json" --write-params "$T/keep.json" datasets/cpla-ref/tma.csv
cmp -s "$T/keep.json" tests/data/sample_params.json && ok || bad "a failed run changed the parameter file"

# resistance rows out of recording order (no time column to tell): their
# branches would be an artefact, so they are refused
{ grep '^#' datasets/cpla-ref/resistance.csv; echo "temperature_C,resistance_ohm"
  grep -v '^#' datasets/cpla-ref/resistance.csv | tail -n +2 | cut -d, -f2- |
      awk '{ print (NR * 7919) % 101, $0 }' | sort -n | cut -d' ' -f2-; } > "$T/shuffled.csv"
expect 1 "resistivity on shuffled rows" "$M" resistivity "$T/shuffled.csv"
has "$T/err" "the temperature turns back" "shuffled rows said"
expect 0 "resistivity in recording order" "$M" resistivity datasets/cpla-ref/resistance.csv

# results the data cannot support: a constant stretch has no Ogden model
printf '# test = uniaxial\nstretch,nominal_stress_MPa\n' > "$T/flat.csv"
for i in 1 2 3 4 5 6 7 8 9 10 11 12; do echo "1.5,0.$((10 + i))" >> "$T/flat.csv"; done
expect 1 "ogden on a constant stretch" "$M" ogden --write-params "$T/flat.json" "$T/flat.csv"
has "$T/err" "stretch spans only 1.5 to 1.5" "constant stretch said"
[ ! -e "$T/flat.json" ] && ok || bad "a constant stretch wrote a parameter file"
has "$T/err" "$T/flat.csv: " "the constant-stretch message names the file"

# every failure names its file and the real cause: a fit's own errors
# (the fit's path prefixed where its message lacked it), a parameter file
# that is not there, an output that cannot be written (with the reason)
awk -F, 'BEGIN{OFS=","} /^#/{print;next} !h{print;h=1;next} {$NF="1.0"; print}' \
    datasets/cpla-ref/tensile/tensile_25C_1.csv > "$T/stress_flat.csv"
expect 1 "modulus on a stress that never rises" "$M" modulus "$T/stress_flat.csv"
has "$T/err" "$T/stress_flat.csv:" "no loading: the file named"
has "$T/err" "stress_MPa is 1 on every row" "no loading: the cause said"
expect 1 "modulus --params missing" "$M" modulus --params "$T/none.json" \
    datasets/cpla-ref/tensile/tensile_25C_1.csv
has "$T/err" "$T/none.json: cannot open: No such file" "a missing --params named"
expect 0 "modulus --params-if-present missing" "$M" modulus --params-if-present "$T/none.json" \
    datasets/cpla-ref/tensile/tensile_25C_1.csv
expect 1 "params to a missing folder" "$M" resistivity --write-params "$T/no/dir/p.json" \
    datasets/cpla-ref/resistance.csv
has "$T/err" "$T/no/dir/p.json: cannot create: No such file" "cannot write: the reason"

# the reading options: bad values are usage errors
expect 2 "--decimal x" "$M" info --decimal x tests/data/good_tensile.csv
expect 2 "--kind nonsense" "$M" dsc --kind nonsense tests/data/good_tensile.csv
expect 2 "--meta without =" "$M" tma --meta novalue tests/data/good_tensile.csv
expect 2 "--delimiter xy" "$M" info --delimiter xy tests/data/good_tensile.csv
expect 2 "--kind on params" "$M" params --kind dsc tests/data/sample_params.json

# Fits on the reference batch: exit codes, JSON keys, parameter file.
R=datasets/cpla-ref
expect 0 "resistivity" "$M" resistivity "$R/resistance.csv"
has "$T/out" "Hysteresis" "resistivity report"
expect 0 "resistivity json" "$M" resistivity --json "$R/resistance.csv"
for k in rho_ref_ohm_m ref_C slope_ohm_m_per_C alpha_per_C branches max_fraction at_C loop_area; do
    has "$T/out" "\"$k\"" "resistivity json key $k"; done
expect 2 "resistivity bad --ref" "$M" resistivity --ref warm "$R/resistance.csv"
expect 1 "resistivity on a joule file" "$M" resistivity "$R/joule_50mA_1.csv"
has "$T/err" "needs test = resistance" "kind mismatch message"
expect 0 "resistivity params" "$M" resistivity --write-params "$T/p.json" --material CPLA "$R/resistance.csv"
expect 0 "joule" "$M" joule --write-params "$T/p.json" "$R"/joule_50mA_*.csv
has "$T/out" "passive cooling" "joule report"
expect 0 "joule json" "$M" joule --json "$R/joule_50mA_1.csv"
for k in heat_capacity_J_per_K loss_W_per_K specific_heat_J_per_kgK h_W_per_m2K ambient_C rmse_C heat_capacity_stderr loss_stderr steady_C time_to_tg_s cooling_time_s; do
    has "$T/out" "\"$k\"" "joule json key $k"; done
expect 0 "params after fits" "$M" params "$T/p.json"
for q in resistivity resistivity_alpha heat_capacity loss_coefficient specific_heat h; do
    has "$T/out" "$q" "parameter file holds $q"; done
has "$T/p.json" '"sha256"' "provenance hashes"
expect 0 "eval resistivity" "$M" eval "$T/p.json" resistivity 25 55
# joule without voltage needs --params with a resistivity
grep -v '^[0-9]' "$R/joule_50mA_1.csv" | sed 's/,voltage_V//' > "$T/nov.csv"
grep '^[0-9]' "$R/joule_50mA_1.csv" | awk -F, '{print $1","$2","$4}' >> "$T/nov.csv"
expect 1 "joule without voltage" "$M" joule -o "$T/j.txt" "$T/nov.csv"
has "$T/err" "resistivity" "joule needs resistivity"
[ ! -e "$T/j.txt" ] && ok || bad "joule left output after failure"
expect 0 "joule with params" "$M" joule --params "$T/p.json" "$T/nov.csv"
has "$T/out" "I^2\*R(T)" "joule power from resistivity"
# a fit that cannot run leaves the parameter file as it was
cp "$T/p.json" "$T/p_before.json"
expect 1 "joule bad file keeps params" "$M" joule --write-params "$T/p.json" "$R/joule_50mA_1.csv" tests/bad/05_text_number.csv
cmp -s "$T/p.json" "$T/p_before.json" && ok || bad "parameter file changed by a failed run"

# Thermal analysis on the reference batch.
expect 0 "dsc" "$M" dsc --filler-fraction 0.2 --write-params "$T/p.json" "$R/dsc.csv"
has "$T/out" "Glass transition" "dsc report"
expect 0 "dsc json" "$M" dsc --json "$R/dsc.csv"
for k in onset_C midpoint_C inflection_C end_C delta_cp_J_per_gK events kind peak_C enthalpy_J_per_g crystallinity; do
    has "$T/out" "\"$k\"" "dsc json key $k"; done
has "$T/out" '"kind": "exotherm"' "dsc finds the cold crystallisation"
expect 1 "tma not a heating scan" "$M" tma -o "$T/nh.txt" tests/data/tma_not_heating.csv
has "$T/err" "tma_not_heating.csv:7: temperature_C falls to 21.5" "rising check message"
[ ! -e "$T/nh.txt" ] && ok || bad "tma left output after failure"
expect 2 "dsc bad filler" "$M" dsc --filler-fraction 1.5 "$R/dsc.csv"
expect 2 "dsc bad range" "$M" dsc --tg-before 50 "$R/dsc.csv"
expect 0 "tma" "$M" tma --write-params "$T/p.json" "$R/tma.csv"
expect 0 "tma json" "$M" tma --json "$R/tma.csv"
for k in cte_below_per_C cte_above_per_C break_C cte_below_stderr cte_above_stderr break_stderr; do
    has "$T/out" "\"$k\"" "tma json key $k"; done
expect 0 "params with thermal" "$M" params "$T/p.json"
for q in tg_dsc delta_cp cp crystallinity cte_below cte_above tg_tma; do
    has "$T/out" "$q" "parameter file holds $q"; done
expect 0 "eval cp" "$M" eval "$T/p.json" cp 40 80
# exo down: the same analysis
# (the sign is flipped as text, so the numbers stay exactly as recorded)
sed -e 's/# exo = up/# exo = down/' -e '/^[0-9]/{s/,-\([0-9.]*\)$/,+\1/;t;s/,\([0-9.]*\)$/,-\1/;}' -e 's/,+\([0-9.]*\)$/,\1/' "$R/dsc.csv" > "$T/dsc_down.csv"
"$M" dsc --json "$R/dsc.csv" | grep '"midpoint_C"' > "$T/up.txt"
"$M" dsc --json "$T/dsc_down.csv" | grep '"midpoint_C"' > "$T/down.txt"
cmp -s "$T/up.txt" "$T/down.txt" && ok || bad "exo down gives a different Tg"

# Mechanical: the 50 tensile specimens of the reference batch.
expect 0 "modulus" "$M" modulus --write-params "$T/p.json" "$R"/tensile/*.csv
has "$T/out" "E(T) in log E" "modulus report"
has "$T/out" "reduction of 98" "modulus: the paper's reduction"
expect 0 "modulus json" "$M" modulus --json "$R"/tensile/*.csv
for k in specimens file temperature_C modulus_Pa by_temperature mean_Pa sd_Pa '"n"' model name parameters aicc alternatives; do
    has "$T/out" "$k" "modulus json key $k"; done
expect 0 "eval E" "$M" eval "$T/p.json" E 25 55 80
has "$T/out" "^25	" "eval E rows"
awk -F'\t' '!/^#/ { if (NF != 5 || $2 + 0 <= 0 || $3 + 0 <= 0 || $4 != "Pa") bad = 1; n++ }
    END { exit bad || n != 3 }' "$T/out" && ok || bad "eval rows: x, value, stderr, unit, flag, one per field"
has "$T/out" "^# temperature_C	value	stderr	unit	flag$" "eval's header names the fields"
expect 2 "modulus bad method" "$M" modulus --method secant "$R"/tensile/tensile_25C_1.csv
# one test temperature: E constant there, with its between-specimen scatter
expect 0 "modulus: one temperature writes E" "$M" modulus --write-params "$T/p2.json" "$R"/tensile/tensile_25C_*.csv
"$M" params "$T/p2.json" > "$T/p2.txt" 2>&1
has "$T/p2.txt" "constant(temperature_C) on \[25, 25\]" "E constant at one temperature"
# both Type A parts beside it: the specimens' fit errors combined and their
# scatter (the one used); a strength has no fit error
/usr/bin/python3 - "$T/p2.json" <<'PY' && ok || bad "one temperature: the fit's and the scatter's standard errors"
import json, math, sys
q = json.load(open(sys.argv[1]))["quantities"]
e, s = q["E"], q["strength"]
d = e["details"]
assert d["n"] == 5 and 0 < d["fit_stderr"] < d["scatter_stderr"]
assert abs(d["scatter_stderr"] - d["sd_Pa"] / math.sqrt(5)) < 1e-6 * d["scatter_stderr"]
assert abs(e["function"]["parameters"]["value"]["stderr"] / d["scatter_stderr"] - 1) < 1e-6
assert s["details"]["fit_stderr"] is None and s["details"]["scatter_stderr"] > 0
PY
# two materials: refused with the list, nothing written
for f in "$R"/tensile/tensile_25C_1.csv "$R"/tensile/tensile_25C_2.csv; do
    sed 's/^# test = tensile/# test = tensile\n# material = PETG/' "$f" > "$T/petg_$(basename "$f")"
done
expect 1 "modulus: two materials refused" "$M" modulus --write-params "$T/p3.json" "$R"/tensile/tensile_25C_3.csv "$T"/petg_*.csv
has "$T/err" "materials" "two materials named"
[ ! -e "$T/p3.json" ] && ok || bad "modulus wrote a parameter file for two materials"

# Hyperelastic: the silicone of the batch, and Treloar with validation.
expect 0 "ogden" "$M" ogden --write-params "$T/p.json" "$R/silicone_uniaxial.csv"
has "$T/out" "initial shear modulus" "ogden report"
expect 0 "ogden json" "$M" ogden --json "$R/silicone_uniaxial.csv"
for k in convention mu_Pa alpha initial_shear_modulus_Pa stable_range mode_relative_rms; do
    has "$T/out" "\"$k\"" "ogden json key $k"; done
expect 2 "ogden bad terms" "$M" ogden --terms 4 "$R/silicone_uniaxial.csv"
expect 1 "ogden on a tensile file" "$M" ogden "$R/tensile/tensile_25C_1.csv"
if [ -d "$SHARED/external/treloar" ]; then
    TR="$SHARED/external/treloar"
    expect 0 "ogden treloar uniaxial only, validated" "$M" ogden "$TR/treloar_uniaxial.csv" --validate "$TR/treloar_equibiaxial.csv" --validate "$TR/treloar_planar.csv"
    has "$T/out" "Note: fitted to uniaxial data only" "uniaxial-only warning"
    has "$T/out" "predicted badly" "uniaxial-only fit predicts other modes badly"
    expect 0 "ogden treloar joint" "$M" ogden --terms 3 "$TR"/treloar_*.csv
fi
expect 0 "eval silicone" "$M" eval "$T/p.json" silicone 1.5 3

# The actuator model on the parameter file built above.
expect 0 "predict heating" "$M" predict heating --params "$T/p.json"
has "$T/out" "steady state" "heating report"
expect 0 "predict heating json" "$M" predict heating --json --params "$T/p.json"
for k in steady_C surface_C steady_current_A time_to_tg_s cooling_time_s time_s temperature_C; do
    has "$T/out" "\"$k\"" "heating json key $k"; done
# the paper's operating point from the reference batch: about 60 mA at 12 V,
# the surface over the hinge near 58 degC, and a cooling time that is a number
jval() { sed -n "s/^  \"$1\": \([-0-9.e]*\),*$/\1/p" "$T/out"; }
awk -v i="$(jval steady_current_A)" -v s="$(jval surface_C)" -v c="$(jval cooling_time_s)" \
    'BEGIN{exit !(i > 0.054 && i < 0.066 && s > 52 && s < 64 && c > 0)}' && ok ||
    bad "operating point: $(jval steady_current_A) A, surface $(jval surface_C) degC, cooling $(jval cooling_time_s) s"
# straight when nothing is heated: every joint under 1 degree at 24 psi
expect 0 "predict bending unheated" "$M" predict bending --csv --params "$T/p.json" --pressure 24 --active none
awk -F, 'NR==2{exit !($3 > 0 && $3 < 1 && $4 < 1 && $5 < 1)}' "$T/out" && ok || bad "unheated actuator bends: $(sed -n 2p "$T/out")"
printf '{"hinge_width_mm": 30}\n' > "$T/wide.json"
expect 1 "predict hinge wider than sheet" "$M" predict bending --params "$T/p.json" --geometry "$T/wide.json"
has "$T/err" "hinge_width_mm must not exceed" "hinge width message"
expect 0 "predict heating csv" "$M" predict heating --csv --params "$T/p.json" --duration 10
has "$T/out" "^time_s,temperature_C" "heating csv"
expect 0 "predict sweep" "$M" predict heating --params "$T/p.json" --sweep thickness=0.5:3:0.5
has "$T/out" "thickness  3.00 mm" "sweep rows"
expect 0 "predict bending json" "$M" predict bending --json --params "$T/p.json" --pressure 4,24 --active 1,123,none
for k in rows pressure_psi active joint_deg; do has "$T/out" "\"$k\"" "bending json key $k"; done
has "$T/out" '"active": "none"' "bending none"
expect 0 "predict lock json" "$M" predict lock --json --params "$T/p.json"
for k in active_joint_deg locked_joint_deg max_payload_g; do has "$T/out" "\"$k\"" "lock json key $k"; done
expect 2 "predict without params" "$M" predict heating
expect 2 "predict unknown model" "$M" predict flying --params "$T/p.json"
expect 2 "predict bad active" "$M" predict bending --params "$T/p.json" --active 4
expect 1 "predict bad geometry" "$M" predict heating --params "$T/p.json" --geometry tests/data/sample_params.json
has "$T/err" "unknown geometry key" "geometry key message"
expect 1 "predict without E" "$M" predict heating --params tests/data/sample_params.json
# intervals (linearisation by default, Monte Carlo reproducible by seed)
expect 0 "predict heating intervals" "$M" predict heating --json --params "$T/p.json"
for k in steady_C_ci95 surface_C_ci95 steady_current_A_ci95 time_to_tg_s_ci95 cooling_time_s_ci95 uncertainty; do
    has "$T/out" "\"$k\"" "heating interval $k"; done
expect 0 "predict heating text interval" "$M" predict heating --params "$T/p.json"
has "$T/out" "steady state [0-9.]* +/- " "heating text +/-"
expect 0 "predict lock mc" "$M" predict lock --json --params "$T/p.json" --uncertainty mc --draws 200 --seed 5
cp "$T/out" "$T/mc1.json"
"$M" predict lock --json --params "$T/p.json" --uncertainty mc --draws 200 --seed 5 > "$T/mc2.json" 2>/dev/null
cmp -s "$T/mc1.json" "$T/mc2.json" && ok || bad "Monte Carlo not reproducible by seed"
has "$T/mc1.json" '"max_payload_g_ci95"' "lock payload interval"
expect 2 "predict bad uncertainty" "$M" predict lock --params "$T/p.json" --uncertainty exact
# locking by physics: heated hinges keep their shape and lock in a time;
# a hinge that never softened (6 V) springs back and does not lock
expect 0 "predict lock hinges" "$M" predict lock --json --params "$T/p.json"
for k in hinges fixity fixed_deg recovered_deg time_to_lock_s lock_temperature_C; do
    has "$T/out" "\"$k\"" "lock json key $k"; done
expect 0 "predict lock at 6 V" "$M" predict lock --json --params "$T/p.json" --voltage 6
has "$T/out" '"time_to_lock_s": null' "a glassy hinge does not lock"
awk '/"locked_joint_deg"/{getline; v=$1+0; exit !(v < 0.2)}' "$T/out" && ok || bad "a glassy hinge kept its angle"
# the payload by each criterion, the governing one, in either state
expect 0 "predict lock payload" "$M" predict lock --json --params "$T/p.json"
for k in payload_state payload_limits payload_governing hinge_rotation hinge_strength silicone_body cpla_silicone_bond; do
    has "$T/out" "$k" "lock payload key $k"; done
has "$T/out" '"payload_state": "passive"' "passive by default"
expect 0 "predict lock active state" "$M" predict lock --json --params "$T/p.json" --state active
has "$T/out" '"payload_state": "active"' "active state"
expect 2 "predict bending --state" "$M" predict bending --params "$T/p.json" --state active
# the silicone's and the bond's criteria once the file has their strengths
# (the real Ecoflex export's, pulled to break; a bond strength set by hand)
# and the governing criterion the lowest load, in the active state the
# silicone before the bond
expect 0 "params set bond strength" "$M" params "$T/p.json" --set 'bond_strength=0.3e6 Pa' \
    --source 'lap shear, assumed' -o "$T/pb.json"
expect 0 "params set silicone strength" "$M" params "$T/pb.json" --set 'silicone_strength=1.36e6 Pa' \
    --source 'Ecoflex 00-30, pulled to failure' -o "$T/pbs.json"
expect 0 "predict lock active, every criterion" "$M" predict lock --json --params "$T/pbs.json" --state active
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "lock: the silicone's and the bond's criteria"
import json, sys
d = json.load(open(sys.argv[1]))
lim = {l["criterion"]: l for l in d["payload_limits"]}
s, b, r = lim["silicone_body"]["load_g"], lim["cpla_silicone_bond"]["load_g"], lim["hinge_rotation"]["load_g"]
assert s and b and 0 < r < s < b, lim
loads = [l["load_g"] for l in d["payload_limits"] if l["load_g"] is not None]
assert d["max_payload_g"] == min(loads) and d["payload_governing"] == "hinge_rotation"
lo, hi = d["max_payload_g_ci95"]
assert lo < d["max_payload_g"] < hi
PY
expect 0 "predict lock text, every criterion" "$M" predict lock --params "$T/pbs.json" --state active
has "$T/out" "silicone_body  *[0-9]* g (hinge" "the silicone's load in the text"
has "$T/out" "cpla_silicone_bond  *[0-9]* g (hinge" "the bond's load in the text"
has "$T/err" "strain at break where its Ogden curve reaches silicone_strength" "which quantity gave the silicone's break strain"
# a stated object: its drop is the opening criterion in the rotation's
# place, proportional to its size; bending has no payload
expect 0 "predict lock --object" "$M" predict lock --json --params "$T/pbs.json" --object 20
cp "$T/out" "$T/obj20.json"
expect 0 "predict lock --object 40" "$M" predict lock --json --params "$T/pbs.json" --object 40
/usr/bin/python3 - "$T/obj20.json" "$T/out" <<'PY' && ok || bad "lock --object: the drop criterion"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
la, lb = ({l["criterion"]: l for l in d["payload_limits"]} for d in (a, b))
assert abs(lb["object_drop"]["load_g"] / la["object_drop"]["load_g"] - 2) < 1e-9
assert a["object_mm"] == 20 and la["object_drop"]["object_mm"] == 20
fails = [la[k]["load_g"] for k in ("hinge_strength", "silicone_body", "cpla_silicone_bond") if la[k]["load_g"]]
assert a["max_payload_g"] == min(fails + [la["object_drop"]["load_g"]])
assert a["payload_governing"] != "hinge_rotation"
PY
expect 0 "predict lock without an object" "$M" predict lock --json --params "$T/pbs.json"
has "$T/out" '"object_mm": null' "no object stated"
has "$T/out" "no object stated (--object MM" "the drop not evaluated without an object"
expect 2 "predict bending --object" "$M" predict bending --params "$T/pbs.json" --object 40
has "$T/err" "option 'object' does not apply to predict bending" "--object refused for bending"
expect 0 "predict lock text" "$M" predict lock --params "$T/p.json"
has "$T/out" "hinge 1: bent at .* degC, fixity " "lock text per hinge"
has "$T/out" "time to lock after switch-off" "lock text time to lock"
# the protocol in time: joints rise while the hinges warm under the
# pressure, are held while they cool, and keep most of it after release
expect 0 "predict transient" "$M" predict transient --csv --params "$T/p.json" --dt 10
has "$T/out" "^time_s,current_A,current_A_lo,current_A_hi,hinge_C,hinge_C_lo,hinge_C_hi,E_hinge_Pa,.*,pressure_psi,joint1_deg,joint1_deg_lo,joint1_deg_hi" "transient csv header, with each step's interval"
# columns by name: the joint held, kept; its interval about it, not empty
awk -F, 'NR==1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
    {j = $c["joint1_deg"]; lo = $c["joint1_deg_lo"]; hi = $c["joint1_deg_hi"]
     if (!(lo < j && j < hi)) w++}
    $1==170 {a=j} $1==590 {b=j} $1==890 {e=j; p=$c["pressure_psi"]}
    END {exit !(a > 2 && b >= a - 1e-9 && e < b && e > 0.8 * b && p == 0 && !w)}' "$T/out" && ok ||
    bad "transient: held under pressure, kept after release, within its interval: $(sed -n '19p;60p;90p' "$T/out")"
expect 0 "predict transient json" "$M" predict transient --json --params "$T/p.json" --dt 10
for k in protocol time_s hinge_C E_hinge_Pa joint1_deg locked_joint_deg max_hinge_C max_hinge_C_ci95 \
    time_to_tg_s_ci95 locked_joint_deg_ci95 current_A_ci95 hinge_C_ci95 E_hinge_Pa_ci95 joint1_deg_ci95; do
    has "$T/out" "\"$k\"" "transient json key $k"; done
# the transient's intervals: linearisation and Monte Carlo agree, MC is
# reproducible by its seed, --uncertainty none drops them
mv "$T/out" "$T/tr_lin.json"
expect 0 "predict transient mc" "$M" predict transient --json --params "$T/p.json" --dt 10 --uncertainty mc --draws 400 --seed 3
cp "$T/out" "$T/tr_mc.json"
expect 0 "predict transient mc again" "$M" predict transient --json --params "$T/p.json" --dt 10 --uncertainty mc --draws 400 --seed 3
cmp -s "$T/out" "$T/tr_mc.json" && ok || bad "transient mc not reproducible by its seed"
/usr/bin/python3 - "$T/tr_lin.json" "$T/tr_mc.json" <<'PY' && ok || bad "transient: linear and mc intervals disagree"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
def w(d, k, i=None):
    c = d[k + "_ci95"] if i is None else d[k + "_ci95"][i]
    return c[1] - c[0]
for k in ("max_hinge_C", "time_to_tg_s"):
    assert 0.7 < w(a, k) / w(b, k) < 1.4, k
for k in ("joint1_deg", "hinge_C"):
    i = len(a["time_s"]) // 3
    assert 0.7 < w(a, k, i) / w(b, k, i) < 1.4, (k, i)
    assert a[k + "_ci95"][i][0] < a[k][i] < a[k + "_ci95"][i][1]
assert 0.7 < w(a, "locked_joint_deg", 0) / w(b, "locked_joint_deg", 0) < 1.4
PY
expect 0 "predict transient without intervals" "$M" predict transient --json --params "$T/p.json" --dt 10 --uncertainty none
grep -q "_ci95" "$T/out" && bad "transient --uncertainty none still has intervals" || ok
# no silent input: an option a model does not use is refused, contradictions too
expect 2 "predict bending --sweep" "$M" predict bending --params "$T/p.json" --sweep thickness=1:2:1
has "$T/err" "option 'sweep' does not apply to predict bending" "sweep refused for bending"
expect 2 "predict heating --tolerance" "$M" predict heating --params "$T/p.json" --tolerance 2
expect 2 "predict sweep with a drive" "$M" predict heating --params "$T/p.json" --sweep thickness=1:2:1 --voltage 6
expect 2 "predict lock of two pressures" "$M" predict lock --params "$T/p.json" --pressure 12,24
expect 2 "predict hinge temperature with a drive" "$M" predict bending --params "$T/p.json" --hinge-temperature 70 --voltage 6
expect 2 "predict compare with csv" "$M" predict bending --params "$T/p.json" --compare "$R/bending.csv" --csv
# --current heats the hinges of bending and lock (it was ignored)
"$M" predict bending --json --params "$T/p.json" --pressure 24 --active 1 --current 0.04 > "$T/bi.json" 2>/dev/null
"$M" predict bending --json --params "$T/p.json" --pressure 24 --active 1 --current 0.07 > "$T/bj.json" 2>/dev/null
ti=$(sed -n 's/^  "hinge_temperature_C": \([0-9.]*\),*$/\1/p' "$T/bi.json")
tj=$(sed -n 's/^  "hinge_temperature_C": \([0-9.]*\),*$/\1/p' "$T/bj.json")
awk -v a="$ti" -v b="$tj" 'BEGIN{exit !(a > 22 && b > a + 5)}' && ok || bad "--current does not set the hinge temperature: $ti, $tj"
# an evaluation beyond a fitted range is warned, in text and JSON
expect 0 "predict heating beyond the resistivity's range" "$M" predict heating --json --params "$T/p.json"
has "$T/err" "warning: resistivity at .* lies outside the fitted range" "resistivity extrapolation warned"
has "$T/out" '"warnings"' "warnings in the prediction's JSON"
# two quantities for one input: the one used is said
"$M" params "$T/p.json" --set 'shear_modulus=150000 Pa' --source 'datasheet' -o "$T/p2.json" >/dev/null 2>&1
expect 0 "predict bending with both silicone and shear_modulus" "$M" predict bending --params "$T/p2.json" --pressure 24 --active 1
has "$T/err" "from 'silicone' (ogden[0-9]), not 'shear_modulus'" "the silicone's choice said"

# Evidence from the batch's other tests: a concealed heat-capacity step
# tried with the DSC's Tg and delta cp; the reference batch's DSC does not
# match this recording's step, a parameter file that carries the step's own
# Tg and delta cp does
"$M" batch --params-only "$R" -o "$T/evb" >/dev/null 2>&1
expect 0 "diagnose with evidence" "$M" diagnose --params "$T/evb/params.json" --recalibrate --json datasets/concealed/rec_10.csv
has "$T/out" '"quantity": "tg_dsc"' "evidence: tg_dsc consulted"
has "$T/out" '"agrees": false' "the reference DSC's step is not this recording's"
has "$T/out" '"evidence": true' "the evidence's candidate listed"
"$M" diagnose --recalibrate --json datasets/concealed/rec_10.csv > "$T/free.json" 2>/dev/null
ev=$(/usr/bin/python3 - datasets/concealed/rec_10.csv "$T/free.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[2]))
c = [c for c in d["candidates"] if c["mechanism"] == "heat_capacity_step"][0]["parameters"]
meta = {}
for l in open(sys.argv[1]):
    if l.startswith("# ") and " = " in l:
        k, v = l[2:].split(" = ", 1)
        try:
            meta[k] = float(v)
        except ValueError:
            pass
m = meta["density_kg_m3"] * meta["length_mm"] * meta["width_mm"] * meta["thickness_mm"] * 1e-9
# the step's absolute height: its dC/C times the C fitted with it
print(c["T_step"]["value"], c["dC_over_C"]["value"] * c["C"]["value"] / (1000 * m))
PY
)
ev_tg=${ev% *} ev_dcp=${ev#* }
"$M" params "$T/evb/params.json" --set "tg_dsc=$ev_tg+-0.1 degC" --source 'the step itself' -o "$T/ev1.json" >/dev/null 2>&1
"$M" params "$T/ev1.json" --set "delta_cp=$ev_dcp+-0.01 J/(g*K)" --source 'the step itself' -o "$T/ev2.json" >/dev/null 2>&1
expect 0 "diagnose with agreeing evidence" "$M" diagnose --params "$T/ev2.json" --recalibrate datasets/concealed/rec_10.csv
has "$T/out" "Evidence from the batch's other tests .* the recording agrees with it" "matching evidence agrees"
has "$T/out" "Verdict: heat_capacity_step" "the verdict stands with the evidence"
expect 0 "diagnose without evidence" "$M" diagnose --json datasets/concealed/rec_10.csv
has "$T/out" '"evidence": \[\]' "no parameter file: no evidence"

# Diagnosis: a clean reference recording, a concealed effect, bad input.
expect 0 "diagnose clean" "$M" diagnose "$R/joule_50mA_1.csv"
has "$T/out" "Verdict: none" "diagnose clean verdict"
expect 0 "diagnose json" "$M" diagnose --json datasets/concealed/rec_08.csv
for k in mismatch verdict regions noise_floor rmse_before rmse_after delta_bic candidates mechanism explanation; do
    has "$T/out" "\"$k\"" "diagnose json key $k"; done
expect 0 "diagnose with params" "$M" diagnose --params "$T/p.json" "$R/joule_50mA_2.csv"
# a DSC scan against the ISO 11357-2 step model at its Tg: the reference
# batch's scan is clean there
expect 0 "diagnose a dsc scan" "$M" diagnose --no-limits --json "$R/dsc.csv"
has "$T/out" '"verdict": "none"' "the reference scan's step model adequate"
printf '# test = dsc\n# mass_mg = 5\n# rate_C_per_min = 10\ntime_s,temperature_C,heat_flow_mW\n' > "$T/flat_dsc.csv"
awk 'BEGIN { for (i = 0; i < 600; i++) printf "%d,%.2f,%.5f\n", i * 6, 20 + i * 0.1, -1 + 0.001 * sin(i) }' >> "$T/flat_dsc.csv"
expect 1 "diagnose a dsc scan without a glass transition" "$M" diagnose --no-limits "$T/flat_dsc.csv"
has "$T/err" "no glass transition found" "what a DSC diagnosis needs said"
# a silicone's recording against the Ogden fit of its first loading: the
# reference batch's pull is clean; a cyclic recording (to stretch 1.5, 2,
# 2.5) that is softer below the largest stretch seen is named
expect 0 "diagnose a uniaxial recording" "$M" diagnose --no-limits "$R/silicone_uniaxial.csv"
has "$T/out" "Verdict: none" "the reference silicone's Ogden fit adequate"
{ printf '# test = uniaxial\n# mode = uniaxial\n# material = silicone (generated)\ntime_s,stretch,nominal_stress_MPa\n'
  awk 'BEGIN { srand(3); mu = 0.06; a = 2.4; t = 0; M = 1; l = 1.01
      for (c = 1; c <= 3; c++) { top = 1 + 0.5 * c
          for (dir = 1; dir >= -1; dir -= 2) {
              while ((dir > 0 && l < top) || (dir < 0 && l > 1.02)) {
                  l += dir * 0.01; t += 0.1; if (l > M) M = l
                  P = mu * (l ^ (a - 1) - l ^ (-a / 2 - 1))
                  if (l < M - 1e-9) P *= 1 - 0.3 * (1 - (l - 1) / (M - 1)) ^ 1.3
                  printf "%.2f,%.4f,%.7f\n", t, l, P * (1 + 0.002 * (rand() - 0.5)) } } } }'
} > "$T/mullins.csv"
expect 0 "diagnose a cyclic silicone recording" "$M" diagnose --no-limits "$T/mullins.csv"
has "$T/out" "Verdict: mullins_softening" "the softening below the largest stretch named"
# a tensile specimen against its modulus's line: the reference batch's
# 25 degC specimen is clean; at 80 degC the regression's linear region
# runs past the generator's proportional limit (5 %), and the bend is named
expect 0 "diagnose a tensile specimen" "$M" diagnose --no-limits "$R/tensile/tensile_25C_1.csv"
has "$T/out" "Verdict: none" "the 25 degC specimen's line adequate"
expect 0 "diagnose a soft tensile specimen" "$M" diagnose --no-limits --json "$R/tensile/tensile_80C_2.csv"
python3 -c "import json, sys
d = json.load(open(sys.argv[1]))
assert d['verdict'] == 'early_yield', d['verdict']
c = [c for c in d['candidates'] if c['mechanism'] == 'early_yield'][0]
b = c['parameters']['strain_at_bend']['value']
assert 0.045 < b < 0.058, b" "$T/out" && ok || bad "the soft specimen's bend named near 5 % strain"
# one sample's scans at 5, 10 and 20 K/min whose Tg moves by the rate
# times 8 s: the lag across rates, and two rates that cannot tell
for rate in 5 10 20; do
    { printf '# test = dsc\n# mass_mg = 8\n# rate_C_per_min = %s\n# exo = up\ntime_s,temperature_C,heat_flow_mW\n' $rate
      awk -v b=$rate 'BEGIN { srand(7 + b); tg = 60 + b / 60 * 8
          for (i = 0; i <= 800; i++) { T = 20 + i * 0.1; x = (T - tg) / 1.2
              printf "%.3f,%.3f,%.6f\n", (T - 20) * 60 / b, T, -8 * b / 60 * (1.2 + 0.004 * (T - tg) + 0.35 / (1 + exp(-x))) + 0.0004 * (rand() - 0.5) } }'
    } > "$T/rate$rate.csv"
done
expect 0 "diagnose across rates" "$M" diagnose --across-rates --json "$T/rate5.csv" "$T/rate10.csv" "$T/rate20.csv"
python3 -c "import json, sys
d = json.load(open(sys.argv[1]))
assert d['verdict'] == 'thermal_lag', d['verdict']
assert abs(d['lag']['tau_s'] - 8) < max(3 * d['lag']['tau_stderr_s'], 0.8), d['lag']" "$T/out" &&
    ok || bad "the lag across rates named with its 8 s"
expect 0 "diagnose across two rates" "$M" diagnose --across-rates "$T/rate5.csv" "$T/rate20.csv"
has "$T/out" "Verdict: rate_dependent" "two rates say a shift, not which"
expect 1 "across rates at one rate" "$M" diagnose --across-rates "$T/rate5.csv" "$T/rate5.csv"
has "$T/err" "made at one rate" "one rate said"
# a resistance sweep against the linear R(T): the reference batch's
# curvature and hysteresis (its generator's 1.5e-5 1/K^2 and 1.2 %) named
# as the pair, each within its interval
expect 0 "diagnose a resistance sweep" "$M" diagnose --no-limits --json "$R/resistance.csv"
python3 -c "import json, sys
d = json.load(open(sys.argv[1]))
assert d['verdict'] == 'nonlinear_tcr+material_hysteresis', d['verdict']
c = [c for c in d['candidates'] if c['mechanism'] == d['verdict']][0]
b, h = c['parameters']['beta'], c['parameters']['hysteresis']
assert abs(b['value'] - 1.5e-5) < 3 * b['stderr'] and abs(h['value'] - 0.012) < 3 * h['stderr'], (b, h)" "$T/out" &&
    ok || bad "the reference resistance's curvature and hysteresis"
# a list of mixed kinds is diagnosed file by file: the others' documents
# and the failed file's entry, exit 1; -o is not written for such a list
expect 1 "diagnose a mixed list" "$M" diagnose --no-limits --json "$R/joule_50mA_1.csv" "$T/flat_dsc.csv"
python3 -c "import json, sys
d = json.load(open(sys.argv[1]))
assert len(d) == 2 and d[0]['verdict'] == 'none', d
assert d[1]['ok'] is False and 'no glass transition' in d[1]['error'] and d[1]['file'].endswith('flat_dsc.csv')" "$T/out" &&
    ok || bad "the mixed list's documents and the failed entry"
expect 1 "diagnose a mixed list to -o" "$M" diagnose --no-limits --json -o "$T/mixed.json" "$R/joule_50mA_1.csv" "$T/flat_dsc.csv"
[ ! -e "$T/mixed.json" ] && ok || bad "-o written for a list with a failed file"
has "$T/err" "not written" "the withheld -o said"
# a fit over a list with one bad file: the good ones' results and the bad
# one in "errors", exit 1; no parameter file, no -o
printf '# test = dsc\n# mass_mg = 5\ntemperature_C,heat_flow_mW\n1,2\n' > "$T/bad_dsc.csv"
expect 1 "dsc over a good and a bad file" "$M" dsc --json "$R/dsc.csv" "$T/bad_dsc.csv"
python3 -c "import json, sys
d = json.load(open(sys.argv[1]))
assert d['tg']['midpoint_C'] > 40, d
assert len(d['errors']) == 1 and d['errors'][0]['file'].endswith('bad_dsc.csv') and 'rate_C_per_min' in d['errors'][0]['message']" "$T/out" &&
    ok || bad "the good file's result and the bad file's error entry"
has "$T/err" "bad_dsc.csv:1: metadata 'rate_C_per_min' is required" "the bad file said"
expect 1 "dsc, a bad file, --write-params" "$M" dsc "$R/dsc.csv" "$T/bad_dsc.csv" --write-params "$T/partial.json"
[ ! -e "$T/partial.json" ] && ok || bad "a parameter file written for a set with a failed file"
has "$T/out" "Glass transition" "the good file's report shown"
has "$T/err" "not written: a file failed" "the withheld parameter file said"
expect 0 "diagnose tma" "$M" diagnose datasets/concealed/tma_01.csv "$R/tma.csv"
has "$T/out" "Verdict" "diagnose tma verdict"

# The second generation (#18): two mechanisms at once, the empirical block
# of an unexplained mismatch, detection limits with protocol advice, the
# cross-test cases with the DSC's own Tg and delta cp as evidence
CT=datasets/concealed.truth.json
pair=$(/usr/bin/python3 -c "import json; t=json.load(open('$CT'))['files']; print(next(k for k in ('rec_53.csv','rec_54.csv','rec_58.csv') if '+' in t[k]['effect']))")
pair_want=$(/usr/bin/python3 -c "import json; print(json.load(open('$CT'))['files']['$pair']['effect'])")
expect 0 "diagnose a pair" "$M" diagnose --no-limits datasets/concealed/$pair
has "$T/out" "Verdict: $pair_want - two mechanisms at once" "the pair named ($pair)"
has "$T/out" "the pair gains delta BIC" "the pair's gain over one said"
expect 0 "diagnose a pair, json" "$M" diagnose --no-limits --json datasets/concealed/$pair
/usr/bin/python3 - "$T/out" "$pair_want" <<'PY' && ok || bad "diagnose pair JSON: mechanisms and both parameter sets"
import json, sys
d = json.load(open(sys.argv[1]))
a, b = sys.argv[2].split("+")
assert d["verdict"] == sys.argv[2] and d["mechanisms"] == [a, b], d["mechanisms"]
c = [c for c in d["candidates"] if c["mechanism"] == sys.argv[2]][0]
assert c["mechanisms"] == [a, b] and c["delta_bic_over_single"] >= 10
assert "detection_limits" not in d and d["empirical"] is None
PY
off=$(/usr/bin/python3 -c "import json; t=json.load(open('$CT'))['files']; print(next(k for k in sorted(t) if t[k]['effect']=='outside:offset_jump'))")
expect 0 "diagnose an offset outside the registry" "$M" diagnose --json datasets/concealed/$off
/usr/bin/python3 - "$T/out" "$CT" "$off" <<'PY' && ok || bad "the empirical block of an offset step"
import json, sys
d = json.load(open(sys.argv[1]))
t = json.load(open(sys.argv[2]))["files"][sys.argv[3]]
e = d["empirical"]
assert d["verdict"] == "unexplained" and e["form"] == "offset_step", e
assert abs(e["parameters"]["t_event"]["value"] - t["event_s"]) < 2.0
assert abs(e["parameters"]["offset"]["value"] - t["parameter"]) < 0.3 * t["parameter"]
assert e["explains"] >= 0.8 and e["rmse_after"] < d["rmse_before"]
lim = d["detection_limits"]
assert set(lim) == {"sensor_lag", "encapsulation", "natural_convection", "ambient_drift",
                    "heat_capacity_step", "drive_pickup", "radiation", "latent_heat"}
assert lim["sensor_lag"]["parameter"] == "tau_sensor" and lim["sensor_lag"]["unit"] == "s"
assert all(v["value"] is None or v["value"] > 0 for v in lim.values())
assert isinstance(d["advice"], list)
PY
expect 0 "diagnose text: empirical and limits" "$M" diagnose datasets/concealed/$off
has "$T/out" "Empirical block (not physics we know): offset_step" "the empirical block in the text"
has "$T/out" "would not be seen here" "the detection limits in the text"
expect 0 "diagnose limits reproducible" "$M" diagnose --json --seed 7 --replicates 8 datasets/concealed/$off
cp "$T/out" "$T/lim1.json"
expect 0 "diagnose limits again" "$M" diagnose --json --seed 7 --replicates 8 --threads 1 datasets/concealed/$off
cmp -s "$T/out" "$T/lim1.json" && ok || bad "the same seed gave different limits (or threads changed the verdict)"
expect 2 "diagnose --replicates 2" "$M" diagnose --replicates 2 datasets/concealed/$off
has "$T/err" "replicates" "the bad replicates named"
expect 2 "diagnose --threads 3" "$M" diagnose --threads 3 datasets/concealed/$off
expect 2 "diagnose --seed -1" "$M" diagnose --seed -1 datasets/concealed/$off
# an actuator's bending recording against the actuator model on the batch's
# parameter file: the reference's sag is seen, its heat spreading (a quarter
# of the rise) is under the recording's detection limit; the concealed
# bending set scored; a bending recording needs the parameter file
expect 1 "diagnose bending without params" "$M" diagnose datasets/cpla-ref/bending.csv
has "$T/err" "needs a parameter file" "the bending diagnosis asks for --params"
expect 0 "diagnose the reference bending" "$M" diagnose --json --params "$T/evb/params.json" datasets/cpla-ref/bending.csv
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "the reference bending recording: gravity_sag, spreading under its limit"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["verdict"] == "gravity_sag", d["verdict"]
sag = [c for c in d["candidates"] if c["mechanism"] == "gravity_sag"][0]["parameters"]["sag_deg"]
assert abs(sag["value"] - 0.4) < 3 * sag["stderr"] + 0.1, sag
assert d["detection_limits"]["heat_spreading"]["value"] > 0.25
assert d["unit"] == "deg"
PY
/usr/bin/python3 - "$M" "$T/evb/params.json" "$CT" <<'PY' && ok || bad "the concealed bending recordings"
import json, subprocess, sys
m, params, truth = sys.argv[1], sys.argv[2], json.load(open(sys.argv[3]))["files"]
single = named = clean = 0
for k in sorted(truth):
    if not k.startswith("bend_"):
        continue
    want = truth[k]["effect"]
    out = subprocess.run([m, "diagnose", "--no-limits", "--json", "--params", params,
                          "datasets/concealed/" + k], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    got = json.loads(out.stdout)["verdict"]
    if want == "none":
        assert got == "none", (k, got)  # no false alarm
        clean += 1
    elif "+" in want:
        assert got != "none" and all(g in want.split("+") for g in got.split("+")), (k, got)
    else:
        single += 1
        named += got == want
        # a wrong name is never given: a miss is none
        assert got in (want, "none"), (k, want, got)
print("bending: %d/%d single mechanisms named, %d clean" % (named, single, clean))
assert clean >= 3 and single >= 10 and named >= 0.8 * single
PY
# a joint read off by a constant (its zero): not physics of the registry;
# the hinge set's own empirical form locates it, joint 3 at +1.5 deg
awk -F, 'BEGIN { OFS = "," } /^#/ || /^pressure/ { print; next } { $5 = sprintf("%.3f", $5 + 1.5); print }' \
    datasets/concealed/bend_06.csv > "$T/joff.csv"
expect 0 "diagnose a joint read off by a constant" "$M" diagnose --no-limits --json --params "$T/evb/params.json" "$T/joff.csv"
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "the joint's offset located by the group form"
import json, sys
d = json.load(open(sys.argv[1]))
e = d["empirical"]
assert d["verdict"] == "unexplained" and e["form"] == "group_offset", (d["verdict"], e)
assert e["parameters"]["group"]["value"] == 3 and abs(e["parameters"]["offset"]["value"] - 1.5) < 0.2
assert "joint" in e["description"]
PY
# a hinge stuck below Tg: a clean concealed recording whose second joint
# bends half as far wherever hinge 2 is driven (not the registry's scale on
# every row): named hinge_scale, joint 2 the one that bends less
awk -F, 'BEGIN { OFS = "," } /^#/ || /^pressure/ { print; next } { if ($2 ~ /2/) $4 = sprintf("%.3f", $4 * 0.5); print }' \
    datasets/concealed/bend_06.csv > "$T/stuck.csv"
expect 0 "diagnose a hinge stuck below Tg" "$M" diagnose --no-limits --json --params "$T/evb/params.json" "$T/stuck.csv"
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "the stuck hinge named, joint 2 bending less"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["verdict"] == "hinge_scale", d["verdict"]
c = [c for c in d["candidates"] if c["mechanism"] == "hinge_scale"][0]["parameters"]
d1, d2 = c["dev_joint1"]["value"], c["dev_joint2"]["value"]
assert d2 < -0.2 and d2 < d1 and d2 < -(d1 + d2), (d1, d2)
PY

# predict --figure: the prediction's own figure as SVG (atomically); lock
# has none
expect 0 "predict transient --figure" "$M" predict transient --params "$T/evb/params.json" --figure "$T/tr.svg"
# drawn by gnuplot, as every figure of the report: its filled 95 % bands
# are polygons at opacity 0.2, one more for the legend's one swatch
bands() { grep -c "fill-opacity = '0.200000' points" "$1"; }
grep -q "The protocol in time" "$T/tr.svg" && grep -q "<path" "$T/tr.svg" && ok || bad "the transient figure"
[ "$(bands "$T/tr.svg")" -eq 4 ] && ok || bad "the transient figure's three joint bands"
[ "$(grep -c "shaded: 95 % bands" "$T/tr.svg")" -ge 1 ] && ok || bad "the transient figure's one legend entry for its bands"
expect 0 "predict bending --figure" "$M" predict bending --params "$T/evb/params.json" --active 1,123 --figure "$T/bd.svg"
[ "$(bands "$T/bd.svg")" -eq 3 ] && ok || bad "the bending figure's two bands"
expect 0 "predict heating --figure" "$M" predict heating --params "$T/evb/params.json" --figure "$T/ht.svg"
grep -q "Hinge heating and cooling" "$T/ht.svg" && ok || bad "the heating figure"
[ "$(bands "$T/ht.svg")" -ge 3 ] && ok || bad "the heating figure's bands (hinge, silicone)"
expect 2 "predict lock --figure" "$M" predict lock --params "$T/evb/params.json" --figure "$T/lk.svg"
[ ! -e "$T/lk.svg" ] && ok || bad "predict lock --figure wrote a file"

# matfit calibrate (#17): the actuator's unknowns from its own recordings
# (datasets/actuator/, generated with physics the model lacks), apart from
# prediction; the other hinge sets predicted as validation
AT=datasets/actuator.truth.json
expect 2 "calibrate without params" "$M" calibrate --bending datasets/actuator/bending.csv -o "$T/c.json"
expect 2 "calibrate without recordings" "$M" calibrate --params "$T/evb/params.json" -o "$T/c.json"
expect 2 "calibrate without -o" "$M" calibrate --params "$T/evb/params.json" --bending datasets/actuator/bending.csv
expect 2 "calibrate --set 4" "$M" calibrate --params "$T/evb/params.json" --bending datasets/actuator/bending.csv --set 4 -o "$T/c.json"
# the fit command is the kind where a file does not say it (and before a
# guess from its columns): a generic log read by matfit ogden is a
# uniaxial test, said; a Stretch column is a rubber's, never a tensile
# test's strain
printf 'Stretch,Force\n1,0\n1.2,0.09\n1.5,0.2\n2,0.35\n2.5,0.5\n3,0.7\n' > "$T/stretch.csv"
expect 1 "ogden on a generic stretch log" "$M" ogden "$T/stretch.csv"
has "$T/err" "test = uniaxial" "the command's kind taken"
printf 'Stretch,Stress\n1,0\n1.2,0.09\n1.5,0.2\n2,0.35\n2.5,0.5\n3,0.7\n' > "$T/stretch2.csv"
expect 0 "info on a Stretch,Stress table" "$M" info "$T/stretch2.csv"
has "$T/out" "test = uniaxial" "a Stretch,Stress table read as uniaxial, not tensile"
has "$T/out" "nominal_stress_MPa *<- 'Stress', no unit stated: taken as MPa" "its stress the nominal one, the unit assumed said"
expect 0 "ogden on a Stretch,Stress table" "$M" ogden "$T/stretch2.csv"
# --json works on every command or is refused: batch prints the run's
# document; export (its format's text) refuses it
expect 0 "batch --params-only --json" "$M" batch --params-only --json datasets/cpla-ref -o "$T/bjson"
/usr/bin/python3 - "$T/out" "$T/bjson/params.json" <<'PY' && ok || bad "batch --json: the run's document"
import json, os, sys
d = json.load(open(sys.argv[1]))
assert d["ok"] is True and d["material"] == "CPLA" and d["report_html"] is None
assert os.path.samefile(d["params_path"], sys.argv[2])
assert sorted(j["kind"] for j in d["jobs"]) == sorted(["dsc", "tma", "modulus", "ogden", "resistivity", "joule"])
assert all(j["ok"] for j in d["jobs"])
PY
expect 2 "export --json" "$M" export --json --format calculix "$T/bjson/params.json"
has "$T/err" "--json does not apply" "export's --json refused, not ignored"
printf 'a;b;c\n1;2;3\n2;3;4\n3;4;5\n4;5;6\n5;6;7\n' > "$T/abc.csv"
expect 1 "joule on an unnamed log" "$M" joule "$T/abc.csv" --map time_s=a --map current_A=b --map temperature_C=c
has "$T/err" "test = joule" "the joule command's kind"
grep -q "kind cannot be told" "$T/err" && bad "the command's kind not taken" || ok
# a column by its position (#N: a header the terminal cannot type)
expect 1 "joule on an unnamed log, columns by position" "$M" joule "$T/abc.csv" --map time_s=#1 \
    --map current_A=#2 --map temperature_C=#3
has "$T/err" "test = joule" "the columns by position read"
expect 1 "a column past the table's" "$M" info "$T/abc.csv" --kind joule --map time_s=#9
has "$T/err" "no column #9; expected #1 to #3" "a position past the table said"
# a table without a names row: its columns #1 to #N, said; the message
# suggests --map NAME=#N (a name cannot be mapped without a header)
awk -v s="$(date +%N)" 'BEGIN { srand(s); r = 50 + 100 * rand(); for (i = 0; i < 12; i++) printf "%.1f;%.5f\n", 23 + i, r * (1 + 0.004 * i) }' > "$T/noheader.csv"
expect 1 "info on a table without names" "$M" info "$T/noheader.csv"
has "$T/err" "without a names row (its columns #1 to #2).*--map NAME=#N" "the headerless table's way out said"
expect 0 "resistivity on a table without names" "$M" resistivity "$T/noheader.csv" --map temperature_C=#1 \
    --map resistance_ohm=#2 --meta length_mm=1000 --meta width_mm=1 --meta thickness_mm=1
expect 0 "info on a table without names, mapped" "$M" info "$T/noheader.csv" --kind resistance \
    --map temperature_C=#1 --map resistance_ohm=#2 --meta length_mm=1 --meta width_mm=1 --meta thickness_mm=1
has "$T/out" "no names row: the columns are #1 to #2" "the missing names row said"
# a header in another encoding (a Chinese tester's GBK): --encoding reads
# it (iconv), its columns then mapped by their names; an encoding iconv
# does not know is named
/usr/bin/python3 -c "
import sys
rows = ['%d,%.4f,%.3f' % (i, i * 0.01, i * 2.0) for i in range(30)]
open(sys.argv[1], 'wb').write(('\n'.join(['时间,位移,力'] + rows) + '\n').encode('gbk'))" "$T/gbk.csv"
gbkopts="--kind tensile --map time_s=时间 --map extension_mm=位移 --map force_N=力 --meta width_mm=10 --meta thickness_mm=4 --meta temperature_C=23 --meta gauge_length_mm=50"
expect 1 "a GBK header read as CP1252" "$M" info "$T/gbk.csv" $gbkopts
expect 0 "a GBK header with --encoding GBK" "$M" info "$T/gbk.csv" --encoding GBK $gbkopts
has "$T/out" "encoding GBK" "the encoding said"
has "$T/out" "force_N *<- '力'" "the GBK column mapped by its name"
expect 1 "--encoding NOPE" "$M" info "$T/gbk.csv" --encoding NOPE
has "$T/err" "--encoding NOPE: not an encoding this system converts" "an unknown encoding named"
printf 'a,b\n1,2\n\377\376,3\n' > "$T/badutf.csv"
expect 1 "bytes the encoding does not hold" "$M" info "$T/badutf.csv" --encoding UTF-8
has "$T/err" "badutf.csv:3: byte 0xFF is not UTF-8" "the line of the bad byte named"
# a crosshead that runs negative in tension is a sign convention: taken as
# its negative, said, and the modulus is the same as with a positive one
awk -v s="$(date +%N)" -v sg=1 'BEGIN { srand(s); E = 1000 + 2000 * rand(); print "Time (s),Extension (mm),Load (N)";
    for (i = 0; i <= 60; i++) { e = i * 0.0002; printf "%d,%.6f,%.4f\n", i, e * 50, E * e * 40 } }' > "$T/pos.csv"
sed '2,$ s/^\([0-9]*\),\([0-9.]*\),/\1,-\2,/' "$T/pos.csv" > "$T/negx.csv"
xopts="--kind tensile --meta width_mm=10 --meta thickness_mm=4 --meta temperature_C=23 --meta gauge_length_mm=50"
expect 0 "modulus, a positive crosshead" "$M" modulus --json "$T/pos.csv" $xopts
cp "$T/out" "$T/pos.json"
expect 0 "modulus, a crosshead negative in tension" "$M" modulus --json "$T/negx.csv" $xopts
/usr/bin/python3 - "$T/pos.json" "$T/out" <<'PY' && ok || bad "the negative crosshead's modulus"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
strip = lambda d: json.dumps(d, sort_keys=True).replace("negx.csv", "pos.csv")
def nums(o, out):
    if isinstance(o, dict):
        for k, v in sorted(o.items()):
            if k not in ("path", "file", "sha256", "source", "notes", "note", "warnings"):
                nums(v, out)
    elif isinstance(o, list):
        for v in o:
            nums(v, out)
    elif isinstance(o, (int, float)) and not isinstance(o, bool):
        out.append(o)
    return out
x, y = nums(a, []), nums(b, [])
assert len(x) == len(y) and all(abs(p - q) <= 1e-9 * max(1, abs(p)) for p, q in zip(x, y)), "differ"
PY
expect 0 "info, a crosshead negative in tension" "$M" info "$T/negx.csv" $xopts
has "$T/out" "the crosshead runs negative in tension" "the sign convention said"
# a sensor's published two-dimensional table (a row per 10 degC, a column
# per degree) is refused naming its layout, never read as a recording
/usr/bin/python3 -c "
import sys
o = open(sys.argv[1], 'w')
o.write('degC,' + ','.join(str(k) for k in range(10)) + '\n')
for r in range(0, 60, 10):
    o.write(str(r) + ',' + ','.join('%.2f' % (100 * (1 + 0.00385 * (r + k))) for k in range(10)) + '\n')" "$T/pt100.csv"
expect 1 "a Pt100 table" "$M" info "$T/pt100.csv" --kind resistance
has "$T/err" "pt100.csv:1: a two-dimensional table" "the 2-D layout named"
# import recipes: the options a user found once, written by info
# --write-recipe, read the file again the same way (the same description,
# byte for byte); a folder's recipe applies to the files its pattern
# matches, with no option given, and says so; metadata from a header line
# by a pattern; a recipe's unknown key or bad JSON named
mkdir -p "$T/lab"
{ echo "Instrument: HotBox 2"; echo "Sample width: 1.00 mm"; echo "Zeit;Widerstand"
  awk -v s="$(date +%N)" 'BEGIN { srand(s); r = 50 + 100 * rand(); for (i = 0; i < 12; i++) { x = sprintf("%.1f;%.5f", 23 + i, r * (1 + 0.004 * i)); gsub(/\./, ",", x); print x } }'; } > "$T/lab/lab_01.txt"
cp "$T/lab/lab_01.txt" "$T/lab/other.txt"
ropts="--kind resistance --delimiter ; --decimal , --map temperature_C=Zeit --map resistance_ohm=Widerstand --meta length_mm=1000 --meta thickness_mm=1"
expect 0 "info with the options, --write-recipe" "$M" info --json "$T/lab/lab_01.txt" $ropts \
    --meta-from 'width_mm=width:[[:space:]]*([0-9.]+)' --write-recipe "$T/lab.recipe.json"
cp "$T/out" "$T/opts.json"
has "$T/lab.recipe.json" '"matfit_recipe": 1' "a recipe written"
expect 0 "info with the recipe" "$M" info --json "$T/lab/lab_01.txt" --recipe "$T/lab.recipe.json"
cmp -s "$T/out" "$T/opts.json" && ok || bad "the recipe reads the file as the options did"
has "$T/out" '"width_mm": "1.00"' "metadata from a header line by the recipe's pattern"
# the same recipe as the folder's, for lab_*.txt: no option needed
/usr/bin/python3 -c "
import json, sys
r = json.load(open(sys.argv[1])); r['files'] = 'lab_*.txt'
json.dump(r, open(sys.argv[2], 'w'), indent=2)" "$T/lab.recipe.json" "$T/lab/lab.recipe.json"
expect 0 "info, the folder's recipe" "$M" info "$T/lab/lab_01.txt"
has "$T/out" "the recipe .*lab.recipe.json (its 'files' pattern matches)" "the folder recipe said"
expect 0 "resistivity, the folder's recipe" "$M" resistivity "$T/lab/lab_01.txt"
expect 1 "a file the pattern does not match" "$M" info "$T/lab/other.txt"
printf '{"matfit_recipe": 1, "delimiter": ";", "colums": {}}\n' > "$T/bad.recipe.json"
expect 2 "a recipe's unknown key" "$M" info "$T/lab/lab_01.txt" --recipe "$T/bad.recipe.json"
has "$T/err" "bad.recipe.json: unknown recipe key 'colums'" "the recipe's unknown key named"
printf '{"matfit_recipe": 1, "files": "lab_*",\n "delimiter": }\n' > "$T/lab/broken.recipe.json"
expect 1 "a folder recipe that is not JSON" "$M" info "$T/lab/lab_01.txt"
has "$T/err" "broken.recipe.json:2:.*not a recipe" "the broken folder recipe named, never skipped"
rm -f "$T/lab/broken.recipe.json"
# every real export info reads whole, read again through its own recipe:
# the same description
nreal=0
for f in "$SHARED"/real/*/*; do
    [ -f "$f" ] || continue
    case $f in *.md|*.meta|*.json) continue ;; esac
    "$M" info --json "$f" > "$T/real_a.json" 2>/dev/null || continue
    "$M" info "$f" --write-recipe "$T/real.recipe.json" > /dev/null 2>&1 || { bad "$f: no recipe written"; continue; }
    "$M" info --json "$f" --recipe "$T/real.recipe.json" > "$T/real_b.json" 2>/dev/null &&
        cmp -s "$T/real_a.json" "$T/real_b.json" && ok || bad "$f: its recipe reads it otherwise"
    nreal=$((nreal + 1))
done
[ "$nreal" -ge 3 ] && ok || bad "the recipe round trip ran on $nreal real exports"
# the example recipe of every built-in format (docs/recipes) reads the
# real export its note names, and is what --write-recipe writes for it
nrec=0
for r in "$(dirname "$0")"/../docs/recipes/*.recipe.json; do
    src=$(sed -n 's|.*"note": "reads \.\./shared/real/\([^"]*\) as matfit.*|\1|p' "$r")
    [ -n "$src" ] || { bad "$r: no note naming its real export"; continue; }
    [ -f "$SHARED/real/$src" ] || continue
    "$M" info "$SHARED/real/$src" --recipe "$r" --write-recipe "$T/doc.recipe.json" > /dev/null 2>"$T/err" &&
        python3 -c "import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
a.pop('note')
sys.exit(a != b)" "$r" "$T/doc.recipe.json" && ok || bad "$r: does not read $src as written"
    nrec=$((nrec + 1))
done
[ ! -d "$SHARED/real" ] || [ "$nrec" -ge 14 ] && ok || bad "the docs' recipes checked: $nrec"
# a delimiter an instrument's fixed layout does not use is refused, never
# ignored; a contract-style file the options cannot read is said as such
if [ -f "$SHARED/real/tga/TAInstruments_example_file.txt" ]; then
    expect 1 "--delimiter on a TA export" "$M" info "$SHARED/real/tga/TAInstruments_example_file.txt" --delimiter ';'
    has "$T/err" "whose columns are split by tabs; --delimiter ';' does not apply" "the fixed layout's delimiter said"
    expect 0 "--delimiter tab on a TA export" "$M" info "$SHARED/real/tga/TAInstruments_example_file.txt" --delimiter tab
fi
expect 1 "a contract file with a wrong --delimiter" "$M" info datasets/cpla-ref/dsc.csv --delimiter ';'
has "$T/err" "a contract-style file ('# key = value' lines, then a table) read as delimited text with the options given" "the contract-style reading said"
grep -q "neither a FORMATS.md file" "$T/err" && bad "a contract file said to be none" || ok
# where the table is: a settings table of numbers longer than the data
# above the names (the search takes it for the table) is passed by
# --header-line or --data-line; a recipe says the same, and a column found
# by a pattern with its unit (@UNIT); a line past the file or not a row is
# refused naming it
awk 'BEGIN { print "Settings"; for (i = 0; i < 80; i++) print i ";" 2 * i ";" 3 * i;
    print "Zeit;Weg;Kraft"; print "s;mm;kN";
    for (i = 0; i < 50; i++) printf "%g;%g;%g\n", i / 10, i / 1000, i * 0.0008 }' > "$T/placed.csv"
popts="--kind tensile --meta gauge_length_mm=50 --meta width_mm=10 --meta thickness_mm=1 --meta temperature_C=25"
expect 1 "a preamble table longer than the data" "$M" info "$T/placed.csv" $popts
has "$T/err" "header-line N, --data-line N" "the message names the options that place the table"
expect 0 "--header-line" "$M" info "$T/placed.csv" $popts --header-line 82
has "$T/out" "50 rows (header on line 82)" "the table under the given header"
has "$T/out" "force_N  *<- 'Kraft' in kN" "its units row read"
expect 0 "--data-line" "$M" info "$T/placed.csv" $popts --data-line 84
has "$T/out" "50 rows (header on line 82)" "the names found above the given first row"
expect 1 "--data-line on the units row" "$M" info "$T/placed.csv" $popts --data-line 83
has "$T/err" "placed.csv:83: --data-line 83: 's;mm;kN' is not the first row" "the line named"
expect 1 "--header-line past the file" "$M" info "$T/placed.csv" $popts --header-line 500
has "$T/err" "header-line 500 is past" "past the end said"
expect 2 "--data-line above --header-line" "$M" info "$T/placed.csv" --header-line 82 --data-line 10
expect 2 "--header-line not a number" "$M" info "$T/placed.csv" --header-line x
expect 0 "a column by pattern, in a stated unit" "$M" info "$T/placed.csv" $popts \
    --header-line 82 --map 'force_N=~^kr@N'
has "$T/out" "force_N  *<- 'Kraft' in kN, taken as N (--map)" "the pattern's column, its unit said"
has "$T/out" "force_N  *0 .. 0.0392" "read in the stated unit"
expect 1 "a pattern no column matches" "$M" info "$T/placed.csv" $popts --header-line 82 \
    --map 'force_N=~^load'
has "$T/err" "no column's name matches '^load'" "the pattern named"
expect 2 "a unit of another kind" "$M" info "$T/placed.csv" $popts --map 'force_N=Kraft@mm'
printf '{"matfit_recipe": 1, "kind": "tensile", "header_line": 82, "columns": {"force_N": {"pattern": "^kr", "unit": "N"}}, "meta": {"gauge_length_mm": 50, "width_mm": 10, "thickness_mm": 1, "temperature_C": 25}}\n' > "$T/placed.recipe.json"
expect 0 "a recipe placing the table" "$M" info --json "$T/placed.csv" --recipe "$T/placed.recipe.json"
cp "$T/out" "$T/placed_a.json"
expect 0 "its recipe written again" "$M" info "$T/placed.csv" --recipe "$T/placed.recipe.json" \
    --write-recipe "$T/placed2.recipe.json"
has "$T/placed2.recipe.json" '"header_line": 82' "the header line in the written recipe"
has "$T/placed2.recipe.json" '"unit": "N"' "the stated unit in the written recipe"
expect 0 "read through the written recipe" "$M" info --json "$T/placed.csv" --recipe "$T/placed2.recipe.json"
cmp -s "$T/out" "$T/placed_a.json" && ok || bad "the written recipe reads the file the same"
printf '{"matfit_recipe": 1, "header_line": "two"}\n' > "$T/badline.recipe.json"
expect 2 "a recipe's header_line not a number" "$M" info "$T/placed.csv" --recipe "$T/badline.recipe.json"
has "$T/err" "'header_line' takes a line number" "the key and what it takes"
# numbers with their thousands grouped, as a comma-delimited export
# quotes them ("1,004.80328"), or with --thousands a mark of its own: read
# as the numbers, random resistances of 1000-9000 ohm; a grouping that is
# not in threes is not a number
awk -v s="$(date +%N)" 'BEGIN { srand(s); r0 = 1000 + 8000 * rand(); print "T,R";
    for (i = 0; i < 30; i++) { T = 23 + i; R = r0 * (1 + 0.004 * (T - 25));
        printf "%.1f,\"%d,%03d.%05d\"\n", T, int(R / 1000), int(R) % 1000, int((R - int(R)) * 1e5) } }' > "$T/grouped.csv"
sed 's/,"\([0-9]*\),\([0-9.]*\)"$/;\1'"'"'\2/; s/^\([0-9.]*\),/\1;/; s/^T,R$/T;R/' "$T/grouped.csv" > "$T/apos.csv"
expect 0 "resistivity of grouped numbers" "$M" resistivity "$T/grouped.csv" --json --map temperature_C=T \
    --map resistance_ohm=R --meta length_mm=1000 --meta width_mm=1 --meta thickness_mm=1
cp "$T/out" "$T/grouped.json"
expect 0 "resistivity of grouped numbers, --thousands \\'" "$M" resistivity "$T/apos.csv" --json \
    --thousands "'" --map temperature_C=T --map resistance_ohm=R --meta length_mm=1000 \
    --meta width_mm=1 --meta thickness_mm=1
/usr/bin/python3 - "$T/grouped.json" "$T/out" "$T/grouped.csv" <<'PY' && ok || bad "grouped numbers read as the numbers"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
rows = [l.strip().split(",", 1) for l in open(sys.argv[3]).read().splitlines()[1:]]
r25 = [float(r.strip('"').replace(",", "")) for t, r in rows if t == "25.0"][0]
# rho = R * A / L = R * 1e-6 / 1 m: the reference resistivity the file's own at 25 degC
for d in (a, b):
    rho = d["rho_ref_ohm_m"] if "rho_ref_ohm_m" in d else d["fits"][0]["rho_ref_ohm_m"]
    assert abs(rho - r25 * 1e-6) < 1e-6 * r25 * 1e-6, (rho, r25)
PY
printf 'T,R\n23,"1,00.5"\n24,"1,004.5"\n25,"1,008.5"\n26,"1,012.5"\n27,"1,016.5"\n' > "$T/badgroup.csv"
expect 1 "a grouping not in threes" "$M" info "$T/badgroup.csv" --kind resistance --map temperature_C=T \
    --map resistance_ohm=R --meta length_mm=1 --meta width_mm=1 --meta thickness_mm=1
expect 2 "--thousands x" "$M" info "$T/grouped.csv" --thousands x
# a contract-style file ('# key = value' lines) with reading options the
# contract does not take: read with them, never with them ignored
{ printf '# test = resistance\n# length_mm = 1000\n# width_mm = 1\n# thickness_mm = 1\nT;R\n'
  awk 'BEGIN { for (i = 0; i < 20; i++) { T = 23 + i; s = sprintf("%.1f;%.4f", T, 100 * (1 + 0.004 * (T - 25))); gsub(/\./, ",", s); print s } }'; } > "$T/contract_semi.csv"
expect 1 "a ;-delimited contract file without options" "$M" info "$T/contract_semi.csv"
expect 0 "a ;-delimited contract file with --delimiter --decimal --map" "$M" resistivity --json \
    "$T/contract_semi.csv" --delimiter ';' --decimal , --map temperature_C=T --map resistance_ohm=R
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "the contract-style file read with the options"
import json, sys
d = json.load(open(sys.argv[1]))
rho = d["rho_ref_ohm_m"] if "rho_ref_ohm_m" in d else d["fits"][0]["rho_ref_ohm_m"]
assert abs(rho - 100e-6) < 1e-12, rho
PY
expect 1 "a contract file's line numbers kept" "$M" info "$T/contract_semi.csv" --delimiter ';' --decimal , \
    --map temperature_C=T --map resistance_ohm=Q
has "$T/err" "contract_semi.csv:5: --map resistance_ohm=Q: no column 'Q'" "the header's own line named"
# the same with CRLF line ends and more '# key = value' lines than the
# reader first makes room for
{ printf '# test = resistance\r\n'; for k in 1 2 3 4 5 6 7 8 9 10; do printf '# note_%d = lab %d\r\n' $k $k; done
  sed -n '2,$p' "$T/contract_semi.csv" | sed 's/$/\r/'; } > "$T/contract_crlf.csv"
expect 0 "a CRLF contract file with --delimiter --decimal --map" "$M" resistivity --json \
    "$T/contract_crlf.csv" --delimiter ';' --decimal , --map temperature_C=T --map resistance_ohm=R
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "the CRLF contract-style file read with the options"
import json, sys
d = json.load(open(sys.argv[1]))
rho = d["rho_ref_ohm_m"] if "rho_ref_ohm_m" in d else d["fits"][0]["rho_ref_ohm_m"]
assert abs(rho - 100e-6) < 1e-12, rho
PY
# an extensometer's strain under an instrument's name ('Tensile strain
# (Strain 1)': the parentheses a channel, not a unit) is the strain, and
# the modulus is the extensometer's, not the compliant crosshead's: a
# random E of 1-3 GPa, the crosshead carrying the machine's F/K too
awk -v s="$(date +%N)" 'BEGIN { srand(s); E = 1000 + 2000 * rand(); A = 40; K = 2000;
    print "Time (s),Extension (mm),Load (N),Tensile strain (Strain 1)";
    for (i = 0; i <= 60; i++) { e = i * 0.0002; F = E * e * A; printf "%d,%.6f,%.4f,%.7f\n", i, e * 50 + F / K, F, e }
    printf "%.6f\n", E * 1e6 > "/dev/stderr" }' > "$T/bluehill.csv" 2> "$T/bluehill_E"
expect 0 "modulus of an export with an extensometer channel" "$M" modulus --json "$T/bluehill.csv" --kind tensile \
    --meta width_mm=10 --meta thickness_mm=4 --meta temperature_C=23
/usr/bin/python3 - "$T/out" "$T/bluehill_E" <<'PY' && ok || bad "the extensometer's strain taken"
import json, sys
d = json.load(open(sys.argv[1]))
E = float(open(sys.argv[2]).read())
def find(o):
    if isinstance(o, dict):
        for k, v in o.items():
            if k in ("modulus_Pa", "E_Pa", "E") and isinstance(v, (int, float)):
                return v
            r = find(v)
            if r is not None:
                return r
    if isinstance(o, list):
        for v in o:
            r = find(v)
            if r is not None:
                return r
got = find(d)
assert got is not None and abs(got / E - 1) < 0.01, (got, E)
PY
expect 2 "calibrate --set without bending" "$M" calibrate --params "$T/evb/params.json" --heating datasets/actuator/heating_hinge1.csv --set 1 -o "$T/c.json"
expect 1 "calibrate a joule file as heating" "$M" calibrate --params "$T/evb/params.json" --heating "$R/joule_50mA_1.csv" -o "$T/c.json"
has "$T/err" "joule_50mA_1.csv: test = joule; the heating calibration takes test = actuator_heating" "calibrate names the wrong kind"
[ ! -e "$T/c.json" ] && ok || bad "a failed calibration wrote its parameter file"
# a set the recording lacks: nothing written
awk -F, 'NR <= 5 || $2 != 2' datasets/actuator/bending.csv > "$T/no2.csv"
expect 1 "calibrate on an absent set" "$M" calibrate --params "$T/evb/params.json" --bending "$T/no2.csv" --set 2 -o "$T/c.json"
has "$T/err" "hinge set 2 has fewer than 2 rows" "the absent set said"
[ ! -e "$T/c.json" ] && ok || bad "a failed calibration wrote its parameter file"
# the bending alone: the body's continuity recovered, the other sets better
expect 0 "calibrate on bending set 1" "$M" calibrate --json --params "$T/evb/params.json" --bending datasets/actuator/bending.csv --set 1 -o "$T/cb.json"
/usr/bin/python3 - "$T/out" "$AT" "$T/cb.json" <<'PY' && ok || bad "calibrate on bending: body_continuity, validation, the parameter file"
import json, sys
d, t, p = (json.load(open(f)) for f in sys.argv[1:])
bc = d["calibrated"]["body_continuity"]
assert abs(bc["value"] - t["geometry"]["body_continuity"]) < 0.1 * t["geometry"]["body_continuity"], bc
assert bc["stderr"] > 0 and bc["quantity"] == "actuator_body_continuity"
v = d["validation"]
assert len(v) == 5 and all(s["rms_deg"] < s["rms_deg_default"] for s in v), v
assert d["bending"]["calibration_set"] == "1"
q = p["quantities"]["actuator_body_continuity"]
assert q["value"] == bc["value"] and q["stderr"] == bc["stderr"]
prov = json.dumps(q)
assert "bending.csv" in prov and "sha256" in prov and "calibrated_on_hinge_set" in prov
PY
# heating and bending: the neck's width from the current, a warning where
# the model lacks the recording's physics (the sheet beside the neck, the
# IR on the encapsulation's face)
expect 0 "calibrate on heating and bending" "$M" calibrate --json --params "$T/evb/params.json" --heating datasets/actuator/heating_hinge1.csv --bending datasets/actuator/bending.csv --set 123 -o "$T/cal.json"
/usr/bin/python3 - "$T/out" "$AT" <<'PY' && ok || bad "calibrate on heating: the width, the warning, the validation"
import json, sys
d, t = (json.load(open(f)) for f in sys.argv[1:])
w = d["calibrated"]["hinge_width_mm"]
assert abs(w["value"] - t["geometry"]["hinge_width_mm"]) < 0.02 * t["geometry"]["hinge_width_mm"], w
assert "conductivity" in d["calibrated"]["cpla_k"]["quantity"]
assert d["warnings"] and "lacks physics" in d["warnings"][0]
assert all(s["rms_deg"] < s["rms_deg_default"] for s in d["validation"])
PY
expect 0 "predict with the calibrated file" "$M" predict heating --params "$T/cal.json"
has "$T/err" "calibrated in the parameter file: actuator_hinge_width" "predict says it uses the calibration"
has "$T/out" "10x6.6" "predict's hinge is the calibrated neck"
expect 0 "calibrate text" "$M" calibrate --params "$T/evb/params.json" --bending datasets/actuator/bending.csv -o "$T/cb2.json"
has "$T/out" "Validation (the other hinge sets, predicted, not fitted)" "calibrate's validation in the text"

# a hinge's heating recording against the actuator's heating model: the IR
# and the current in units of their noise; the recording (generated with
# the IR on the encapsulation's face and the sheet beside the neck as a
# node) is a mismatch whose best mechanism is the face's gradient
expect 1 "diagnose actuator_heating without params" "$M" diagnose datasets/actuator/heating_hinge1.csv
has "$T/err" "needs a parameter file" "the heating diagnosis asks for --params"
expect 0 "diagnose actuator_heating" "$M" diagnose --json --params "$T/evb/params.json" datasets/actuator/heating_hinge1.csv
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "the actuator heating diagnosis"
import json, sys
d = json.load(open(sys.argv[1]))
assert d["mismatch"] and d["verdict"] != "none"
single = [c for c in d["candidates"] if len(c["mechanisms"]) == 1]
best = max(single, key=lambda c: c["delta_bic"])
assert best["mechanism"] == "through_thickness_gradient", best["mechanism"]
assert set(d["detection_limits"]) == {"heat_spreading", "through_thickness_gradient", "sensor_lag"}
PY

# cross-test: the step's true Tg and delta cp, as the DSC would give them
for f in $(/usr/bin/python3 -c "import json; t=json.load(open('$CT'))['files']; print(' '.join(k for k in sorted(t) if t[k].get('cross_test')))"); do
    set -- $(/usr/bin/python3 -c "import json; t=json.load(open('$CT'))['files']['$f']; print(t['tg_dsc'], t['delta_cp'])")
    "$M" params "$T/evb/params.json" --set "tg_dsc=$1+-0.5 degC" --source 'the DSC' -o "$T/x1.json" >/dev/null 2>&1
    "$M" params "$T/x1.json" --set "delta_cp=$2+-0.02 J/(g*K)" --source 'the DSC' -o "$T/x2.json" >/dev/null 2>&1
    expect 0 "diagnose cross-test $f" "$M" diagnose --no-limits --params "$T/x2.json" --recalibrate datasets/concealed/$f
    has "$T/out" "Verdict: heat_capacity_step" "cross-test $f: the step named"
    has "$T/out" "the recording agrees with it" "cross-test $f: the DSC's evidence agrees"
done

# params --set: a datasheet quantity added, unit checked, nothing half-written
expect 0 "params set" "$M" params "$T/p.json" --set 'conductivity=0.30+-0.02 W/(m*K)' --source 'datasheet' -o "$T/pk.json"
expect 0 "params set list" "$M" params "$T/pk.json"
has "$T/out" "conductivity         W/(m\*K)    0.3 +/- 0.02" "params --set value and error"
expect 0 "export with conductivity" "$M" export --format abaqus "$T/pk.json"
grep -A1 '^\*CONDUCTIVITY' "$T/out" | grep -q '^0.3' && ok || bad "export lacks the set conductivity"
expect 1 "params set wrong unit" "$M" params "$T/p.json" --set 'conductivity=0.3 W/m/K' --source x -o "$T/pbad.json"
has "$T/err" "unit 'W/m/K'" "params --set names the bad unit"
[ ! -e "$T/pbad.json" ] && ok || bad "params --set wrote a file on bad input"
expect 2 "params set not a number" "$M" params "$T/p.json" --set 'conductivity=abc W' --source x -o "$T/pbad.json"
expect 2 "params set without source" "$M" params "$T/p.json" --set 'conductivity=1 W/(m*K)' -o "$T/pbad.json"
expect 2 "params set without -o" "$M" params "$T/p.json" --set 'conductivity=1 W/(m*K)' --source x

# The batch end to end, and its report.
expect 0 "batch" "$M" batch "$R" -o "$T/batch"
# every fitted function carries its parameters' covariance (the issue: not
# only their standard errors), its diagonal their standard errors
/usr/bin/python3 - "$T/batch/params.json" <<'PY' && ok || bad "a fitted function without its covariance"
import json, math, sys
q = json.load(open(sys.argv[1]))["quantities"]
fns = {k: v["function"] for k, v in q.items() if "function" in v}
assert {"E", "strength", "resistivity", "cp", "silicone"} <= set(fns), sorted(fns)
for k, f in fns.items():
    c, ps = f["covariance"], list(f["parameters"].values())
    assert c and len(c) == len(ps), k
    for i, p in enumerate(ps):
        if p["stderr"] is not None:
            assert abs(math.sqrt(c[i][i]) / p["stderr"] - 1) < 1e-6, (k, i)
        assert all(abs(c[i][j] - c[j][i]) <= 1e-12 * (abs(c[i][j]) + 1e-300) for j in range(len(ps))), k
PY
has "$T/out" "report.html" "batch says where the report is"
for f in dsc tma resistivity tensile modulus ogden joule diagnose bending; do
    [ -s "$T/batch/figures/$f.svg" ] && ok || bad "batch figure $f.svg missing or empty"
    [ -s "$T/batch/figures/$f.gp" ] && ok || bad "batch script $f.gp missing"
done
[ -s "$T/batch/report.html" ] && ok || bad "report.html missing"
# the bending recording diagnosed on the batch's own parameters
grep -q '"verdict": "gravity_sag"' "$T/batch/bending_diagnose.json" && ok || bad "batch: bending_diagnose.json lacks the sag"
grep -q "Verdict: gravity_sag" "$T/batch/bending_diagnose.txt" && ok || bad "batch: bending_diagnose.txt lacks the verdict"
# the resistance sweep whose linear fit is not adequate, diagnosed beside
# the fit: its curvature and hysteresis, in the files and on the page
grep -q '"verdict": "nonlinear_tcr+material_hysteresis"' "$T/batch/resistance_diagnose.json" &&
    grep -q "(its fit warns of a lack of fit)" "$T/batch/resistance_diagnose.txt" &&
    grep -q "Diagnosis of the fit's lack of fit" "$T/batch/report.html" && ok ||
    bad "batch: the resistance sweep's lack of fit not diagnosed beside its fit"
# a batch of TMA runs: the one whose two lines lack fit (a concealed
# indentation) is diagnosed and named; the clean one is not diagnosed
mkdir -p "$T/tmab"; cp datasets/concealed/tma_06.csv datasets/concealed/tma_01.csv "$T/tmab/"
expect 0 "batch of TMA runs" "$M" batch "$T/tmab" -o "$T/tmabo" --no-report
grep -c '^== ' "$T/tmabo/tma_diagnose.txt" | grep -q '^1$' &&
    grep -q "^== $T/tmab/tma_06.csv" "$T/tmabo/tma_diagnose.txt" &&
    grep -q '"verdict": "probe_indentation"' "$T/tmabo/tma_diagnose.json" && ok ||
    bad "batch: the TMA run that lacks fit not diagnosed (or the clean one diagnosed)"
# a batch of two tensile specimens, one bending before its proportional
# limit: its modulus fit warns of a lack of fit, the batch diagnoses it
# (and only it) as early_yield
mkdir -p "$T/tenb"
for kind in clean bent; do
    { printf '# test = tensile\n# temperature_C = 25\n# specimen = %s\n# width_mm = 13\n# thickness_mm = 2\n# gauge_length_mm = 50\n# rate_mm_per_min = 1\nstrain,stress_MPa\n' $kind
      awk -v bent=$([ $kind = bent ] && echo 1 || echo 0) 'BEGIN { srand(5); E = 1000
          for (i = 0; i <= 8000; i++) { e = 2.5e-6 * i; s = E * e
              if (bent && e > 0.003) s -= E * 0.5 * (e - 0.003) ^ 1.7 / 0.002 ^ 0.7
              if (e > 0.015) s = E * 0.015 + E * 0.005 * (1 - exp(-(e - 0.015) / 0.005))
              printf "%.8f,%.6f\n", e, s + 0.004 * (rand() - 0.5) } }'
    } > "$T/tenb/$kind.csv"
done
expect 0 "modulus of a bending specimen" "$M" modulus --json "$T/tenb/bent.csv"
has "$T/out" '"lack_of_fit": "lack of fit: the line read on strain' "the line's lack of fit said"
expect 0 "modulus of a straight specimen" "$M" modulus --json "$T/tenb/clean.csv"
has "$T/out" '"lack_of_fit": null' "no lack of fit on a straight line"
expect 0 "batch of tensile specimens" "$M" batch "$T/tenb" -o "$T/tenbo" --no-report
grep -c '^== ' "$T/tenbo/tensile_diagnose.txt" | grep -q '^1$' &&
    grep -q "^== $T/tenb/bent.csv" "$T/tenbo/tensile_diagnose.txt" &&
    grep -q '"verdict": "early_yield"' "$T/tenbo/tensile_diagnose.json" && ok ||
    bad "batch: the bending specimen not diagnosed (or the straight one diagnosed)"
# a batch of a silicone's cyclic recording with a Mullins softening: its
# later branches (not fitted) diagnosed beside the Ogden fit
mkdir -p "$T/unib"; cp "$T/mullins.csv" "$T/unib/"
expect 0 "batch of a cyclic silicone recording" "$M" batch "$T/unib" -o "$T/unibo" --no-report
grep -q '"verdict": "mullins_softening"' "$T/unibo/uniaxial_diagnose.json" && ok ||
    bad "batch: the cyclic recording's softening not diagnosed"
for q in $(grep -o '"[a-z_A-Z]*": {$' "$T/batch/params.json" | sed 's/"\(.*\)": {/\1/' | sort -u); do
    case "$q" in quantities|provenance|function|parameters|settings|metadata|details|stderr_with_lack_of_fit|value|slope|ref|E_glassy|E_rubbery|T_k|k|T_m|s|T_beta|m|x0|delta|width|slope2|mu1|alpha1|mu2|alpha2|mu3|alpha3) continue ;; esac
    grep -q "<td>$q</td>" "$T/batch/report.html" && ok || bad "report table lacks $q"
done
grep -c "<svg" "$T/batch/report.html" | grep -q '^10$' && ok || bad "report does not inline 10 figures"
# the joints with their 95 % bands, from the intervals the batch computed
# for the report (--no-report skips them), drawn by gnuplot as every
# figure of the report: its script and data beside it
grep -q "fill-opacity = '0.200000'" "$T/batch/figures/bending_joints.svg" && ok || bad "the bending figure has no band"
[ -f "$T/batch/figures/bending_joints.gp" ] && [ -f "$T/batch/figures/bending_joints.dat" ] && ok ||
    bad "the bending figure's script and data are not beside it"
grep -q '"joint_deg_ci95"' "$T/batch/bending.json" && ok || bad "the batch's bending.json lacks the intervals"
# every fit's figure has its residual pane below
for f in tma resistivity modulus ogden joule diagnose; do
    grep -q "set multiplot layout 2,1" "$T/batch/figures/$f.gp" && ok || bad "$f figure has no residual pane"
done
# the tensile curves by temperature: a panel per test temperature, each
# with its chord range shaded and every specimen's modulus line
ntemp=$(grep -c '"mean_Pa"' "$T/batch/modulus.json")
[ "$(grep -c "^set title '[0-9.]* degC (n [0-9]*): E " "$T/batch/figures/tensile.gp")" -eq "$ntemp" ] &&
    [ "$(grep -c '^set object 1 rect' "$T/batch/figures/tensile.gp")" -eq "$ntemp" ] && ok ||
    bad "the tensile figure: not one panel with its shaded range per temperature ($ntemp)"
# the DSC figure labels the enthalpy on each peak and onset, midpoint and end
# on the curve; its legend below the plot, never over the step
grep -q "J/g' at" "$T/batch/figures/dsc.gp" && grep -q "set label 'onset " "$T/batch/figures/dsc.gp" &&
    grep -q "set label 'midpoint " "$T/batch/figures/dsc.gp" && grep -q "set label 'end " "$T/batch/figures/dsc.gp" &&
    grep -q '^set key below' "$T/batch/figures/dsc.gp" && ok || bad "the DSC figure's labels"
# the TMA axes fit the data, not the extended lines; the scripts run from any folder
grep -q '^set yrange \[' "$T/batch/figures/tma.gp" && ok || bad "the TMA figure's y axis not fitted to the data"
(cd / && gnuplot -e png=1 "$T/batch/figures/tma.gp") 2>/dev/null && [ -s "$T/batch/figures/tma.png" ] &&
    file "$T/batch/figures/tma.png" 2>/dev/null | grep -q '1520 x 1040' && ok ||
    bad "a figure script run from another folder did not write its slide-sized PNG beside it"
# the page: contents, version and date, the inputs' hashes, functions as
# equations in their own names
for k in "<nav>" "href='#parameters'" "matfit $("$M" --version | cut -d' ' -f2)" "<th>SHA-256</th>" \
    "E(T) = (E_glassy+E_rubbery)/2" "strength_glassy" "white-space:pre-wrap"; do
    has "$T/batch/report.html" "$k" "the report page has $k"
done
grep -q "$(sha256sum "$R/dsc.csv" | cut -c1-64)" "$T/batch/report.html" && ok || bad "the DSC file's hash on the page"
# the DSC figure shades each event's area against its baseline: one block per event
nev=$(grep -c '^      "kind": "\(exo\|endo\)therm"' "$T/batch/dsc.json" || true)
nblk=$(awk 'NF==0{if(l)b++;l=0;next}{l=1}END{if(l)b++;print b+0}' "$T/batch/figures/dsc_events.dat")
[ "$nev" -ge 1 ] && [ "$nev" = "$nblk" ] && ok || bad "dsc figure shades $nblk event areas for $nev events"
# the stress-strain figure draws each curve's modulus line over its range:
# a finite line value on some rows of every block, undefined outside it
awk 'BEGIN{b=0;l=0;u=0;bad=0} NF==0{if(l>0){if(!n||!u)bad=1;b++;n=0;u=0;l=0};next}
     {l++; if($3=="NaN")u++; else n++} END{if(l>0&&(!n||!u))bad=1; exit !(b>=9&&!bad)}' \
    "$T/batch/figures/tensile.dat" && ok || bad "tensile figure lacks a per-curve modulus line range"
# a bad file among good ones: reported, the rest still run, exit 1
mkdir -p "$T/mixed/sub"; cp "$R"/dsc.csv "$R"/tma.csv "$T/mixed/sub/"; cp tests/bad/05_text_number.csv "$T/mixed/"
expect 1 "batch with a bad file" "$M" batch "$T/mixed" -o "$T/mixedout" --no-report
has "$T/err" "05_text_number.csv:6" "batch names the bad file"
[ -s "$T/mixedout/params.json" ] && ok || bad "batch wrote no parameters for the good files"
expect 2 "batch without -o" "$M" batch "$R"
# a bad file of a kind with good ones: the fit leaves it out, says so, exit 1
mkdir -p "$T/mixed2"; cp "$R"/tensile/*.csv "$T/mixed2/"; head -30 "$R/tensile/$(ls "$R/tensile" | head -1)" | sed '$s/.*/0.9,abc,1/' > "$T/mixed2/zz_bad.csv"
expect 1 "modulus skips an unreadable file" "$M" modulus --skip-unreadable -o "$T/m2.txt" "$T"/mixed2/*.csv
has "$T/err" "skipped: .*zz_bad.csv:" "skipped file named with its line"
grep -q "E(T)" "$T/m2.txt" && ok || bad "modulus did not fit the readable files"
expect 1 "modulus without --skip-unreadable" "$M" modulus -o "$T/m3.txt" "$T"/mixed2/*.csv
[ ! -e "$T/m3.txt" ] && ok || bad "a failed fit left its output file"
# --params-only: reading, every fit, the parameter file; nothing else
expect 0 "batch --params-only" "$M" batch --params-only "$R" -o "$T/ponly"
[ -s "$T/ponly/params.json" ] && [ -s "$T/ponly/modulus.txt" ] && ok || bad "params-only wrote no parameters or reports"
ls "$T/ponly" | grep -q 'json$' && [ "$(ls "$T/ponly"/*.json)" = "$T/ponly/params.json" ] && ok || bad "params-only wrote more than the parameter file: $(ls "$T/ponly")"
for q in E tg_dsc cte_below resistivity silicone h strength; do
    grep -q "\"$q\": {" "$T/ponly/params.json" && ok || bad "params-only lacks $q"; done
# do the batch's tests agree? Tg three ways, c against cp, rho against V/I
expect 1 "check --consistency of the reference batch" "$M" check --consistency "$T/ponly/params.json"
has "$T/out" "glass transition *tg_dsc *tg_tma .* agree" "Tg by DSC and TMA agree"
has "$T/out" "resistivity at 25 degC .* agree" "resistivity and V/I agree"
has "$T/out" "specific heat .* DISAGREE" "the lumped c is not the DSC's cp"
has "$T/err" "1 pair of tests disagree" "disagreement counted"
expect 1 "check --consistency json" "$M" check --consistency --json "$T/ponly/params.json"
has "$T/out" '"disagree": 1' "consistency json count"
"$M" params "$T/ponly/params.json" --set 'tg_tma=40+-0.1 degC' --source 'a bad run' -o "$T/pc.json" >/dev/null 2>&1
expect 1 "check --consistency with a wrong TMA Tg" "$M" check --consistency "$T/pc.json"
has "$T/out" "glass transition *tg_dsc *tg_tma .* DISAGREE" "a Tg 17 K off disagrees"
expect 2 "check --consistency with --against" "$M" check --consistency "$T/ponly/params.json" --against "$T/ponly/params.json"
# a quantity over several recordings says both parts of its uncertainty
/usr/bin/python3 -c 'import json,sys; q=json.load(open(sys.argv[1]))["quantities"]["h"]; d=q["details"]
assert d["files"] == 4 and q["stderr"] == max(d["fit_stderr"], d["scatter_stderr"]) or abs(q["stderr"] - max(d["fit_stderr"], d["scatter_stderr"])) < 1e-9 * q["stderr"]' "$T/ponly/params.json" && ok || bad "h lacks its uncertainty parts"
# the same parameters as the full batch (the fits run in two processes)
"$M" eval "$T/ponly/params.json" E 25 55 80 > "$T/e1.txt" 2>/dev/null
"$M" eval "$T/batch/params.json" E 25 55 80 > "$T/e2.txt" 2>/dev/null
cmp -s "$T/e1.txt" "$T/e2.txt" && ok || bad "params-only and the full batch disagree on E"
# concurrent writers to one parameter file lose nothing (the file's lock)
for k in 1 2 3 4 5; do
    rm -f "$T/conc.json"
    "$M" tma --write-params "$T/conc.json" -o "$T/c1.txt" "$R/tma.csv" 2>/dev/null &
    "$M" resistivity --write-params "$T/conc.json" -o "$T/c2.txt" "$R/resistance.csv" 2>/dev/null &
    "$M" dsc --write-params "$T/conc.json" -o "$T/c3.txt" "$R/dsc.csv" 2>/dev/null &
    wait
    for q in cte_below resistivity tg_dsc; do
        grep -q "\"$q\": {" "$T/conc.json" && ok || bad "concurrent writers lost $q (round $k)"; done
done
# diagnose --json-out: text and JSON from one run
expect 0 "diagnose json-out" "$M" diagnose -o "$T/dg.txt" --json-out "$T/dg.json" "$R/joule_50mA_1.csv"
grep -q '"verdict"' "$T/dg.json" && grep -q "Verdict" "$T/dg.txt" && ok || bad "diagnose --json-out did not write both"
[ -s "$T/batch/bending_compare.txt" ] && ok || bad "batch did not compare the bending recording"
expect 0 "predict bending compare" "$M" predict bending --params "$T/p.json" --compare "$R/bending.csv"
has "$T/out" "rms difference" "bending comparison"
has "$T/out" "the predictions' 95 % intervals: +/- " "the comparison's intervals said"
expect 0 "predict bending compare json" "$M" predict bending --params "$T/p.json" --compare "$R/bending.csv" --json
/usr/bin/python3 - "$T/out" <<'PY' && ok || bad "the comparison's predictions without their intervals"
import json, sys
rows = json.load(open(sys.argv[1]))["comparison"]["rows"]
assert rows
for r in rows:
    ci = r["predicted_deg_ci95"]
    assert len(ci) == 3 and all(lo < p < hi for (lo, hi), p in zip(ci, r["predicted_deg"])), r
PY
expect 0 "batch png" "$M" batch "$R" -o "$T/batchpng" --png
for f in dsc tma resistivity tensile modulus ogden joule diagnose bending; do
    [ -s "$T/batchpng/figures/$f.png" ] && ok || bad "batch --png wrote no $f.png"
done
[ ! -s "$T/batchpng/figures/gnuplot.log" ] && ok || bad "gnuplot complained: $(head -3 "$T/batchpng/figures/gnuplot.log")"
if [ -d "$SHARED/external/dragonskin30" ]; then
    expect 0 "ogden dragon skin" "$M" ogden "$SHARED/external/dragonskin30/dragonskin30_uniaxial.csv"
    has "$T/out" "strain from the crosshead" "crosshead caveat"
fi

# a link to nothing in a batch folder: named, exit 1, the rest still run
mkdir "$T/dangle"; cp "$R"/dsc.csv "$T/dangle/"; ln -s "$T/dangle/nothing.csv" "$T/dangle/gone.csv"
expect 1 "batch with a dangling link" "$M" batch --params-only "$T/dangle" -o "$T/dangle-out"
has "$T/err" "gone.csv: a symbolic link to nothing" "dangling link named"
[ -s "$T/dangle-out/params.json" ] && ok || bad "batch wrote nothing beside a dangling link"

# kill -9 at a random moment: the previous params.json stays whole (the new
# one replaces it by one rename at the end), and no child goes on writing
"$M" batch --no-report "$R" -o "$T/killed" >/dev/null 2>&1
"$M" params "$T/killed/params.json" > "$T/killed.ref" 2>&1
nq=$(head -1 "$T/killed.ref" | sed 's/.*, \([0-9]*\) quantities/\1/')
for delay in 0.01 0.03 0.05 0.08 0.12; do
    setsid "$M" batch --no-report "$R" -o "$T/killed" >/dev/null 2>&1 &
    sleep "$delay"; kill -9 -- -$! 2>/dev/null; wait $! 2>/dev/null
    sleep 0.1
    "$M" params "$T/killed/params.json" > "$T/killed.now" 2>&1
    n2=$(head -1 "$T/killed.now" | sed 's/.*, \([0-9]*\) quantities/\1/')
    [ "$n2" = "$nq" ] && ok || bad "kill -9 after ${delay}s left params.json with '$n2' quantities, expected $nq"
done
pgrep -f "batch --no-report $R -o $T/killed" >/dev/null && bad "a batch process outlived the kill" || ok

# A folder of two materials: never pooled, one run and parameter file each
mkdir "$T/twomat"
cp "$R"/tensile/tensile_25C_1.csv "$R"/tensile/tensile_25C_2.csv "$R"/dsc.csv "$R"/silicone_uniaxial.csv "$T/twomat/"
for f in "$R"/tensile/tensile_25C_3.csv "$R"/tensile/tensile_25C_4.csv; do
    sed 's/^# test = tensile/# test = tensile\n# material = PETG/' "$f" > "$T/twomat/petg_$(basename "$f")"
done
expect 0 "batch of two materials" "$M" batch --params-only "$T/twomat" -o "$T/twomat/out"
has "$T/err" "2 materials (CPLA, PETG)" "batch names the materials"
"$M" params "$T/twomat/out/PETG/params.json" > "$T/petg.txt" 2>&1
"$M" params "$T/twomat/out/CPLA/params.json" > "$T/cpla.txt" 2>&1
has "$T/petg.txt" "material 'PETG'" "PETG parameter file"
has "$T/cpla.txt" "material 'CPLA'" "CPLA parameter file"
has "$T/petg.txt" "silicone" "the silicone in every material's file"
has "$T/cpla.txt" "tg_dsc" "CPLA's DSC in its own file"
grep -q tg_dsc "$T/petg.txt" && bad "the CPLA DSC went into PETG's file" || ok
# one material named by the files: the parameter file names it (it said
# CPLA, the default for a file naming none); no limit on the materials
# (65, over the old 64), each in its own folder; a material name never
# leaves OUT (a '/' or a leading '.' becomes '_')
mkdir "$T/onemat"
cp "$T"/twomat/petg_* "$T/onemat/"
expect 0 "batch of one named material" "$M" batch --params-only "$T/onemat" -o "$T/onemat_out"
"$M" params "$T/onemat_out/params.json" > "$T/one.txt" 2>&1
has "$T/one.txt" "material 'PETG'" "the files' material named"
mkdir "$T/manymat"
n=0
while [ $n -lt 65 ]; do
    n=$((n + 1))
    sed "s/^# test = tensile/# test = tensile\n# material = M$n/" "$R"/tensile/tensile_25C_1.csv > "$T/manymat/m$n.csv"
done
sed 's|^# test = tensile|# test = tensile\n# material = ../evil|' "$R"/tensile/tensile_25C_2.csv > "$T/manymat/evil.csv"
expect 0 "batch of 66 materials" "$M" batch --params-only "$T/manymat" -o "$T/manymat_out"
[ "$(ls "$T/manymat_out" | wc -l)" -eq 66 ] && ok || bad "66 materials did not give 66 folders"
"$M" params "$T/manymat_out/M65/params.json" > "$T/m65.txt" 2>&1
has "$T/m65.txt" "material 'M65'" "the 65th material's own file"
[ -f "$T/manymat_out/_._evil/params.json" ] && [ ! -e "$T/evil" ] && ok || bad "a material named ../evil left the output folder"

# matfit check: the same batch passes against itself; a shifted one fails.
expect 0 "check self" "$M" check "$T/batch/params.json" --against "$T/batch/params.json"
has "$T/out" "PASS: 0 quantities" "check self table"
# warnings travel as data: in the parameter file beside their quantity,
# listed by check, failing it with --fail-on-warning
has "$T/batch/params.json" '"severity": "warning"' "params.json carries the fits' warnings"
has "$T/out" "WARNING resistivity: .*not adequate" "check lists the new file's warnings"
expect 1 "check --fail-on-warning" "$M" check "$T/batch/params.json" --against \
    "$T/batch/params.json" --fail-on-warning
has "$T/out" "warnings present (--fail-on-warning)" "--fail-on-warning says why"
sed 's/"severity": "warning"/"severity": "grave"/' "$T/batch/params.json" > "$T/badwarn.json"
expect 1 "a parameter file with a malformed warning" "$M" params "$T/badwarn.json"
has "$T/err" "each warning needs a 'severity'" "the malformed warning named"
sed 's/"value": 1210/"value": 1400/' "$T/batch/params.json" > "$T/shifted.json"
expect 1 "check shifted density" "$M" check "$T/shifted.json" --against "$T/batch/params.json"
has "$T/out" "density .* FAIL" "check names the failing quantity"
# --junit: the same verdict as JUnit XML (written whatever it is), a case
# per quantity, the failing one with its values and limit
expect 1 "check shifted density --junit" "$M" check "$T/shifted.json" --against "$T/batch/params.json" --junit "$T/check.xml"
python3 -c "import sys, xml.etree.ElementTree as E
r = E.parse(sys.argv[1]).getroot()
cases = r.findall('./testsuite/testcase')
bad = [c for c in cases if c.find('failure') is not None]
assert r.get('failures') == '1' and int(r.get('tests')) == len(cases) > 10, r.attrib
assert bad[0].get('name') == 'density' and '1400' in bad[0].find('failure').get('message')" "$T/check.xml" &&
    ok || bad "check --junit: the cases and the failing density"
expect 0 "check self --junit" "$M" check "$T/batch/params.json" --against "$T/batch/params.json" --junit "$T/check_ok.xml"
grep -q 'failures="0"' "$T/check_ok.xml" && ok || bad "a passing gate's JUnit has no failure"
expect 2 "--junit with --consistency" "$M" check --consistency "$T/batch/params.json" --junit "$T/c.xml"
expect 0 "check json" "$M" check --json "$T/batch/params.json" --against "$T/batch/params.json"
has "$T/out" '"pass": true' "check json"
expect 2 "check without reference" "$M" check "$T/batch/params.json"
# the gate: another material fails, an empty reference fails, a quantity the
# reference lacks fails, and the tolerances are the binary's wherever it runs
sed 's/"material": "[^"]*"/"material": "PETG"/' "$T/batch/params.json" > "$T/petg_params.json"
expect 1 "check another material" "$M" check "$T/petg_params.json" --against "$T/batch/params.json"
has "$T/out" "DIFFERENT MATERIAL" "check names the material"
"$M" params "$T/batch/params.json" --set 'conductivity=0.3+-0.02 W/(m*K)' --source test -o "$T/extra.json" >/dev/null 2>&1
expect 1 "check a quantity the reference lacks" "$M" check "$T/extra.json" --against "$T/batch/params.json"
has "$T/out" "conductivity .*NOT IN REFERENCE" "check names the extra quantity"
expect 1 "check against an empty reference" "$M" check tests/data/sample_params.json --against tests/data/empty_params.json
has "$T/out" "EMPTY REFERENCE" "check names the empty reference"
expect 1 "check an empty file against an empty reference" "$M" check tests/data/empty_params.json --against tests/data/empty_params.json
MABS=$(cd "$(dirname "$M")" && pwd)/$(basename "$M")
sed 's/"value": 1210/"value": 1400/' "$T/batch/params.json" > "$T/shift2.json"
(cd /tmp && "$MABS" check "$T/shift2.json" --against "$T/batch/params.json" >/dev/null 2>&1); got=$?
[ "$got" -eq 1 ] && ok || bad "check from /tmp: exit $got, expected 1 (the binary's tolerances)"
# export: the three formats, and the cards verified by CalculiX
for f in calculix abaqus ansys; do
    expect 0 "export $f" "$M" export --format $f "$T/batch/params.json"
done
has "$T/out" "TB,HYPER" "ansys hyperelastic card"
expect 2 "export bad format" "$M" export --format nastran "$T/batch/params.json"
if sh tests/ccx.sh "$M" "$T/batch/params.json" "$T/ccx" > "$T/ccx.out" 2>&1; then ok; else bad "CalculiX verification failed"; cat "$T/ccx.out" >&2; fi

# Right or flagged (#26): a unit-less heat flow refused naming the unit,
# its stated twin fitted; --strict writes nothing; params --set converts;
# the batch counts a file once and leaves out a link leaving its folder
if [ -d "$SHARED/real/dsc" ]; then
    NANO="$SHARED/real/dsc/decanoic_acid_run4.txt"
    expect 0 "info says the assumed unit" "$M" info --meta mass_mg=5 "$NANO"
    has "$T/out" "no unit stated: taken as mW" "info names the assumed unit"
    expect 1 "a unit-less uW heat flow refused" "$M" dsc --meta mass_mg=5 --write-params "$T/nano.json" "$NANO"
    has "$T/err" "physically impossible" "the impossible enthalpy named"
    has "$T/err" "heat_flow_mW='power\*0.001'" "the likely unit named with its --map"
    [ ! -e "$T/nano.json" ] && ok || bad "a refused fit wrote its parameter file"
    expect 0 "the stated unit fits" "$M" dsc --json --meta mass_mg=5 --map 'heat_flow_mW=power*0.001' "$NANO"
    python3 -c "
import json, sys
d = json.load(open('$T/out'))
peaks = [e for e in d['events'] if 30 < e['peak_C'] < 31.5]
sys.exit(0 if peaks and all(e['enthalpy_J_per_g'] < 350 for e in d['events']) else 1)" && ok || bad "the melting peak near 30.7 degC with a possible enthalpy"
    # (a filler fraction that makes the crystallinity impossible: a warning)
    expect 1 "--strict on a warning" "$M" dsc --strict --filler-fraction 0.9 --meta mass_mg=5 --map 'heat_flow_mW=power*0.001' --write-params "$T/strict.json" "$NANO"
    has "$T/err" "\-\-strict: " "--strict says why"
    [ ! -e "$T/strict.json" ] && ok || bad "--strict wrote its parameter file"
else
    echo "SKIPPED: $SHARED/real is absent (CI always has it)" >&2
fi
expect 0 "--strict on a clean fit" "$M" tma --strict datasets/cpla-ref/tma.csv
expect 0 "params --set in MPa" "$M" params "$T/batch/params.json" --set 'bond_strength=0.3 MPa' --source lap-shear -o "$T/bond.json"
expect 0 "eval the converted strength" "$M" eval "$T/bond.json" bond_strength
has "$T/out" "300000	.*	Pa" "0.3 MPa kept as 300000 Pa"
expect 1 "params --set another dimension" "$M" params "$T/batch/params.json" --set 'bond_strength=0.3 W/K' --source x -o "$T/bond2.json"
has "$T/err" "not of stress" "the dimension named"
expect 1 "params --set a negative strength" "$M" params "$T/batch/params.json" --set 'bond_strength=-5 Pa' --source x -o "$T/bond3.json"
[ ! -e "$T/bond2.json" ] && [ ! -e "$T/bond3.json" ] && ok || bad "a refused --set wrote a file"
mkdir -p "$T/once"
cp datasets/cpla-ref/joule_50mA_1.csv datasets/cpla-ref/joule_50mA_2.csv "$T/once/"
cp datasets/cpla-ref/joule_50mA_2.csv "$T/once/copy.csv"
ln -s joule_50mA_1.csv "$T/once/alias.csv"
ln -s "$(pwd)/datasets/cpla-ref/dsc.csv" "$T/once/outside.csv"
expect 1 "a batch with a link leaving it" "$M" batch --params-only "$T/once" -o "$T/once_out"
has "$T/err" "a symbolic link leaving the batch folder" "the outside link named"
has "$T/err" "counted once" "the file reached twice said"
python3 -c "
import json, sys
d = json.load(open('$T/once_out/params.json'))
files = [f['path'] for f in d['quantities']['heat_capacity']['provenance']['files']]
sys.exit(0 if len(files) == 2 else 1)" && ok || bad "the Joule fit pooled a file twice"
expect 0 "--follow-links" "$M" batch --params-only --follow-links "$T/once" -o "$T/once_out2"

# kill -9 at random moments of a fit writing three outputs, alternating two
# inputs: whatever survives is one run's (the -o text, --json-out and the
# parameter file agree on the break), and a clean run afterwards leaves no
# temporary file (a killed run's are swept)
mkdir -p "$T/kill"
awk -F, 'BEGIN{OFS=","} /^#/||/^time/{print;next}{$2=$2+7; print}' datasets/cpla-ref/tma.csv > "$T/kill/tma7.csv"
i=0; mixed=0
while [ $i -lt 24 ]; do
    in=datasets/cpla-ref/tma.csv; [ $((i % 2)) -eq 1 ] && in="$T/kill/tma7.csv"
    "$M" tma --write-params "$T/kill/p.json" --json-out "$T/kill/j.json" -o "$T/kill/o.txt" "$in" >/dev/null 2>&1 &
    pid=$!
    sleep "0.0$(( (i * 7) % 10 ))"
    kill -9 "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
    if [ -s "$T/kill/p.json" ] && [ -s "$T/kill/j.json" ] && [ -s "$T/kill/o.txt" ]; then
        python3 - "$T/kill" <<'PY' || mixed=$((mixed + 1))
import json, sys, re
d = sys.argv[1]
j = json.load(open(d + "/j.json"))["break_C"]
p = json.load(open(d + "/p.json"))["quantities"]["tg_tma"]["value"]
sys.exit(0 if abs(j - p) < 1e-6 else 1)
PY
    fi
    i=$((i + 1))
done
[ "$mixed" -eq 0 ] && ok || bad "kill -9: outputs of different runs side by side ($mixed times)"
"$M" tma --write-params "$T/kill/p.json" --json-out "$T/kill/j.json" -o "$T/kill/o.txt" datasets/cpla-ref/tma.csv >/dev/null 2>&1
ls "$T/kill" | grep -q '\.tmp\.' && bad "temporaries of killed runs left: $(ls "$T/kill" | grep '\.tmp\.' | head -3)" || ok

# Reliability, round three (#32): hostile JSON inputs, folders and names;
# rows that are not rows; --map factors; sidecars; covariances
mkfifo "$T/fifo.json"
expect 1 "params on a FIFO" timeout 10 "$M" params "$T/fifo.json"
has "$T/err" "not a regular file" "a FIFO parameter file refused"
expect 1 "eval on /dev/zero" timeout 10 "$M" eval /dev/zero E 25
expect 1 "--geometry a FIFO" timeout 10 "$M" predict heating --params "$T/batch/params.json" --geometry "$T/fifo.json"
expect 1 "--against /dev/urandom" timeout 10 "$M" check "$T/batch/params.json" --against /dev/urandom
expect 1 "--tolerances a FIFO" timeout 10 "$M" check "$T/batch/params.json" --against "$T/batch/params.json" --tolerances "$T/fifo.json"
head -c 70000000 /dev/zero | tr '\0' ' ' > "$T/huge.json"
expect 1 "a parameter file over the limit" "$M" params "$T/huge.json"
has "$T/err" "MATFIT_MAX_BYTES" "the limit and how to raise it said"
rm -f "$T/huge.json"
# a batch folder named with markup, and --material: escaped in report.html
mkdir -p "$T/<b>lot</b>"
cp datasets/cpla-ref/tma.csv datasets/cpla-ref/dsc.csv "$T/<b>lot</b>/"
expect 0 "batch of a folder named with markup" "$M" batch --material '<script>x</script>' "$T/<b>lot</b>" -o "$T/markup"
if [ -f "$T/markup/report.html" ]; then
    grep -q '<script>x' "$T/markup/report.html" && bad "--material written unescaped into report.html" || ok
    grep -q '<b>lot</b>' "$T/markup/report.html" && bad "the folder's name written unescaped" || ok
    has "$T/markup/report.html" '&lt;script&gt;' "--material escaped"
else bad "batch of a folder named with markup wrote no report"; fi
# a second run into a folder another run holds: refused at once
python3 - "$M" "$T" <<'PY' && ok || bad "a second batch into a locked folder was not refused"
import fcntl, os, subprocess, sys
m, t = sys.argv[1], sys.argv[2]
os.makedirs(t + "/locked", exist_ok=True)
f = open(t + "/locked/.matfit.lock", "w"); fcntl.flock(f, fcntl.LOCK_EX)
r = subprocess.run([m, "batch", "--params-only", "datasets/cpla-ref", "-o", t + "/locked"],
                   capture_output=True, text=True)
sys.exit(0 if r.returncode == 1 and "another matfit run" in r.stderr and
         not os.path.exists(t + "/locked/params.json") else 1)
PY
# --write-params through a symbolic link writes its target
cp "$T/batch/params.json" "$T/target.json"; ln -s target.json "$T/link.json"
expect 0 "--write-params through a link" "$M" tma --write-params "$T/link.json" datasets/cpla-ref/tma.csv
[ -L "$T/link.json" ] && ok || bad "--write-params replaced the link by a file"
# a text line inside a ramp of a generic export: refused, or left out as asked
python3 - "$T/ramp.txt" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("Time (s)\tTemperature (°C)\tHeat Flow (mW)\n")
    for i in range(2001):
        T = 30 + 0.05 * i
        f.write("%.2f\t%.3f\t%.5f\n" % (0.3 * i, T, -1 - 0.3 / (1 + math.exp(-(T - 60) / 1.5))))
        if i == 1000:
            f.write("Error: buffer overrun\n")
PY
expect 1 "a stray line inside a ramp" "$M" dsc --kind dsc --meta mass_mg=8 --meta rate_C_per_min=10 "$T/ramp.txt"
has "$T/err" "ramp.txt:1003: 'Error: buffer overrun' is not a row" "the stray line named"
expect 0 "--skip-bad-rows" "$M" dsc --skip-bad-rows --kind dsc --meta mass_mg=8 --meta rate_C_per_min=10 "$T/ramp.txt"
has "$T/out" "midpoint      60.0" "the whole ramp read past the stray line"
# UTF-16 that lost a byte
printf '\377\376' > "$T/u16.txt"; printf 'Time (s)\tTemperature (C)\tHeat Flow (mW)\n0\t30\t-1\n1\t31\t-1.1\n' | iconv -f UTF-8 -t UTF-16LE >> "$T/u16.txt"
head -c 41 "$T/u16.txt" > "$T/u16cut.txt"; tail -c +43 "$T/u16.txt" >> "$T/u16cut.txt"
expect 1 "UTF-16 missing a byte" "$M" info --kind dsc "$T/u16cut.txt"
has "$T/err" "odd number of bytes" "the lost byte said"
# --map: factors that are not numbers to scale by, unknown and repeated targets
for m in 'heat_flow_mW=Heat Flow/1e-320' 'heat_flow_mW=Heat Flow*0' 'heat_flow_mW=Heat Flow*1e309'; do
    expect 1 "--map $m" "$M" info --skip-bad-rows --kind dsc --meta mass_mg=8 --map "$m" "$T/ramp.txt"
    has "$T/err" "is not a finite, non-zero, normal number" "--map $m: the reason"
done
expect 1 "--map an unknown column" "$M" info --skip-bad-rows --kind dsc --meta mass_mg=8 --map 'heat_flow_mw=Heat Flow' "$T/ramp.txt"
has "$T/err" "has no column 'heat_flow_mw'" "the unknown target named"
expect 1 "--map twice" "$M" info --skip-bad-rows --kind dsc --meta mass_mg=8 --map 'heat_flow_mW=Heat Flow' --map 'heat_flow_mW=Time' "$T/ramp.txt"
has "$T/err" "bound twice" "the second binding refused"
# sidecars: a repeated key, a FIFO, a link to a file that is not one
cp datasets/cpla-ref/tma.csv "$T/side.csv"
printf 'initial_height_mm = 1\ninitial_height_mm = 2\n' > "$T/side.csv.meta"
expect 1 "a sidecar key given twice" "$M" info "$T/side.csv"
has "$T/err" "side.csv.meta:2: 'initial_height_mm' is given twice" "the repeated key named"
rm "$T/side.csv.meta"; mkfifo "$T/side.csv.meta"
expect 1 "a FIFO sidecar" timeout 10 "$M" info "$T/side.csv"
rm "$T/side.csv.meta"; ln -s /etc/hostname "$T/side.csv.meta"
expect 1 "a sidecar linked to another file" "$M" info "$T/side.csv"
rm "$T/side.csv.meta"
# a covariance that is not one
python3 - "$T/batch/params.json" "$T/asym.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
c = d["quantities"]["E"]["function"]["covariance"]
c[0][1] = c[0][1] * 3 + abs(c[0][0])
json.dump(d, open(sys.argv[2], "w"))
PY
expect 1 "an asymmetric covariance" "$M" params "$T/asym.json"
has "$T/err" "must be symmetric" "the covariance refused"
# export: a reference temperature below absolute zero, a density of 1e308
expect 2 "export --zero -300" "$M" export --zero -300 "$T/batch/params.json"
python3 -c "
import json, sys
d = json.load(open('$T/batch/params.json')); d['quantities']['density']['value'] = 1e308
json.dump(d, open('$T/dense.json', 'w'))"
expect 1 "export a density of 1e308" "$M" export "$T/dense.json"
has "$T/err" "dense.json: 'density' = 1e+308" "the file and the value named"
# a newline in a file's name is escaped in the diagnostics
nl="$T/a
b.csv"
sed 's/initial_height_mm = 1.7/initial_height_mm = -1/' datasets/cpla-ref/tma.csv > "$nl"
expect 1 "a file name with a newline" "$M" tma "$nl"
has "$T/err" 'a\\nb.csv:2' "the newline escaped"
[ "$(wc -l < "$T/err")" -eq 1 ] && ok || bad "a newline in a name forged a line of the diagnostics"

# the actuator within its physical limits: a hinge past the CPLA's melting
# onset is a failure (exit 1 under --strict, nothing written), a current
# above the thermal runaway's refused naming it, a negative pressure and
# two drives refused
P="$T/batch/params.json"
expect 0 "predict heating at 24 V" "$M" predict heating --params "$P" --voltage 24 --json
has "$T/out" '"severity": "failure"' "the melting hinge a failure in the JSON"
has "$T/err" "above the CPLA's melting onset" "the melting hinge said"
expect 1 "predict heating at 24 V --strict" "$M" predict heating --params "$P" --voltage 24 --strict -o "$T/melt.txt"
[ ! -e "$T/melt.txt" ] && ok || bad "predict --strict wrote its output"
expect 0 "predict heating at 12 V --strict" "$M" predict heating --params "$P" --voltage 12 --strict
for w in heating transient; do
    expect 1 "predict $w past the runaway" "$M" predict $w --params "$P" --current 0.2
    has "$T/err" "thermal runaway above 0.1" "predict $w: the runaway current named"
    grep -qi "nan" "$T/out" && bad "predict $w printed NaN" || ok
done
expect 2 "predict bending at a negative pressure" "$M" predict bending --params "$P" --pressure -5
expect 2 "predict heating with two drives" "$M" predict heating --params "$P" --voltage 12 --current 0.06
# past the model's validity: a joint beyond a quarter turn is a failure
# (random pressures far past the range; the paper's 24 psi silent), a
# history too long to hold refused naming its limit, an object larger than
# the finger and a tolerance past folding refused; a hinge that never
# reaches Tg says so (it said "Tg reached at 0.0 s")
far=$(awk -v s="$(date +%N)" 'BEGIN { srand(s); printf "%.0f", 10 ^ (4 + 2 * rand()) }')
expect 0 "predict bending at $far psi" "$M" predict bending --params "$P" --pressure "$far" --json
has "$T/err" "beyond the 90 deg the bending model describes" "a joint past the model's range said"
expect 1 "predict bending at $far psi --strict" "$M" predict bending --params "$P" --pressure "$far" --strict
expect 0 "predict bending at 24 psi" "$M" predict bending --params "$P" --pressure 24 --strict
grep -q "bending model describes" "$T/err" && bad "the paper's pressure flagged past the model" || ok
expect 2 "predict a history of 1e9 steps" "$M" predict heating --params "$P" --duration 1e7 --dt 0.01
has "$T/err" "MF_PREDICT_MAX_STEPS" "the history's limit named"
expect 2 "predict lock with an object larger than the finger" "$M" predict lock --params "$P" --object 1e6
has "$T/err" "larger than the finger" "the object's bound said"
expect 2 "predict lock with a tolerance of 1000 deg" "$M" predict lock --params "$P" --tolerance 1000
# the paper's payload (800 g held without failure): with the paper's own
# silicone (Dragon Skin 30, pulled to break) a failure below it is named
# with the assumptions it rests on; the finger pointing down as the
# gripper holds a hanging load lifts it above; the mount moves the
# payload only, never the joints
if [ -d "$SHARED/external/dragonskin30" ]; then
    cp "$P" "$T/pds.json"
    expect 0 "ogden dragon skin into the batch's file" "$M" ogden --meta to_break=yes \
        "$SHARED/external/dragonskin30/dragonskin30_uniaxial.csv" --write-params "$T/pds.json"
    expect 0 "predict lock, the paper's silicone" "$M" predict lock --params "$T/pds.json"
    has "$T/out" "! hinge_strength at [0-9]* g: below the 800 g the paper's finger held" \
        "a failure below the paper's 800 g flagged in the text"
    has "$T/err" "note: hinge_strength at [0-9]* g is below the 800 g.*mount_deg.*neck" \
        "the assumptions the failure rests on named"
    expect 0 "predict lock, horizontal, json" "$M" predict lock --json --params "$T/pds.json"
    cp "$T/out" "$T/m0.json"
    expect 0 "predict lock, pointing down, json" "$M" predict lock --json --params "$T/pds.json" --mount 90
    cp "$T/out" "$T/m90.json"
    expect 0 "predict lock active at 22 psi, the paper's silicone" "$M" predict lock --json \
        --params "$T/pds.json" --state active --pressure 22
    /usr/bin/python3 - "$T/m0.json" "$T/m90.json" "$T/out" <<'PY' && ok || bad "lock: the paper's payload and the mount"
import json, sys
h, d, act = (json.load(open(f)) for f in sys.argv[1:4])
lim = lambda x: {l["criterion"]: l["load_g"] for l in x["payload_limits"]}
below = h["paper_payload"]["below"]
assert h["paper_payload"]["held_g"] == 800 and [b["criterion"] for b in below] == ["hinge_strength"]
assert abs(below[0]["load_g"] - lim(h)["hinge_strength"]) < 1e-9 < lim(h)["hinge_strength"] < 800
# pointing down: the same failure as the horizontal run computed it, above the paper's load
assert abs(below[0]["load_g_pointing_down"] - lim(d)["hinge_strength"]) < 1e-6
assert lim(d)["hinge_strength"] >= 800 and d["paper_payload"]["below"] == []
assert lim(d)["hinge_rotation"] > lim(h)["hinge_rotation"]
assert h["locked_joint_deg"] == d["locked_joint_deg"] and h["active_joint_deg"] == d["active_joint_deg"]
# active, the paper's 22 psi: Dragon Skin 30 holds past 800 g (Ecoflex's
# strength would not: the silicone's source is the assumption)
assert lim(act)["silicone_body"] > 800 and act["paper_payload"]["below"] == [], act["paper_payload"]
PY
    expect 0 "predict lock, pointing down" "$M" predict lock --params "$T/pds.json" --mount 90
    grep -q "^ *! " "$T/out" && bad "a payload above the paper's flagged" || ok
    # the silicone's own limits: at the paper's 24 psi within them; at
    # 1000 psi past Dragon Skin 30's stretch at break (8.07): the body
    # bursts, a failure (exit 1 under --strict), never angles as if whole
    expect 0 "predict bending at 24 psi, the paper's silicone" "$M" predict bending --params "$T/pds.json" --pressure 24 --strict
    grep -q "stretches to" "$T/err" && bad "the paper's pressure flagged past the silicone's limits" || ok
    expect 1 "predict bending at 1000 psi --strict" "$M" predict bending --params "$T/pds.json" --pressure 1000 --strict
    has "$T/err" "the silicone stretches to [0-9.]* at hinge [123], past its stretch at break (8.07): the body bursts" \
        "the burst named with the stretch and the limit"
    expect 1 "predict transient at 1000 psi --strict" "$M" predict transient --params "$T/pds.json" --pressure 1000 --dt 20 --strict
    has "$T/err" "past its stretch at break" "the transient's burst named"
fi
# an Ogden pair whose Drucker range ends at a stretch of 1.40 (mu 0.5 and
# -0.05 MPa, alpha 2 and 6): within it at 4 psi, past it at 60 psi
/usr/bin/python3 - "$P" "$T/unstable.json" <<'PY' && ok || bad "the unstable silicone's file"
import json, sys
d = json.load(open(sys.argv[1]))
d["quantities"]["silicone"]["function"] = {"form": "ogden2", "variable": "stretch", "equation": "", "range": [1, 7],
    "parameters": {"mu1": {"value": 0.5e6, "unit": "Pa", "stderr": None}, "alpha1": {"value": 2.0, "unit": "1", "stderr": None},
                   "mu2": {"value": -0.05e6, "unit": "Pa", "stderr": None}, "alpha2": {"value": 6.0, "unit": "1", "stderr": None}}}
d["quantities"]["silicone"].pop("details", None)
json.dump(d, open(sys.argv[2], "w"))
PY
expect 0 "predict bending at 4 psi, an unstable silicone" "$M" predict bending --params "$T/unstable.json" --pressure 4 --strict
expect 1 "predict bending at 60 psi, an unstable silicone" "$M" predict bending --params "$T/unstable.json" --pressure 60 --strict
has "$T/err" "past the Drucker-stable range of its Ogden terms (up to 1.4)" "the Drucker range named"
# the made dimensions' standard errors (a printer's tolerance by default)
# in the intervals, and --sensitivity: each input's share of each output's
# variance; a share is the squared half difference over +/- one standard
# error of that input alone over the variance, checked here by running
# the model at the two dimensions by hand
expect 0 "predict lock --sensitivity" "$M" predict lock --json --params "$P" --sensitivity
cp "$T/out" "$T/sens.json"
for d in 5.885 6.115; do
    printf '{"hinge_width_mm": %s}\n' $d > "$T/ht.json"
    expect 0 "predict lock at a neck $d mm wide" "$M" predict lock --json --params "$P" \
        --geometry "$T/ht.json" --uncertainty none
    cp "$T/out" "$T/ht$d.json"
done
printf '{"hinge_thickness_mm": {"value": 5, "se": 0}}\n' > "$T/ht.json"
expect 0 "predict lock, the neck's thickness exact" "$M" predict lock --json --params "$P" \
    --geometry "$T/ht.json" --sensitivity
cp "$T/out" "$T/htx.json"
/usr/bin/python3 - "$T/sens.json" "$T/ht5.885.json" "$T/ht6.115.json" "$T/htx.json" <<'PY' && ok || bad "predict --sensitivity: the shares"
import json, sys
s, lo, hi, x = (json.load(open(f)) for f in sys.argv[1:5])
out = {e["output"]: e for e in s["sensitivity"]}
assert set(out) >= {"max_payload_g", "locked_joint1_deg", "active_joint1_deg"}
for e in s["sensitivity"]:
    if e["sd"] is not None:
        assert abs(sum(i["share"] for i in e["inputs"]) - 1) < 1e-9, e
        shares = [i["share"] for i in e["inputs"]]
        assert shares == sorted(shares, reverse=True)
p = out["max_payload_g"]
share = {i["input"]: i["share"] for i in p["inputs"]}
d = 0.5 * (hi["max_payload_g"] - lo["max_payload_g"])
assert abs(d * d / p["sd"] ** 2 - share["hinge_width_mm"]) < 1e-6, (d, p)
# the interval's half width is 1.96 sd
ci = s["max_payload_g_ci95"]
assert abs((ci[1] - ci[0]) / 3.919927969 - p["sd"]) < 1e-6 * p["sd"]
# the geometry's inputs in the document, the exact one left out
assert "hinge_thickness_mm" in s["uncertainty"]["inputs"] and "hinge_width_mm" in s["uncertainty"]["inputs"]
assert "hinge_thickness_mm" not in x["uncertainty"]["inputs"]
xs = {e["output"]: e for e in x["sensitivity"]}["max_payload_g"]
assert "hinge_thickness_mm" not in [i["input"] for i in xs["inputs"]] and xs["sd"] < p["sd"]
PY
expect 0 "predict heating --sensitivity, text" "$M" predict heating --params "$P" --sensitivity
has "$T/out" "^Sensitivity (linearised" "the sensitivity's text"
has "$T/out" "steady_current_A (sd [0-9.e-]*): hinge_[a-z]*_mm [0-9]* %" "a dimension leads the current's variance"
expect 0 "predict lock --sensitivity --figure" "$M" predict lock --params "$P" --sensitivity --figure "$T/tornado.svg"
has "$T/tornado.svg" "What max_payload_g depends on" "the tornado's title"
has "$T/tornado.svg" "1 hinge_thickness_mm [0-9]* %" "the tornado's largest bar first"
expect 0 "predict bending --sensitivity --uncertainty mc" "$M" predict bending --json --params "$P" \
    --sensitivity --uncertainty mc --draws 50
has "$T/out" '"sensitivity"' "the sensitivity beside Monte Carlo intervals"
# any number of hinges (1-9) at any positions: a heated hinge's joint is
# its own section's, whatever the count; the defaults each hinge alone and
# all; every output sized by the geometry; a set naming a hinge the
# geometry lacks refused; a recording of three joints refused against five
printf '{"hinge_pos_mm": [20, 45, 70, 95, 120]}\n' > "$T/g5.json"
printf '{"hinge_pos_mm": [70]}\n' > "$T/g1.json"
expect 0 "predict bending, five hinges" "$M" predict bending --json --params "$P" --geometry "$T/g5.json" --pressure 24 --sensitivity
cp "$T/out" "$T/b5.json"
expect 0 "predict bending, three hinges" "$M" predict bending --json --params "$P" --pressure 24
cp "$T/out" "$T/b3.json"
expect 0 "predict bending, one hinge" "$M" predict bending --json --params "$P" --geometry "$T/g1.json" --pressure 24
cp "$T/out" "$T/b1.json"
expect 0 "predict lock, five hinges" "$M" predict lock --json --params "$P" --geometry "$T/g5.json"
cp "$T/out" "$T/l5.json"
expect 0 "predict transient, five hinges" "$M" predict transient --json --params "$P" --geometry "$T/g5.json" --active 24 --dt 20
cp "$T/out" "$T/t5.json"
/usr/bin/python3 - "$T/b5.json" "$T/b3.json" "$T/b1.json" "$T/l5.json" "$T/t5.json" <<'PY' && ok || bad "any number of hinges"
import json, sys
b5, b3, b1, l5, t5 = (json.load(open(f)) for f in sys.argv[1:6])
assert [r["active"] for r in b5["rows"]] == ["1", "2", "3", "4", "5", "12345"]
assert [r["active"] for r in b1["rows"]] == ["1"]
assert all(len(r["joint_deg"]) == 5 and len(r["joint_deg_ci95"]) == 5 for r in b5["rows"])
hot3 = b3["rows"][0]["joint_deg"][0]           # hinge 1 alone, 24 psi
assert abs(b5["rows"][0]["joint_deg"][0] - hot3) < 1e-9 and abs(b1["rows"][0]["joint_deg"][0] - hot3) < 1e-9
# all five heated: each joint the heated hinge's; the tip turns by their sum and the stretches'
allh = b5["rows"][5]
assert all(abs(j - hot3) < 1e-9 for j in allh["joint_deg"])
assert sum(allh["joint_deg"]) < allh["tip_angle_deg"] < sum(allh["joint_deg"]) + 10
assert len(l5["active_joint_deg"]) == 5 == len(l5["locked_joint_deg"]) == len(l5["locked_joint_deg_ci95"])
assert len(l5["hinges"]) == 5 and l5["active"] == "12345"
assert len(t5["locked_joint_deg"]) == 5 and "joint5_deg" in t5 and "joint5_deg_ci95" in t5 and "joint6_deg" not in t5
assert t5["locked_joint_deg"][1] > 1 and t5["locked_joint_deg"][0] < 0.1   # hinge 2 heated, 1 cold
names = {e["output"] for e in b5["sensitivity"]}
assert "joint5_deg at 24 psi, hinges 5" in names
PY
expect 0 "predict transient --csv, five hinges" "$M" predict transient --csv --params "$P" --geometry "$T/g5.json" --dt 30
head -1 "$T/out" | grep -q ',joint5_deg,joint5_deg_lo,joint5_deg_hi$' && ok || bad "the transient's CSV lacks joint 5"
expect 2 "predict bending, hinge 6 of five" "$M" predict bending --params "$P" --geometry "$T/g5.json" --active 6
has "$T/err" "hinge set 6 names a hinge this actuator does not have (its geometry has 5" "the missing hinge named"
printf '{"hinge_pos_mm": [10, 20, 30, 40, 50, 60, 70, 80, 90, 100]}\n' > "$T/g10.json"
expect 1 "predict bending, ten hinges" "$M" predict bending --params "$P" --geometry "$T/g10.json"
has "$T/err" "1 to 9 numbers" "the hinges' limit named"
expect 1 "predict bending --compare, five hinges" "$M" predict bending --params "$P" --geometry "$T/g5.json" \
    --compare datasets/cpla-ref/bending.csv
has "$T/err" "holds the joints of 3 hinges" "a three-joint recording against five hinges refused"
# one drive per hinge: each hinge at its own temperature, as if driven alone
# (per_hinge_runs WHAT NAME ARGS...: 12,0,9 V into NAME.json, hinge 1 alone
# at 12 V into NAME1.json, hinge 3 alone at 9 V into NAME3.json)
per_hinge_runs() {
    w=$1; nm=$2; shift 2
    for run in "12,0,9|" "12|1" "9|3"; do
        v=${run%|*}; a=${run#*|}
        expect 0 "predict $w --voltage $v ${a:+--active $a}" "$M" predict "$w" --json --params "$P" \
            --voltage "$v" ${a:+--active "$a"} "$@"
        cp "$T/out" "$T/$nm$a.json"
    done
}
per_hinge_runs bending d --pressure 24
expect 0 "predict heating at 9 V" "$M" predict heating --json --params "$P" --voltage 9
cp "$T/out" "$T/h9.json"
/usr/bin/python3 - "$T/d.json" "$T/d1.json" "$T/d3.json" "$T/h9.json" <<'PY' && ok || bad "one drive per hinge"
import json, sys
d, d1, d3, h9 = (json.load(open(f)) for f in sys.argv[1:5])
r = d["rows"]
assert len(r) == 1 and r[0]["active"] == "13", r
assert abs(r[0]["joint_deg"][0] - d1["rows"][0]["joint_deg"][0]) < 1e-9
assert abs(r[0]["joint_deg"][2] - d3["rows"][0]["joint_deg"][2]) < 1e-9
T = d["drives"]["hinge_temperature_C"]
assert T[1] is None and abs(T[2] - h9["steady_C"]) < 1e-9 and abs(T[0] - d1["hinge_temperature_C"]) < 1e-9
assert d["drives"]["value"] == [12, 0, 9] and d["drives"]["drive"] == "voltage"
PY
expect 0 "predict bending --voltage 12,0,9, text" "$M" predict bending --params "$P" --voltage 12,0,9 --pressure 24
has "$T/out" "each hinge at its own drive: [0-9.]*, -, [0-9.]* degC" "the per-hinge temperatures in the text"
expect 0 "predict lock --current per hinge" "$M" predict lock --params "$P" --current 0.05,0.06,0
has "$T/out" "hinges 12:" "the driven hinges are the lock's set"
per_hinge_runs transient te --dt 20
/usr/bin/python3 - "$T/te.json" "$T/te1.json" "$T/te3.json" <<'PY' && ok || bad "transient: one drive per hinge"
import json, sys
e, e1, e3 = (json.load(open(f)) for f in sys.argv[1:4])
assert e["joint1_deg"] == e1["joint1_deg"] and e["joint3_deg"] == e3["joint3_deg"]
assert e["locked_joint_deg"][0] == e1["locked_joint_deg"][0] and e["locked_joint_deg"][2] == e3["locked_joint_deg"][2]
h = {x["hinge"]: x for x in e["hinges"]}
assert sorted(h) == [1, 3] and h[1]["hinge_C"] == e1["hinge_C"] and h[3]["hinge_C"] == e3["hinge_C"]
assert e["hinge_C"] == e1["hinge_C"] and e["max_hinge_C"] == e1["max_hinge_C"]   # the hottest's
assert e["time_to_tg_s"] == min(t for t in (e1["time_to_tg_s"], e3["time_to_tg_s"]) if t is not None)
PY
expect 0 "predict transient --voltage 12,0,9, text" "$M" predict transient --params "$P" --voltage 12,0,9 --dt 20
has "$T/out" "hinges 13 heated at 12, 9 V" "each hinge's drive in the text"
expect 2 "predict heating with a drive per hinge" "$M" predict heating --params "$P" --voltage 12,9,6
has "$T/err" "heats one hinge" "the heating's one hinge said"
expect 2 "predict bending, a drive per hinge and --active" "$M" predict bending --params "$P" --voltage 12,9,6 --active 1
expect 2 "predict bending, no hinge driven" "$M" predict bending --params "$P" --voltage 0,0,0
expect 2 "predict bending, two drives for three hinges" "$M" predict bending --params "$P" --voltage 12,9
has "$T/err" "2 drives, one per hinge, for an actuator of 3 hinges" "the drives' count said"
expect 2 "predict lock --mount 120" "$M" predict lock --params "$P" --mount 120
has "$T/err" "option 'mount' takes" "the mount's range said"
expect 2 "predict bending --mount" "$M" predict bending --params "$P" --mount 90
printf '{"mount_deg": 90}\n' > "$T/mount.json"
expect 0 "predict lock, mount from the geometry" "$M" predict lock --json --params "$P" --geometry "$T/mount.json"
cp "$T/out" "$T/mg.json"
expect 0 "predict lock --mount 90" "$M" predict lock --json --params "$P" --mount 90
cmp -s "$T/out" "$T/mg.json" && ok || bad "the geometry's mount_deg and --mount differ"
printf '{"mount_deg": 0}\n' > "$T/mount.json"
expect 0 "predict lock, mount 0 from the geometry" "$M" predict lock --params "$P" --geometry "$T/mount.json"
printf '{"mount_deg": -10}\n' > "$T/mount.json"
expect 1 "predict lock, a mount of -10 deg" "$M" predict lock --params "$P" --geometry "$T/mount.json"
has "$T/err" "mount_deg = -10: expected" "the geometry's mount range said"
# a release while the hinges are hot: no glass formed under the pressure,
# the joints spring back and stay back as the unloaded hinges cool (they
# never regrow); released while cooling, the share formed so far holds,
# constant afterwards
for rel in 150 220 600; do
    expect 0 "predict transient released at $rel s" "$M" predict transient --csv --params "$P" --dt 10 --release $rel
    cp "$T/out" "$T/rel$rel.csv"
done
/usr/bin/python3 - "$T/rel150.csv" "$T/rel220.csv" "$T/rel600.csv" <<'PY' && ok || bad "transient: the joints after a release"
import csv, sys
runs = [list(csv.DictReader(open(f))) for f in sys.argv[1:4]]
after = []
for rows, rel in zip(runs, (150, 220, 600)):
    j = [float(r["joint1_deg"]) for r in rows if float(r["time_s"]) >= rel]
    assert all(b <= a + 1e-12 for a, b in zip(j, j[1:])), (rel, j[:8])  # never regrows
    before = max(float(r["joint1_deg"]) for r in rows if float(r["time_s"]) < rel)
    after.append((j[0], before))
# released hot (the drive still on): nothing held; later, more of the bend
assert after[0][0] < 0.01 * after[0][1], after
assert after[0][0] < after[1][0] <= after[2][0] < after[2][1], after
PY
expect 0 "predict transient at 9 V" "$M" predict transient --params "$P" --voltage 9
has "$T/out" "not reached" "Tg not reached said"
grep -q "reached at 0.0 s" "$T/out" && bad "a Tg never reached printed at 0.0 s" || ok
# inputs no actuator can have are refused naming them, before the model
# fails on them as a "runaway": a hinge outside the finger (at a random
# place past its end), overlapping hinges, a text position, a chamber
# fraction over 1, an ambient below absolute zero; a parameter file with a
# random negative specific heat or an h of 1e308
past=$(awk -v s="$(date +%N)" 'BEGIN { srand(s); printf "%.1f", 141 + 1000 * rand() }')
for g in "{\"hinge_pos_mm\": [30, 70, $past]}|not inside the finger" \
         '{"hinge_pos_mm": [30, 32, 110]}|overlap' '{"hinge_pos_mm": ["a", 70, 110]}|not a number' \
         '{"chamber_fraction": 5}|at most 1' '{"ambient_C": -500}|absolute zero' \
         '{"hinge_width_mm": {"value": 6, "se": -1}}|0 <= S < V/2' \
         '{"hinge_width_mm": {"value": 6, "se": 4}}|0 <= S < V/2' \
         '{"hinge_width_mm": {"value": 6}}|0 <= S < V/2' \
         '{"chamber_fraction": {"value": 0.8, "se": 0.1}}|only a made dimension'; do
    printf '%s\n' "${g%|*}" > "$T/geo_bad.json"
    expect 1 "predict with geometry ${g%|*}" "$M" predict bending --params "$P" --geometry "$T/geo_bad.json"
    has "$T/err" "${g#*|}" "the geometry's fault named (${g#*|})"
done
echo '{"hinge_pos_mm": [30, 70, 110]}' > "$T/geo_ok.json"
expect 0 "predict with a valid geometry" "$M" predict bending --params "$P" --geometry "$T/geo_ok.json"
cp_bad=$(awk -v s="$(date +%N)" 'BEGIN { srand(s); printf "%.1f", -1 - 5000 * rand() }')
for q in "specific_heat=$cp_bad" "h=1e308"; do
    python3 -c "
import json, sys
d = json.load(open(sys.argv[1])); k, v = sys.argv[2].split('=')
d['quantities'][k]['value'] = float(v); json.dump(d, open(sys.argv[3], 'w'))" "$P" "$q" "$T/imp.json"
    expect 1 "predict on a parameter file with $q" "$M" predict heating --params "$T/imp.json"
    has "$T/err" "${q%%=*} = .* is physically impossible" "the impossible ${q%%=*} named"
    grep -q "runaway" "$T/err" && bad "an impossible ${q%%=*} said as a runaway" || ok
done
# a calibrated geometry and an explicit --geometry: the explicit one wins,
# the conflict said (the calibrated one won silently); params --set of an
# actuator quantity judged (a continuity of 50, a neck of 300 mm refused);
# a calibrated neck wider than the sheet left out and said
expect 0 "params --set a calibrated neck" "$M" params "$P" --set 'actuator_hinge_width=4 mm' --source test -o "$T/cal4.json"
echo '{"hinge_width_mm": 5}' > "$T/geo_w5.json"
expect 0 "predict with both" "$M" predict heating --params "$T/cal4.json" --geometry "$T/geo_w5.json" --json
has "$T/err" "not actuator_hinge_width = 4 (the geometry file's hinge_width_mm = 5 wins)" "the conflict said"
cp "$T/out" "$T/both.json"
"$M" predict heating --params "$P" --geometry "$T/geo_w5.json" --json > "$T/w5.json" 2>/dev/null
python3 -c "
import json, sys
a, b = (json.load(open(f))['steady_C'] for f in sys.argv[1:])
sys.exit(0 if a == b else 1)" "$T/both.json" "$T/w5.json" && ok || bad "the explicit geometry did not win over the calibration"
expect 1 "params --set a continuity of 50" "$M" params "$P" --set 'actuator_body_continuity=50 1' --source t -o "$T/c50.json"
expect 1 "params --set a neck of 300 mm" "$M" params "$P" --set 'actuator_hinge_width=300 mm' --source t -o "$T/w300.json"
expect 0 "params --set a neck of 25 mm" "$M" params "$P" --set 'actuator_hinge_width=25 mm' --source t -o "$T/w25.json"
expect 0 "predict with a neck wider than the sheet" "$M" predict heating --params "$T/w25.json"
has "$T/err" "wider than the sheet" "a neck wider than the sheet left out, said"
# --compare at the recording's own drive (a random one), said; an explicit
# drive wins and the difference is said; the reference's 12 V silent
dv=$(awk -v s="$(date +%N)" 'BEGIN { srand(s); printf "%.1f", 6 + 5 * rand() }')
sed "s/^# drive = 12 V per activated hinge/# drive = $dv V per activated hinge/" "$R/bending.csv" > "$T/bend_dv.csv"
expect 0 "compare with a recording at $dv V" "$M" predict bending --params "$P" --compare "$T/bend_dv.csv" --json
has "$T/err" "recording's own drive, $(printf %g "$dv") V" "the recording's drive said"
python3 -c "
import json, sys
print(json.load(open(sys.argv[1]))['comparison']['rms_deg'])" "$T/out" > "$T/rms_own" 2>/dev/null
expect 0 "compare at an explicit 12 V" "$M" predict bending --params "$P" --compare "$T/bend_dv.csv" --voltage 12 --json
has "$T/err" "not the recording's own" "the explicit drive's conflict said"
python3 -c "
import json, sys
print(json.load(open(sys.argv[1]))['comparison']['rms_deg'])" "$T/out" > "$T/rms_12" 2>/dev/null
[ -s "$T/rms_own" ] && ! cmp -s "$T/rms_own" "$T/rms_12" && ok || bad "the recording's drive did not change the comparison"
expect 0 "compare with the reference recording" "$M" predict bending --params "$P" --compare "$R/bending.csv"
grep -q "drive" "$T/err" && bad "the reference's 12 V drive said as a difference" || ok
# the times do not depend on the output step: at a random coarse --dt and a
# random --on off its grid, the time to Tg, the cooling time and the
# transient's locked angle equal the fine step's (to 0.05 s and 1e-3 deg;
# --dt 100 moved the time to Tg from 74.9 to 90 s, and the drive held on to
# the next step past --on)
read cdt con <<EOF2
$(awk -v s="$(date +%N)" 'BEGIN { srand(s); printf "%.1f %.1f", 10 + 90 * rand(), 101 + 150 * rand() }')
EOF2
for w in heating transient; do
    "$M" predict $w --params "$P" --on "$con" --dt 0.5 --json > "$T/fine.json" 2>/dev/null
    expect 0 "predict $w --dt $cdt --on $con" "$M" predict $w --params "$P" --on "$con" --dt "$cdt" --json
    python3 -c "
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
ok = abs(a['time_to_tg_s'] - b['time_to_tg_s']) < 0.05
if sys.argv[3] == 'heating':
    ok = ok and abs(a['cooling_time_s'] - b['cooling_time_s']) < 0.05
else:
    ok = ok and all(abs(x - y) < 1e-3 for x, y in zip(a['locked_joint_deg'], b['locked_joint_deg']))
sys.exit(0 if ok else 1)" "$T/fine.json" "$T/out" $w && ok || bad "predict $w at --dt $cdt --on $con differs from --dt 0.5"
done

# --nonlinear past the section's range says why (it said "E(T) cannot be
# evaluated"), at a random pressure; its twin at the paper's pressures runs
hp=$(awk -v s="$(date +%N)" 'BEGIN { srand(s); printf "%.0f", 300 + 3000 * rand() }')
expect 1 "predict bending --nonlinear at $hp psi" "$M" predict bending --params "$P" --nonlinear --pressure "$hp"
has "$T/err" "no equilibrium of the silicone's Ogden section" "the nonlinear limit named"
grep -q "E(T) cannot" "$T/err" && bad "the nonlinear limit said as E(T)" || ok
expect 0 "predict bending --nonlinear at the paper's pressures" "$M" predict bending --params "$P" --nonlinear

# the report into a relative output folder (make demo's build/demo): the
# figures' log was opened after gnuplot's chdir, so every figure failed as
# "gnuplot is needed"
Mabs=$(cd "$(dirname "$M")" && pwd)/$(basename "$M")
ROOTD=$(pwd)
if command -v gnuplot >/dev/null 2>&1; then
    (cd "$T" && "$Mabs" batch "$ROOTD/datasets/cpla-ref" -o relout > rel.out 2> rel.err)
    rc=$?
    [ $rc -eq 0 ] && [ -s "$T/relout/report.html" ] && [ -s "$T/relout/figures/dsc.svg" ] && ok ||
        { bad "a batch report into a relative folder failed ($rc)"; cat "$T/rel.err" >&2; }
else
    echo "SKIPPED: gnuplot is absent (make deps installs it; CI has it)" >&2
fi

# the README's CI example, as written: the bundled batch against the
# shipped reference passes; paths are said without "//"
(cd "$ROOTD" && "$Mabs" batch datasets/cpla-ref/ -o "$T/readme/" > "$T/readme.out" 2> "$T/readme.err")
grep -q '//' "$T/readme.out" "$T/readme.err" && bad "a path printed with //" || ok
grep -q "parameter file $T/readme/params.json" "$T/readme.out" && ok || bad "the parameter file's path said"
(cd "$ROOTD" && "$Mabs" check "$T/readme/params.json" --against datasets/cpla-ref.reference.json > "$T/readme.out" 2>&1)
[ $? -eq 0 ] && grep -q "^PASS" "$T/readme.out" && ok || { bad "the README's CI gate fails on the bundled batch"; tail -5 "$T/readme.out" >&2; }
grep -q 'check out/params.json --against datasets/cpla-ref.reference.json' README.md && ok || bad "the README's CI line names the shipped reference"
# "-" reads standard input wherever a file is read: a raw file (named
# <stdin> in messages, no sidecar beside it), a parameter file, a geometry
"$M" dsc --json datasets/cpla-ref/dsc.csv > "$T/dsc_file.json" 2>/dev/null
cat datasets/cpla-ref/dsc.csv | "$M" dsc --json - > "$T/stdin.json" 2> "$T/err"
python3 -c "import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
a.pop('files', None); b.pop('files', None)
sys.exit(a != b)" "$T/stdin.json" "$T/dsc_file.json" && ok || bad "dsc - reads standard input as the file"
sed 's/initial_height_mm = 1.7/initial_height_mm = -1/' datasets/cpla-ref/tma.csv | "$M" tma - > /dev/null 2> "$T/err"
[ $? -eq 1 ] && grep -q '^matfit: <stdin>:2: initial_height_mm = -1' "$T/err" && ok || bad "a bad file on standard input named <stdin> and its line"
"$M" eval - E 25 < "$P" > "$T/out" 2>&1 && grep -q "^25	" "$T/out" && ok || bad "eval - reads the parameter file from standard input"
printf 'not json' | "$M" params - > /dev/null 2> "$T/err"
[ $? -eq 1 ] && grep -q "<stdin>:1:" "$T/err" && ok || bad "a bad parameter file on standard input named <stdin>"
head -c 2000000 /dev/zero | MATFIT_MAX_BYTES=1000000 "$M" params - > /dev/null 2> "$T/err"
[ $? -eq 1 ] && grep -q "more than the limit of 1000000 bytes" "$T/err" && ok || bad "standard input past the limit refused"
# help takes a command only; -q is every command's; the progress bar is a
# terminal's only: none when piped, one on a terminal, none with -q
expect 2 "help --json" "$M" help dsc --json
has "$T/err" "help takes a command's name only" "help's extra argument refused"
expect 0 "-q on a fit" "$M" tma -q datasets/cpla-ref/tma.csv
expect 0 "predict mc, piped" "$M" predict heating --params "$P" --uncertainty mc --draws 400
grep -q '%' "$T/err" && bad "a progress bar drawn into a pipe" || ok
if command -v script >/dev/null 2>&1; then
    script -qec "$M predict heating --params $P --uncertainty mc --draws 400 > /dev/null" /dev/null > "$T/tty.log" 2>&1
    grep -q "Monte Carlo draws" "$T/tty.log" && ok || bad "no progress bar on a terminal"
    script -qec "$M predict heating -q --params $P --uncertainty mc --draws 400 > /dev/null" /dev/null > "$T/tty.log" 2>&1
    grep -q "Monte Carlo draws" "$T/tty.log" && bad "a progress bar despite -q" || ok
    grep -q "matfit: note:" "$T/tty.log" && ok || bad "the notes still said under -q"
else
    echo "SKIPPED: script(1) is absent: the terminal's progress bar is not checked" >&2
fi

# matfit design (#30): the neck for 60 mA at 12 V, written as a geometry
# that predict takes and that gives the 60 mA; an infeasible target said
# with what stops it; a bad specification is bad usage
R=datasets/cpla-ref.reference.json
# (the searches themselves run once, not again under the sanitizers: the
# unit suite's designs do, test_design.c)
if [ -z "$MATFIT_SANITIZED" ]; then
expect 0 "design the neck for 60 mA" "$M" design --params "$R" --target steady_current_A=0.06 \
    --vary hinge_width_mm=2:10 --write-geometry "$T/neck.json"
has "$T/out" "FEASIBLE" "design: the verdict"
expect 0 "predict on the designed geometry" "$M" predict heating --params "$R" --geometry "$T/neck.json" --json
/usr/bin/python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); sys.exit(0 if abs(d["steady_current_A"] - 0.06) < 6e-4 else 1)' \
    "$T/out" && ok || bad "the designed geometry does not draw 60 mA under predict"
expect 1 "design an infeasible current" "$M" design --params "$R" --target steady_current_A=2 --vary voltage=6:12
has "$T/out" "NOT MET: steady_current_A reaches" "design says by how much"
has "$T/out" "voltage at its upper" "design says what stops it"
fi
expect 2 "design without --vary" "$M" design --params "$R" --target steady_C=60
expect 2 "design of an unknown dimension" "$M" design --params "$R" --target steady_C=60 --vary neck=1:2
has "$T/err" "hinge_width_mm" "design lists the dimensions it varies"
expect 2 "design without --params" "$M" design --target steady_C=60 --vary voltage=6:12

echo "cli: $pass passed, $failn failed"
[ "$failn" -eq 0 ]
