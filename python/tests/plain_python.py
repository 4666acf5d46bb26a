"""The package on an interpreter without numpy (a pyenv or venv python3):
every fit from its files and from plain lists equals the CLI's JSON, the
parameter file evaluates, predictions are lists.  Run by make check-python
with numpy hidden (sys.modules), and with the python3 on PATH when that one
has no numpy; needs no pytest."""
import json
import os
import subprocess
import sys
import tempfile

if "numpy" not in sys.modules:
    sys.modules["numpy"] = None  # import numpy now raises ImportError, as without it

import matfit  # noqa: E402
from matfit import _arr  # noqa: E402
from jsondiff import same  # noqa: E402

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), os.pardir, os.pardir))
CLI = os.environ.get("MATFIT_CLI", os.path.join(ROOT, "build", "matfit"))
REF = os.path.join(ROOT, "datasets", "cpla-ref")
assert _arr.np is None, "numpy was not hidden"


def cli_json(*args):
    p = subprocess.run([CLI] + list(args) + ["--json"], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    return json.loads(p.stdout)


FILES = {"dsc": ["dsc.csv"], "tma": ["tma.csv"], "resistivity": ["resistance.csv"],
         "ogden": ["silicone_uniaxial.csv"]}
for kind, names in sorted(FILES.items()):
    paths = [os.path.join(REF, n) for n in names]
    want = cli_json(kind, *paths)
    same(getattr(matfit, kind)(paths).to_dict(), want)
    ds = matfit.read(paths[0])
    cols = {k: list(v) for k, v in ds.columns.items()}
    assert all(isinstance(v, float) for v in cols["temperature_C" if kind != "ogden"
                                                   else next(iter(cols))])
    # from plain lists: the same numbers (the provenance names '<arrays>')
    a = getattr(matfit, kind)(paths[0]).params
    b = getattr(matfit, kind)(cols, meta=ds.metadata).params
    assert a.keys() == b.keys() and a.keys(), kind
    for q in a.keys():
        assert (a[q].value, a[q].stderr) == (b[q].value, b[q].stderr), (kind, q)
    for bad in ("text", [[1.0, 2.0]] * ds.rows, [1j] * ds.rows):
        try:
            getattr(matfit, kind)(dict(cols, **{next(iter(cols)): bad}), meta=ds.metadata)
        except TypeError:
            continue
        raise AssertionError("%s: a column %r... was accepted" % (kind, str(bad)[:20]))

r = matfit.dsc(os.path.join(REF, "dsc.csv"))
ys, ses = r.eval([30.0, 40.0]), r.eval_uncertainty([30.0, 40.0], sigma=2)
assert isinstance(ys, list) and len(ys) == 2 and isinstance(ses, list)
y1, se1 = r.params.eval("cp", 30.0)
assert y1 == ys[0] and abs(2 * se1 - ses[0]) <= 1e-12 * abs(ses[0])
with tempfile.TemporaryDirectory() as t:
    p = os.path.join(t, "params.json")
    matfit.batch(REF).save(p)
    h = matfit.predict.heating(p)
    want = cli_json("predict", "heating", "--params", p)
    assert h.steady_C == want["steady_C"], (h.steady_C, want["steady_C"])
    bend = matfit.predict.bending(p)
    assert isinstance(bend.pressure_psi, list) and len(bend.joint_deg) == len(bend.rows)
    assert bend.joint_deg[0] == [float(x) for x in bend.rows[0]["joint_deg"]]
print("check-python: without numpy (%s) the package fits as the CLI does: Tg %.2f degC"
      % (sys.executable, r.tg["midpoint_C"]))
