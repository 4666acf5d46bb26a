"""matfit.archive against the CLI: the same lots, charts and gate as
`matfit archive`, `trend` and `check --against-history` print with --json,
the chart's columns as numpy arrays, errors as exceptions."""
import hashlib
import json
import os
import random

import numpy as np
import pytest

import matfit
from conftest import ROOT, cli, cli_json, same

BASE = os.path.join(ROOT, "datasets", "cpla-ref.reference.json")


def mint(folder, n, step_at=None, step=0.0, seed=1):
    """n lots of their own inputs from the reference's parameter file, Tg
    drawn from the process (57 degC, between-lot sd 0.3) with a step."""
    rnd = random.Random(seed)
    src = json.load(open(BASE))
    paths = []
    for k in range(n):
        p = json.loads(json.dumps(src))
        p["batch"] = "L%02d" % k
        for q in p["quantities"].values():
            for f in q.get("provenance", {}).get("files", []):
                f["sha256"] = hashlib.sha256(("%s %d %d" % (f["path"], seed, k)).encode()).hexdigest()
                f["metadata"]["date"] = "2026-%02d-%02d" % (1 + k // 28, 1 + k % 28)
        tg = 57 + rnd.gauss(0, 0.3) + (step if step_at is not None and k >= step_at else 0)
        p["quantities"]["tg_dsc"]["value"] = tg
        p["quantities"]["tg_dsc"]["stderr"] = 0.05
        path = os.path.join(folder, "p%02d.json" % k)
        json.dump(p, open(path, "w"))
        paths.append(path)
    return paths


@pytest.fixture(scope="module")
def archive(tmp_path_factory):
    d = tmp_path_factory.mktemp("archive")
    lots = mint(str(d), 24, step_at=16, step=1.5)
    db = str(d / "a.db")
    with matfit.archive.open(db, create=True) as a:
        for p in lots:
            assert a.add(p)["added"]
        assert not a.add(lots[0])["added"]  # the same inputs: one lot
    return db, str(d)


def test_list_show_equal_cli(archive):
    db, _ = archive
    with matfit.archive.open(db) as a:
        assert a.engine == "sqlite"
        lots = a.list()
        same(lots, cli_json("archive", "list", "--db", db))
        assert [l["lot"] for l in lots] == ["L%02d" % k for k in range(24)]
        same(a.show("L03"), cli_json("archive", "show", "L03", "--db", db))


def test_trend_equals_cli_and_arrays(archive):
    db, _ = archive
    with matfit.archive.open(db) as a:
        t = a.trend("tg_dsc")
    p = cli("trend", "tg_dsc", "--db", db, "--json", ok=False)
    assert p.returncode == 1  # the step is out of control
    same(t.to_dict(), json.loads(p.stdout))
    assert isinstance(t.value, np.ndarray) and t.value.shape == (24,)
    assert np.all(t.lcl < t.ucl)
    assert t.change["kind"] == "step" and t.change["at_lot"] in ("L15", "L16", "L17")
    assert t.out_of_control
    assert str(t).startswith("Trend of tg_dsc")
    assert "<svg" in t.svg() and "tg_dsc: control chart across lots" in t.svg()


def test_check_against_history(archive):
    db, d = archive
    new = mint(d, 1, seed=9)[0]
    with matfit.archive.open(db) as a:
        for k in range(16, 24):
            a.remove("L%02d" % k, "new supplier")
        doc = a.check(new)
        same(doc, cli_json("check", new, "--against-history", db))
        assert doc["pass"]
        p = json.load(open(new))
        p["quantities"]["tg_dsc"]["value"] += 3
        json.dump(p, open(new, "w"))
        bad = a.check(new)
        assert not bad["pass"]
        assert any(r["quantity"] == "tg_dsc" and r["result"] == "OUT OF CONTROL"
                   for r in bad["rows"])
        with pytest.raises(matfit.InputError, match="already removed"):
            a.remove("L16", "again")


def test_export_rows(archive):
    db, _ = archive
    with matfit.archive.open(db) as a:
        x = a.export()
    assert x["columns"][:3] == ["lot", "id", "date"]
    csv = cli("archive", "export", "--csv", "--db", db).stdout.splitlines()
    assert len(csv) == 1 + len(x["rows"])


def test_errors_are_exceptions(tmp_path):
    with pytest.raises(matfit.InputError, match="no archive there"):
        matfit.archive.open(tmp_path / "none.db")
    with matfit.archive.open(tmp_path / "e.db", create=True) as a:
        with pytest.raises(matfit.InputError, match="no lot"):
            a.trend("tg_dsc")
        with pytest.raises(matfit.MatfitError, match="1 to 8"):
            a.trend("tg_dsc", rules="9")


def test_design_equals_cli(tmp_path):
    """matfit.design is `matfit design --json` (docs/ACTUATOR.md, "Design")."""
    d = matfit.design(BASE, targets={"steady_current_A": 0.06},
                      vary={"hinge_width_mm": (2, 10)})
    same(d.to_dict(), cli_json("design", "--params", BASE, "--target", "steady_current_A=0.06",
                               "--vary", "hinge_width_mm=2:10"))
    assert d.feasible and abs(d.design["hinge_width_mm"] - 6.2) < 0.3
    assert str(d).startswith("Design")
    d.save_geometry(tmp_path / "g.json")
    assert json.load(open(tmp_path / "g.json"))["hinge_width_mm"] == d.design["hinge_width_mm"]
    with pytest.raises(matfit.InputError, match="hinge_width_mm"):
        matfit.design(BASE, targets={"steady_C": 60}, vary={"neck": (1, 2)})
