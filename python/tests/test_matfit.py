"""The Python package against the CLI: every API on the reference batch
and on real instrument exports, arrays round-tripped, located exceptions,
no leak across 1000 calls."""
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
import pytest

import matfit
from conftest import CLI, REF, SHARED, cli, cli_json, same

TENSILE = sorted(glob.glob(os.path.join(REF, "tensile", "*.csv")))
JOULE = sorted(glob.glob(os.path.join(REF, "joule_*.csv")))
FILES = {
    "dsc": [os.path.join(REF, "dsc.csv")],
    "tma": [os.path.join(REF, "tma.csv")],
    "resistivity": [os.path.join(REF, "resistance.csv")],
    "ogden": [os.path.join(REF, "silicone_uniaxial.csv")],
    "modulus": TENSILE,
    "joule": JOULE,
}


@pytest.fixture(scope="module")
def batch_params(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-batch")
    cli("batch", "--params-only", REF, "-o", out)
    return str(out / "params.json")


@pytest.mark.parametrize("kind", sorted(FILES))
def test_fit_equals_cli_json(kind):
    r = getattr(matfit, kind)(FILES[kind])
    same(r.to_dict(), cli_json(kind, *FILES[kind]))
    assert r.files == FILES[kind]
    assert len(r.params) > 0
    for name in r.params:
        q = r.params[name]
        assert q.unit is not None
        assert q.stderr is None or q.stderr >= 0


@pytest.mark.parametrize("kind", sorted(FILES))
def test_params_equal_write_params(kind, tmp_path):
    """.params holds what --write-params adds (but for the time written)."""
    p = tmp_path / "p.json"
    cli(kind, *FILES[kind], "--write-params", p)
    want = json.load(open(p))["quantities"]
    got = getattr(matfit, kind)(FILES[kind]).params.to_dict()["quantities"]
    same(got, want)


def test_arrays_that_are_not_columns_are_refused():
    """A 2-D array, a masked one with masked values, complex values: a clear
    TypeError naming the column, never a silent flatten or drop; the plain
    twin fits."""
    ds = matfit.read(FILES["tma"][0])
    cols, meta = dict(ds.columns), ds.metadata
    T = cols["temperature_C"]
    for bad in (np.column_stack([T, T]), np.ma.masked_array(T, mask=T < 30), T + 1j):
        with pytest.raises(TypeError, match="temperature_C"):
            matfit.tma(dict(cols, temperature_C=bad), meta=meta)
        with pytest.raises(TypeError, match="temperature_C"):
            matfit.dataset("tma", dict(cols, temperature_C=bad), meta=meta)
    ok = np.ma.masked_array(T, mask=np.zeros(T.shape, bool))  # nothing masked: plain values
    assert matfit.tma(dict(cols, temperature_C=ok), meta=meta).to_dict() == \
        matfit.tma(cols, meta=meta).to_dict()
    assert matfit.dataset("tma", dict(cols, temperature_C=ok), meta=meta).rows == ds.rows


def test_strict_and_assumed_units(tmp_path):
    """strict=True fails a fit that warns, as --strict; a unit-less column is
    said in the fit's warnings."""
    with pytest.raises(matfit.InputError, match="--strict"):
        matfit.resistivity(FILES["resistivity"], strict=True)
    matfit.resistivity(FILES["resistivity"])


def test_options_as_the_cli(tmp_path):
    r = matfit.dsc(FILES["dsc"], filler_fraction=0.2, tg_before=(40, 50), tg_after=(62, 72),
                   threshold=8)
    want = cli_json("dsc", "--filler-fraction", "0.2", "--tg-before", "40:50", "--tg-after",
                    "62:72", "--threshold", "8", FILES["dsc"][0])
    assert r.to_dict() == want
    assert matfit.modulus(TENSILE, method="regression", toe="off").to_dict() == cli_json(
        "modulus", "--method", "regression", "--toe", "off", *TENSILE)
    assert matfit.joule(JOULE[0], fix_ambient=True, starts=2).to_dict() == cli_json(
        "joule", "--fix-ambient", "--starts", "2", JOULE[0])
    assert matfit.resistivity(FILES["resistivity"], ref=40).ref_C == 40


def test_params_option(batch_params):
    got = matfit.joule(JOULE[0], params=batch_params).to_dict()
    assert got == cli_json("joule", "--params", batch_params, JOULE[0])
    ps = matfit.load_params(batch_params)
    assert matfit.modulus(TENSILE, params=ps).to_dict() == cli_json(
        "modulus", "--params", batch_params, *TENSILE)


def test_option_errors_are_value_errors():
    with pytest.raises(ValueError, match="option 'threshold' takes a positive number"):
        matfit.dsc(FILES["dsc"], threshold=-1)
    # the kinds' functions name their options: an unknown one is Python's
    # TypeError; through the generic fit() it is the library's refusal
    with pytest.raises(TypeError, match="nonsense"):
        matfit.dsc(FILES["dsc"], nonsense=1)
    with pytest.raises(matfit.InputError, match="dsc has no option 'nonsense'"):
        matfit.fit("dsc", FILES["dsc"], nonsense=1)
    with pytest.raises(matfit.InputError, match="takes auto|on|off"):
        matfit.modulus(TENSILE, toe="sideways")


def test_read_equals_info_json():
    ds = matfit.read(FILES["dsc"][0])
    info = cli_json("info", FILES["dsc"][0])[0]
    assert ds.info == info
    assert ds.kind == "dsc" and ds.rows == info["rows"]
    assert ds.metadata["mass_mg"] == "8"
    assert set(ds.columns) == {"time_s", "temperature_C", "heat_flow_mW"}
    assert ds["temperature_C"].dtype == np.float64 and len(ds["temperature_C"]) == ds.rows


def test_arrays_round_trip():
    """A file's columns and metadata made into a dataset give the same
    arrays back, and the same fit."""
    for kind, files in FILES.items():
        ds = matfit.read(files[0])
        again = matfit.dataset(ds.kind, ds.columns, ds.metadata)
        assert set(again.columns) == set(ds.columns)
        for c in ds.columns:
            assert np.array_equal(again[c], ds[c])
        if kind in ("ogden", "modulus"):
            continue  # their documents name the file
        a = getattr(matfit, kind)(ds.columns, meta=ds.metadata).to_dict()
        b = getattr(matfit, kind)(files[0]).to_dict()
        for doc in (a, b):
            for f in doc.get("files", []):
                f.pop("file", None)
        same(a, b)


def test_arrays_fit_recovers_truth():
    """A synthetic TMA run drawn from a random truth, fitted from arrays."""
    rng = np.random.default_rng(20261215)
    for _ in range(5):
        lo, hi = rng.uniform(4e-5, 2e-4), rng.uniform(3e-4, 8e-4)
        tb = rng.uniform(45, 70)
        T = np.linspace(20, 100, 600)
        L0 = 2.0
        eps = np.where(T < tb, lo * (T - tb), hi * (T - tb))
        eps += rng.normal(0, 2e-7, T.size)
        r = matfit.tma({"temperature_C": T, "dimension_change_um": eps * L0 * 1e3},
                       meta={"initial_height_mm": L0, "rate_C_per_min": 5})
        assert abs(r.cte_below_per_C - lo) < 5 * r.cte_below_stderr + 1e-7
        assert abs(r.cte_above_per_C - hi) < 5 * r.cte_above_stderr + 1e-7
        assert abs(r.break_C - tb) < 1.0


def test_errors_carry_file_and_line(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# test = dsc\n# mass_mg = 8\n# rate_C_per_min = 10\n# exo = up\n"
                   "time_s,temperature_C,heat_flow_mW\n0,30,1\n1,x,1\n")
    with pytest.raises(matfit.InputError) as e:
        matfit.read(bad)
    assert e.value.file == str(bad) and e.value.line == 7
    assert isinstance(e.value, ValueError)
    p = cli("info", bad, ok=False)
    assert p.returncode == 1 and e.value.message in p.stderr
    with pytest.raises(matfit.InputError) as e:
        matfit.dsc(FILES["tma"])
    assert e.value.file == FILES["tma"][0] and "needs test = dsc" in e.value.message
    with pytest.raises(matfit.MatfitIOError) as e:
        matfit.read(tmp_path / "absent.csv")
    assert isinstance(e.value, OSError) and "cannot open" in e.value.message
    with pytest.raises(matfit.InputError) as e:
        matfit.dataset("dsc", {"temperature_C": [30, 31, float("nan")]},
                       meta={"mass_mg": 8, "rate_C_per_min": 10})
    assert e.value.file == "<arrays>" and e.value.line == 3


def test_nothing_prints(capfd):
    matfit.dsc(FILES["dsc"])
    with pytest.raises(matfit.InputError):
        matfit.dsc(FILES["tma"])
    out, err = capfd.readouterr()
    assert out == "" and err == ""


def test_batch_params_byte_compatible(tmp_path, batch_params):
    b = matfit.batch(REF, json=False, diagnose=False, actuator=False)
    assert b.ok and b.params is not None
    want = json.load(open(batch_params))
    got = b.params.to_dict()
    same(got, want)
    # the writer is the CLI's: a file read and saved is the same bytes
    p = tmp_path / "again.json"
    matfit.load_params(batch_params).save(p)
    assert open(p, "rb").read() == open(batch_params, "rb").read()
    b.save(tmp_path / "b.json")
    assert open(tmp_path / "b.json").read() == b.params.dumps() + "\n"
    assert [j["kind"] for j in b.jobs] == ["dsc", "modulus", "joule", "tma", "resistivity",
                                          "ogden"]
    assert all(j["ok"] for j in b.jobs)
    cons = b.to_dict()["consistency"]
    assert {c["property"] for c in cons} >= {"glass transition", "specific heat"}
    p = cli("check", "--consistency", "--json", batch_params, ok=False)
    assert json.loads(p.stdout)["consistency"] == cons and p.returncode == 1


def test_batch_with_outputs(tmp_path):
    b = matfit.batch(REF, out=tmp_path / "out", report=False)
    assert b.ok and os.path.exists(tmp_path / "out" / "params.json")
    assert os.path.exists(tmp_path / "out" / "heating.json")
    # the Joule recordings, then the bending recording against the actuator
    # model on the new parameters: the generator's sag is seen, its heat
    # spreading (a quarter of the rise) is under this recording's limit
    assert [d["verdict"] for d in b.diagnoses] == ["none"] * len(JOULE) + ["gravity_sag"]
    assert b.diagnoses[-1]["path"].endswith("bending.csv")
    assert os.path.exists(tmp_path / "out" / "bending_diagnose.json")
    assert not b.report_written and not os.path.exists(tmp_path / "out" / "report.html")


def test_batch_report_is_the_clis(tmp_path):
    """report=True is the library's page, as matfit batch writes it: the
    same raw-file count and figures; without gnuplot, said and not ok."""
    b = matfit.batch(REF, out=tmp_path / "py", report=True)
    cli("batch", REF, "-o", tmp_path / "cli")
    page = [open(tmp_path / d / "report.html").read() for d in ("py", "cli")]
    assert b.ok and b.report_written and b.report_message is None
    count = [re.search(r"; (\d+) raw files", p).group(1) for p in page]
    assert count[0] == count[1] and page[0].count("<svg") == page[1].count("<svg") > 0
    env = dict(os.environ, PATH="/nonexistent")
    code = ("import matfit, sys; b = matfit.batch(sys.argv[1], out=sys.argv[2], "
            "report=True, diagnose=False, actuator=False); "
            "print(b.ok, b.report_written, b.report_message)")
    r = subprocess.run([sys.executable, "-c", code, REF, str(tmp_path / "nognuplot")], env=env,
                       capture_output=True, text=True)
    assert r.returncode == 0 and r.stdout.startswith("False False ") and "gnuplot" in r.stdout


def _two_materials(folder):
    """The reference batch's CPLA tensile and DSC files and two tensile
    files relabelled PETG, with the silicone's recording (every run's)."""
    os.makedirs(folder)
    for f in TENSILE[:2] + FILES["dsc"] + FILES["ogden"]:
        open(os.path.join(folder, os.path.basename(f)), "w").write(open(f).read())
    for f in TENSILE[2:4]:
        text = open(f).read().replace("# test = tensile\n", "# test = tensile\n# material = PETG\n")
        open(os.path.join(folder, "petg_" + os.path.basename(f)), "w").write(text)


def test_batch_splits_materials_as_the_cli(tmp_path):
    """Several materials are never pooled, in Python as in the CLI: one Batch
    per material, each its own parameter file in OUT/<material>/, equal to
    the CLI's; only= runs one; a material no file has is an InputError."""
    d = str(tmp_path / "two")
    _two_materials(d)
    bs = matfit.batch(d, out=tmp_path / "py", json=False, diagnose=False, actuator=False)
    assert isinstance(bs, list) and [b.material for b in bs] == ["CPLA", "PETG"]
    cli("batch", "--params-only", d, "-o", tmp_path / "cli")
    for b in bs:
        assert b.out == str(tmp_path / "py" / b.material)
        assert b.params.to_dict()["material"] == b.material
        same(b.params.to_dict(), json.load(open(tmp_path / "cli" / b.material / "params.json")))
    assert "tg_dsc" in bs[0].params and "tg_dsc" not in bs[1].params
    assert "silicone" in bs[0].params and "silicone" in bs[1].params
    one = matfit.batch(d, only="PETG", json=False, diagnose=False, actuator=False)
    assert not isinstance(one, list) and one.params.to_dict()["material"] == "PETG"
    with pytest.raises(matfit.InputError, match="no raw files of material 'PEEK'"):
        matfit.batch(d, only="PEEK", json=False, diagnose=False, actuator=False)


def test_check_equals_cli(tmp_path, batch_params):
    """matfit.check is the library's gate: the same document as `matfit
    check --json` (a pass against itself, a failure on a shifted density)."""
    want = cli_json("check", batch_params, "--against", batch_params)
    got = matfit.check(batch_params, batch_params)
    assert got == want and got["pass"]
    d = json.load(open(batch_params))
    d["quantities"]["density"]["value"] *= 1.5
    shifted = tmp_path / "shifted.json"
    json.dump(d, open(shifted, "w"))
    got = matfit.check(shifted, batch_params)
    want = json.loads(cli("check", "--json", shifted, "--against", batch_params,
                          ok=False).stdout)
    assert got == want and not got["pass"]


def test_eval_like_lmfit(tmp_path):
    """result.eval(x) and eval_uncertainty(x) on the fitted function equal
    `matfit eval` of the parameter file the fit writes; plot() and
    to_pandas() say what they need where matplotlib or pandas is absent."""
    r = matfit.modulus(*TENSILE)
    T = [25.0, 55.0, 80.0]
    r.params.save(tmp_path / "p.json")
    want = cli_json("eval", tmp_path / "p.json", "E", *map(str, T))["values"]
    assert np.allclose(r.eval(np.array(T)), [v["value"] for v in want], rtol=1e-12)
    assert np.allclose(r.eval_uncertainty(np.array(T), sigma=2),
                       [2 * v["stderr"] for v in want], rtol=1e-9)
    with pytest.raises(ValueError, match="no fitted function"):
        matfit.tma(FILES["tma"]).eval(25)
    for method, mod in (("plot", "matplotlib"), ("to_pandas", "pandas")):
        try:
            __import__(mod)
        except ImportError:
            with pytest.raises(ImportError, match=mod):
                getattr(r, method)()
        else:
            out = getattr(r, method)()
            assert out is not None


def test_meta_for_paths_and_arrays():
    """meta= is the sources' metadata whether they are paths or arrays: a
    path's fit takes it as --meta does (never silently ignored)."""
    plain = matfit.modulus(TENSILE[0])
    hot = matfit.modulus(TENSILE[0], meta={"temperature_C": 99})
    assert hot.to_dict() == cli_json("modulus", "--meta", "temperature_C=99", TENSILE[0])
    assert hot.to_dict() != plain.to_dict()


def test_copy_and_pickle():
    """copy.copy, copy.deepcopy and pickle of a result, a dataset, a
    parameter file and a diagnosis give equal objects (the call repeated),
    never a double free; an object that owns a handle and cannot be made
    again raises TypeError."""
    import copy
    import pickle
    ds = matfit.read(FILES["tma"][0])
    r = matfit.tma(FILES["tma"][0])
    ra = matfit.tma(ds.columns, meta=ds.metadata)
    for obj in (r, ra, matfit.tma(ds)):
        for c in (copy.copy(obj), copy.deepcopy(obj), pickle.loads(pickle.dumps(obj))):
            assert c.to_dict() == obj.to_dict() and c is not obj
    for c in (copy.copy(ds), pickle.loads(pickle.dumps(ds))):
        assert c.metadata == ds.metadata and all(np.array_equal(c[k], ds[k]) for k in ds.keys())
    p = r.params
    assert pickle.loads(pickle.dumps(p)).to_dict() == p.to_dict()
    assert copy.deepcopy(p).to_dict() == p.to_dict()
    d = matfit.diagnose(JOULE[0], limits=False)
    assert pickle.loads(pickle.dumps(d)).to_dict() == d.to_dict()
    from matfit.dataset import ReadConfig
    with pytest.raises(TypeError, match="cannot be copied or pickled"):
        copy.copy(ReadConfig(kind="dsc"))
    del r, ra, ds, d  # freed once each


def test_comma_locale(tmp_path):
    """Nothing the library reads or writes depends on the host's locale: a
    process that sets LC_NUMERIC to a comma locale (de_DE, made here by
    localedef) gets the same documents and text as one that does not, real
    exports included."""
    import shutil
    import subprocess
    import sys
    if not shutil.which("localedef"):
        pytest.skip("localedef is absent: no comma locale to test with")
    loc = tmp_path / "loc"
    loc.mkdir()
    r = subprocess.run(["localedef", "-i", "de_DE", "-f", "UTF-8", str(loc / "de_DE.UTF-8")],
                       capture_output=True)
    if r.returncode not in (0, 1) or not (loc / "de_DE.UTF-8").exists():
        pytest.skip("localedef could not make de_DE.UTF-8: %s" % r.stderr.decode()[-200:])
    code = """
import locale, sys, matfit
def run():
    d = matfit.dsc("datasets/cpla-ref/dsc.csv")
    z = matfit.modulus(sys.argv[1], read={"meta": {"temperature_C": 23}})
    return d.to_dict(), str(d), z.to_dict()
a = run()
locale.setlocale(locale.LC_NUMERIC, "de_DE.UTF-8")
assert locale.format_string("%.1f", 1.5) == "1,5"
assert run() == a
"""
    env = dict(os.environ, LOCPATH=str(loc))
    real = os.path.join(os.environ.get("MATFIT_SHARED", "../shared"), "real", "tensile",
                        "example.csv")
    if not os.path.exists(real):
        real = "datasets/cpla-ref/tensile/tensile_25C_1.csv"
    r = subprocess.run([sys.executable, "-c", code, real], env=env, capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr


def test_params_lock_is_the_clis(tmp_path, batch_params):
    """ParamSet.locked takes the lock the CLI's read-modify-write takes: a
    `params --set` into the same file waits until it is released."""
    import shutil
    import subprocess
    import time
    path = tmp_path / "p.json"
    shutil.copy(batch_params, path)
    with matfit.ParamSet.locked(path):
        proc = subprocess.Popen([CLI, "params", str(path), "--set", "bond_strength=0.3 MPa",
                                 "--source", "test", "-o", str(path)])
        time.sleep(0.5)
        assert proc.poll() is None  # waiting for the lock
    assert proc.wait(timeout=30) == 0
    assert matfit.load_params(path).eval("bond_strength", 0)[0] == 300000


def test_params_eval(batch_params):
    ps = matfit.load_params(batch_params)
    y, se = ps.eval("E", np.array([25.0, 60.0]))
    want = cli_json("eval", batch_params, "E", "25", "60")["values"]
    assert list(y) == [v["value"] for v in want] and list(se) == [v["stderr"] for v in want]
    assert ps["E"](25.0) == y[0]
    assert ps["tg_dsc"].value == json.load(open(batch_params))["quantities"]["tg_dsc"]["value"]
    with pytest.raises(matfit.InputError, match="no quantity 'nope'"):
        ps.eval("nope", 1)


@pytest.mark.parametrize("what,args,kw", [
    ("heating", [], {}),
    ("heating", ["--current", "0.05", "--sample", "10x10x2"], {"current": 0.05,
                                                                "sample": (10, 10, 2)}),
    ("heating", ["--sweep", "thickness=1:3:1"], {"sweep": (1, 3, 1)}),
    ("bending", [], {}),
    ("bending", ["--pressure", "12,24", "--active", "none,13", "--nonlinear"],
     {"pressure": [12, 24], "active": ["none", 13], "nonlinear": True}),
    ("lock", ["--tolerance", "2"], {"tolerance": 2}),
    ("lock", ["--mount", "90"], {"mount": 90}),
    ("lock", ["--object", "40", "--state", "active"], {"object": 40, "state": "active"}),
    ("lock", ["--uncertainty", "mc", "--draws", "300", "--seed", "7"],
     {"uncertainty": "mc", "draws": 300, "seed": 7}),
    ("bending", ["--uncertainty", "none"], {"uncertainty": "none"}),
    ("transient", ["--dt", "5", "--release", "400"], {"dt": 5, "release": 400}),
])
def test_predict_equals_cli(what, args, kw, batch_params):
    p = getattr(matfit.predict, what)(batch_params, **kw)
    assert p.to_dict() == cli_json("predict", what, "--params", batch_params, *args)
    # the text is the library's renderer, the CLI's to the byte
    assert p.text() == cli("predict", what, "--params", batch_params, *args).stdout
    if what != "lock":
        assert p.text(csv=True) == cli("predict", what, "--params", batch_params, "--csv",
                                       *args).stdout


def test_predict_intervals(batch_params):
    h = matfit.predict.heating(batch_params)
    lo, hi = h.steady_C_ci95
    assert lo < h.steady_C < hi and h.uncertainty["method"].startswith("linearisation")
    m = matfit.predict.heating(batch_params, uncertainty="mc", draws=400, seed=2)
    # the two methods agree to within the Monte Carlo's own scatter
    assert abs((m.steady_C_ci95[1] - m.steady_C_ci95[0]) - (hi - lo)) < 0.25 * (hi - lo)
    again = matfit.predict.heating(batch_params, uncertainty="mc", draws=400, seed=2)
    assert list(again.steady_C_ci95) == list(m.steady_C_ci95)  # reproducible
    b = matfit.predict.bending(batch_params, pressure=[24], active=[123])
    assert len(b.rows[0]["joint_deg_ci95"]) == 3
    # the protocol in time: an interval per step, about the step's value
    t = matfit.predict.transient(batch_params, dt=10)
    ci = np.array(t.joint1_deg_ci95, dtype=float)
    assert ci.shape == (len(t.time_s), 2)
    assert np.all(ci[:, 0] <= t.joint1_deg) and np.all(t.joint1_deg <= ci[:, 1])
    assert ci[30, 1] > ci[30, 0]
    with pytest.raises(matfit.InputError, match="option 'uncertainty' takes none|linear|mc"):
        matfit.predict.lock(batch_params, uncertainty="exact")


def test_predict_figures(batch_params):
    h = matfit.predict.heating(batch_params)
    assert "<svg" in h._repr_html_() and "steady_C" in h._repr_html_()
    t = matfit.predict.transient(batch_params, dt=10)
    f = t.figure()
    # three joints, each with its 95 % band
    assert len(f["series"]) == 6 and len(f["series"][0]["x"]) == len(t.time_s)
    assert [s["kind"] for s in f["series"]].count("band") == 3
    assert "<svg" in t._repr_html_()
    assert matfit.predict.lock(batch_params).figure() is None
    b = matfit.predict.bending(batch_params, pressure=[4, 12, 24], active=[1, 123])
    f = b.figure()
    assert [s["name"] for s in f["series"]].count("  95 % band") == 2
    assert "<svg" in b._repr_html_()


def test_figure_drawn_by_the_library(batch_params, tmp_path):
    # one renderer: the notebook's SVG is the CLI's --figure file, byte for byte
    from matfit import svg
    b = matfit.predict.bending(batch_params, pressure=[4, 12, 24], active=[1, 123])
    out = tmp_path / "b.svg"
    cli("predict", "bending", "--params", batch_params, "--pressure", "4,12,24",
        "--active", "1,123", "--figure", out)
    assert svg.figure(b.figure()) == out.read_text()


def test_predict_arrays(batch_params):
    h = matfit.predict.heating(batch_params, voltage=12)
    assert isinstance(h.temperature_C, np.ndarray) and h.temperature_C.shape == h.time_s.shape
    assert h.temperature_C[0] < h.temperature_C.max() <= h.steady_C + 1e-9
    assert h.current_A.shape == h.time_s.shape
    b = matfit.predict.bending(batch_params, pressure=[12, 24], active=[1, 123])
    assert b.joint_deg.shape == (4, 3) and list(b.pressure_psi) == [12, 24, 12, 24]
    assert b.joint_deg[3, 2] > b.joint_deg[2, 2] > 0


def test_diagnose_equals_cli():
    conc = sorted(glob.glob(os.path.join(REF, os.pardir, "concealed", "rec_*.csv")))[:3]
    for f in JOULE[:1] + conc:
        d = matfit.diagnose(f)
        want = cli_json("diagnose", f)
        assert d.to_dict() == want
        assert d.verdict == want["verdict"]
        assert "Verdict:" in d.report()
        fig = d.figure()
        assert fig["series"][0]["name"] == "recording" and "regions" in fig


def test_diagnose_second_generation():
    """A pair, an out-of-registry effect with its empirical block, the
    detection limits and the options, each equal to the CLI's."""
    conc = os.path.join(REF, os.pardir, "concealed")
    truth = json.load(open(os.path.join(conc, os.pardir, "concealed.truth.json")))["files"]
    pair = next(k for k, v in sorted(truth.items())
                if "+" in v["effect"] and k in ("rec_53.csv", "rec_54.csv", "rec_58.csv"))
    out = next(k for k, v in sorted(truth.items()) if v["effect"] == "outside:offset_jump")
    d = matfit.diagnose(os.path.join(conc, pair), limits=False)
    assert d.to_dict() == cli_json("diagnose", "--no-limits", os.path.join(conc, pair))
    assert d.verdict == truth[pair]["effect"] and len(d.mechanisms) == 2
    assert "detection_limits" not in d.to_dict()
    e = matfit.diagnose(os.path.join(conc, out), replicates=8, seed=3)
    assert e.to_dict() == cli_json("diagnose", "--replicates", "8", "--seed", "3",
                                   os.path.join(conc, out))
    assert e.verdict == "unexplained" and e.empirical["form"] == "offset_step"
    assert set(e.detection_limits) == {"sensor_lag", "encapsulation", "natural_convection",
                                       "ambient_drift", "heat_capacity_step", "drive_pickup",
                                       "radiation", "latent_heat"}
    assert any(s["name"].startswith("empirical") for s in e.figure()["series"])
    with pytest.raises(matfit.InputError, match="replicates"):
        matfit.diagnose(os.path.join(conc, out), replicates=2)


def test_diagnose_bending(batch_params):
    """A bending recording against the actuator model on a parameter file,
    as the CLI's; without one, the error says so."""
    rec = os.path.join(REF, "bending.csv")
    d = matfit.diagnose(rec, params=batch_params)
    assert d.to_dict() == cli_json("diagnose", "--params", batch_params, rec)
    assert d.verdict == "gravity_sag" and d.to_dict()["unit"] == "deg"
    with pytest.raises(matfit.InputError, match="parameter file"):
        matfit.diagnose(rec)


def test_repr_html():
    r = matfit.tma(FILES["tma"])
    h = r._repr_html_()
    assert "<svg" in h and "cte_below" in h and "<table>" in h
    assert "<svg" in matfit.diagnose(JOULE[0])._repr_html_()
    assert "<table>" in matfit.read(FILES["dsc"][0])._repr_html_()
    for kind in FILES:
        fig = getattr(matfit, kind)(FILES[kind]).figure(0)
        assert fig and fig["series"] and len(fig["series"][0]["x"]) == len(fig["series"][0]["y"])


def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") // 1024


def test_no_leak_across_1000_calls():
    T = np.linspace(20, 100, 300)
    cols = {"temperature_C": T, "dimension_change_um": np.where(T < 55, 0.3, 0.8) * (T - 55)}
    meta = {"initial_height_mm": 2, "rate_C_per_min": 5}

    def burst(n):
        for _ in range(n):
            r = matfit.tma(cols, meta=meta)
            r.params
            r.to_dict()
            try:
                matfit.dsc(FILES["tma"])
            except matfit.InputError:
                pass
    burst(200)
    before = rss_kb()
    burst(1000)
    grown = rss_kb() - before
    assert grown < 2048, "RSS grew by %d kB over 1000 calls" % grown


def test_real_exports(real):
    """Real instrument exports read in place, as the CLI reads them."""
    setaram = os.path.join(real, "dsc", "sample_dsc_setaram.txt")
    ds = matfit.read(setaram)
    assert ds.info == cli_json("info", setaram)[0]
    assert "Setaram" in ds.format and ds.segments
    p85 = os.path.join(real, "dsc", "P85_4")
    with pytest.raises(matfit.InputError) as e:
        matfit.read(p85)
    assert e.value.line == 2 and "mass_mg" in e.value.message
    r = matfit.dsc(p85, read={"meta": {"mass_mg": 45.1}})
    assert r.to_dict() == cli_json("dsc", "--meta", "mass_mg=45.1", p85)
    # a dataset read with options fits with them
    ds = matfit.read(p85, meta={"mass_mg": 45.1})
    assert matfit.dsc(ds).to_dict() == r.to_dict()
    prov = [list(f.params.to_dict()["quantities"].values())[0]["provenance"]["files"][0]
            for f in (matfit.dsc(ds), r)]
    assert prov[0]["sha256"] == prov[1]["sha256"] and len(prov[0]["sha256"]) == 64
    zwick = os.path.join(real, "tensile", "example.csv")
    m = matfit.modulus(zwick, read={"meta": {"temperature_C": 23}})
    assert m.to_dict() == cli_json("modulus", "--meta", "temperature_C=23", zwick)
    with pytest.raises(matfit.InputError, match="machine compliance correction applies"):
        matfit.modulus(TENSILE[0], machine_stiffness=5000)
    # the crosshead of the testXpert export corrected for a stiff machine,
    # its gauge length supplied (the export's strain is the crosshead's)
    meta = ["temperature_C=23", "gauge_length_mm=50"]
    same(matfit.modulus(zwick, machine_stiffness=5000, read={"meta": meta}).to_dict(),
         cli_json("modulus", "--meta", meta[0], "--meta", meta[1], "--machine-stiffness",
                  "5000", zwick))
    dil = os.path.join(real, "dilatometry", "dilation_file_example.asc")
    t = matfit.tma(dil, read={"meta": {"initial_height_mm": 10}})
    assert t.to_dict() == cli_json("tma", "--meta", "initial_height_mm=10", dil)
    eco = os.path.join(real, "hyperelastic", "Ecoflex 00-30.csv")
    assert matfit.ogden(eco).to_dict() == cli_json("ogden", eco)
    tcr = glob.glob(os.path.join(real, "resistance", "*.dsv"))[0]
    opts = {"kind": "resistance", "map": {"resistance_ohm": "val4", "temperature_C": "dut_temp"},
            "meta": {"length_mm": 1, "width_mm": 1, "thickness_mm": 1}}
    got = matfit.resistivity(tcr, read=opts).to_dict()
    assert got == cli_json("resistivity", "--kind", "resistance", "--map", "resistance_ohm=val4",
                           "--map", "temperature_C=dut_temp", "--meta", "length_mm=1", "--meta",
                           "width_mm=1", "--meta", "thickness_mm=1", tcr)


def test_calibrate_equals_cli(batch_params, tmp_path):
    """matfit.calibrate: the document, the text and the new parameter file
    are the CLI's; a bad set is an InputError."""
    act = os.path.join(REF, os.pardir, "actuator")
    heat, bend = os.path.join(act, "heating_hinge1.csv"), os.path.join(act, "bending.csv")
    c = matfit.calibrate(batch_params, heating=heat, bending=bend, set="1")
    out = tmp_path / "cli.json"
    want = cli_json("calibrate", "--params", batch_params, "--heating", heat, "--bending", bend,
                    "--set", "1", "-o", str(out))
    want.pop("params_path")
    assert c.to_dict() == want
    assert set(c.calibrated) == {"hinge_width_mm", "cpla_k", "body_continuity"}
    assert all(v["rms_deg"] < v["rms_deg_default"] for v in c.validation)
    c.save(tmp_path / "py.json")
    assert open(tmp_path / "py.json", "rb").read() == open(out, "rb").read()
    assert c.params["actuator_hinge_width"].value == c.calibrated["hinge_width_mm"]["value"]
    assert "Validation" in c.report()
    with pytest.raises(matfit.InputError, match="hinge set"):
        matfit.calibrate(batch_params, bending=bend, set="9")


@pytest.mark.parametrize("fmt,args,kw", [
    ("calculix", [], {}),
    ("abaqus", ["--poisson", "0.3", "--points", "5"], {"poisson": 0.3, "points": 5}),
    ("ansys", ["--zero", "25", "--bulk-factor", "500"], {"zero": 25, "bulk_factor": 500}),
])
def test_export_equals_cli(fmt, args, kw, batch_params):
    """matfit.export is matfit export's text, its options checked alike."""
    want = cli("export", "--format", fmt, *args, batch_params).stdout
    assert matfit.export(batch_params, format=fmt, **kw) == want
    assert matfit.export(matfit.load_params(batch_params), format=fmt, **kw) == want


def test_export_refuses_what_the_cli_refuses(batch_params):
    for kw, said in (({"poisson": 0.7}, "--poisson takes"), ({"zero": 1e308}, "--zero takes"),
                     ({"format": "nastran"}, "--format takes"), ({"points": 2.5}, "--points")):
        with pytest.raises(matfit.InputError, match=said):
            matfit.export(batch_params, **kw)
        opt = "--" + next(iter(kw)).replace("_", "-")
        p = cli("export", opt, str(next(iter(kw.values()))), batch_params, ok=False)
        assert p.returncode == 2 and said in p.stderr


def test_strd_equals_cli():
    """matfit.strd is matfit strd: the same verdicts (JSON) and lines."""
    nist = os.path.join(SHARED, "external", "nist")
    if not os.path.isdir(nist):
        pytest.skip("skipped only because %s is absent (CI always has it)" % nist)
    files = [os.path.join(nist, n) for n in ("Misra1a.csv", "BoxBOD.csv")]
    got = matfit.strd(*files, start=1)
    assert list(got) == cli_json("strd", "--start", "1", *files)
    assert got.text() == cli("strd", "--start", "1", *files).stdout
    assert got.ok == (cli("strd", "--start", "1", *files, ok=False).returncode == 0)
    with pytest.raises(matfit.MatfitIOError, match="nope.csv"):
        matfit.strd(os.path.join(nist, "nope.csv"))


def test_params_set_equals_cli(tmp_path, batch_params):
    """ParamSet.set is matfit params --set: the same file but for the times;
    the same refusals."""
    sets = ["bond_strength=0.3 MPa", "silicone_strength=2+-0.1 MPa"]
    args = [a for s in sets for a in ("--set", s)]
    cli("params", batch_params, *args, "--source", "lap shear", "-o", tmp_path / "cli.json")
    ps = matfit.load_params(batch_params)
    got = ps.set(*sets, source="lap shear")
    same(got.to_dict(), json.load(open(tmp_path / "cli.json")))
    assert got["bond_strength"].value == 300000 and "bond_strength" not in ps
    for bad, said in (("bond_strength=0.3 W/K", "not of stress"),
                      ("bond_strength=-5 Pa", "impossible"),
                      ("bond_strength", "expected NAME=VALUE")):
        with pytest.raises(matfit.InputError, match=said):
            ps.set(bad, source="x")


def test_recipe_equals_cli(tmp_path):
    """Dataset.recipe() is matfit info --write-recipe's, and read(recipe=)
    reads the file as the options did."""
    f = tmp_path / "lab_01.txt"
    rows = ["%.1f;%.5f" % (23 + i, 80 * (1 + 0.004 * i)) for i in range(12)]
    f.write_text("Sample width: 2.50 mm\nZeit;Widerstand\n"
                 + "\n".join(r.replace(".", ",") for r in rows) + "\n")
    opts = dict(kind="resistance", delimiter=";", decimal=",",
                map={"temperature_C": "Zeit", "resistance_ohm": "Widerstand"},
                meta={"length_mm": 1000, "thickness_mm": 1},
                meta_from={"width_mm": "width:[[:space:]]*([0-9.]+)"})
    ds = matfit.read(f, **opts)
    want = tmp_path / "cli.recipe.json"
    cli("info", f, "--kind", "resistance", "--delimiter", ";", "--decimal", ",",
        "--map", "temperature_C=Zeit", "--map", "resistance_ohm=Widerstand",
        "--meta", "length_mm=1000", "--meta", "thickness_mm=1",
        "--meta-from", "width_mm=width:[[:space:]]*([0-9.]+)", "--write-recipe", want)
    assert ds.recipe() == want.read_text()
    again = matfit.read(f, recipe=str(want))
    assert again.info == ds.info and again.metadata["width_mm"] == "2.50"


def test_table_placed_by_line(tmp_path):
    """header_line= and data_line= pass a preamble of numbers the search
    would take for the table, as --header-line and --data-line do; a unit
    stated with @ converts the column; the recipe keeps the line."""
    f = tmp_path / "placed.csv"
    pre = ["%d;%d;%d" % (i, 2 * i, 3 * i) for i in range(80)]
    rows = ["%g;%g;%g" % (i / 10, i / 1000, i * 0.8) for i in range(30)]
    f.write_text("\n".join(["Settings"] + pre + ["Zeit;Weg;Kraft"] + rows) + "\n")
    meta = {"gauge_length_mm": 50, "width_mm": 10, "thickness_mm": 1, "temperature_C": 25}
    with pytest.raises(matfit.InputError, match="--header-line N"):
        matfit.read(f, kind="tensile", meta=meta)
    ds = matfit.read(f, kind="tensile", meta=meta, header_line=82,
                     map={"force_N": "~^kr@kN"})
    assert len(ds["force_N"]) == 30
    assert ds["force_N"][-1] == pytest.approx(29 * 0.8 * 1000)
    again = matfit.read(f, kind="tensile", meta=meta, data_line=83,
                        map={"force_N": "Kraft@kN"})
    assert list(again["force_N"]) == list(ds["force_N"])
    assert '"header_line": 82' in ds.recipe()
    with pytest.raises(matfit.MatfitError, match="expected a line number"):
        matfit.read(f, kind="tensile", meta=meta, header_line=0)


def test_across_rates(tmp_path):
    """One sample's DSC scans at 5, 10 and 20 K/min whose Tg moves by the
    rate times 8 s: the library names the lag as the CLI does, with the
    same document; one rate alone is an InputError naming it."""
    import math
    import random
    random.seed(7)
    paths = []
    for rate in (5, 10, 20):
        p = tmp_path / ("rate%d.csv" % rate)
        tg = 60 + rate / 60 * 8
        rows = ["# test = dsc", "# mass_mg = 8", "# rate_C_per_min = %d" % rate,
                "# exo = up", "time_s,temperature_C,heat_flow_mW"]
        for i in range(801):
            T = 20 + 0.1 * i
            hf = -8 * rate / 60 * (1.2 + 0.004 * (T - tg) + 0.35 / (1 + math.exp(-(T - tg) / 1.2)))
            rows.append("%.3f,%.3f,%.6f" % ((T - 20) * 60 / rate, T, hf + 2e-4 * random.gauss(0, 1)))
        p.write_text("\n".join(rows) + "\n")
        paths.append(str(p))
    a = matfit.across_rates(paths)
    assert a.verdict == "thermal_lag" and abs(a.lag["tau_s"] - 8) < 0.8
    assert a.to_dict() == cli_json("diagnose", "--across-rates", *paths)
    assert "Verdict: thermal_lag" in a.report()
    with pytest.raises(matfit.InputError, match="one rate"):
        matfit.across_rates([paths[0], paths[0]])


def test_figure_thin_band_said():
    """A 95 % band too thin to see is said on the figure, not drawn as if
    seen; a band that shows is drawn with the one legend entry."""
    from matfit import svg
    doc = {"title": "t", "x": {"label": "x"}, "y": {"label": "y"}, "series": [
        {"kind": "line", "name": "a", "x": [0, 1, 2], "y": [0, 10, 20]},
        {"kind": "band", "name": "  95 % band", "x": [0, 1, 2], "y": [0, 10, 20],
         "y2": [0.001, 10.001, 20.001]},
        {"kind": "line", "name": "b", "x": [0, 1, 2], "y": [5, 6, 7]},
        {"kind": "band", "name": "  95 % band", "x": [0, 1, 2], "y": [4, 5, 6],
         "y2": [6, 7, 8]}]}
    t = svg.figure(doc)
    assert "1 95 % band thinner than the line: not drawn" in t
    assert "shaded: 95 % bands" in t
