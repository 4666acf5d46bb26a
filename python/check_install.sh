#!/bin/sh
# The staged package installed by pip into a scratch folder, imported from
# there alone (no checkout on the path, no MATFIT_LIBRARY): its bundled
# library fits the reference DSC scan as the CLI does.
set -e
PY=$1 B=$2
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT
"$PY" -m pip install --no-deps --no-build-isolation --no-index --no-cache-dir --quiet \
    --target "$T/site" "$B/python" >"$T/pip.log" 2>&1 || { cat "$T/pip.log" >&2; exit 1; }
# the wheel is tagged for its platform (it carries an x86_64 library)
"$PY" -m pip wheel --no-deps --no-build-isolation --no-index --no-cache-dir --quiet \
    -w "$T/wheel" "$B/python" >"$T/wheel.log" 2>&1 || { cat "$T/wheel.log" >&2; exit 1; }
whl=$(ls "$T/wheel"/*.whl)
case $whl in
    *-none-any.whl) echo "check-python: the wheel $whl is not tagged for its platform" >&2; exit 1 ;;
esac
# make python's installer: a wheel's layout (pip lists the install)
PYTHONUSERBASE="$T/user" "$PY" python/install.py "$B/python" --user > "$T/inst.log"
PYTHONUSERBASE="$T/user" "$PY" -m pip show matfit 2>/dev/null | grep -q '^Location: '"$T/user" ||
    { echo "check-python: pip does not see what install.py installed" >&2; exit 1; }
(cd / && PYTHONUSERBASE="$T/user" "$PY" -c 'import matfit, sys; assert matfit.__file__.startswith(sys.argv[1]), matfit.__file__' "$T/user") ||
    { echo "check-python: install.py's package is not the one imported" >&2; exit 1; }
"$B/matfit" dsc --json datasets/cpla-ref/dsc.csv > "$T/cli.json"
D=$(pwd)
cd "$T"
env -u MATFIT_LIBRARY PYTHONPATH="$T/site" "$PY" - "$D/datasets/cpla-ref/dsc.csv" "$T/cli.json" <<'PYEOF'
import json, os, sys
import matfit
here = os.path.dirname(matfit.__file__)
assert here.startswith(os.environ["PYTHONPATH"]), here
assert os.path.exists(os.path.join(here, "libmatfit.so.0"))
assert os.path.exists(os.path.join(here, "py.typed"))  # typed (PEP 561)
r = matfit.dsc(sys.argv[1])
cli = json.load(open(sys.argv[2]))
assert r.to_dict()["tg"] == cli["tg"], "the installed package differs from the CLI"
print("check-python: the installed package (pip --target) fits as the CLI does:",
      "Tg %.2f degC" % r.tg["midpoint_C"])
PYEOF
