"""The lot archive, as `matfit archive`, `trend` and `check
--against-history` (docs/ARCHIVE.md): every batch on record in a SQLite
file or on a PostgreSQL server, each quantity's control chart across lots,
and a new lot judged against the history.  The library decides; the
documents are the CLI's --json.

    import matfit
    with matfit.archive.open("lots.db", create=True) as a:
        a.add("out/")                    # a batch folder or a parameter file
        t = a.trend("E", at=25)
        t.value, t.lcl, t.ucl, t.z       # numpy arrays (lists without numpy)
        t.out_of_control, t.change       # the rules that fired, a step/trend
        a.check("new/params.json")["pass"]
"""
import ctypes
import os
from typing import Any, Dict, List, Optional, Union

from . import _lib
from . import _arr
from ._doc import TextDocument
from .svg import figure as _figure_svg
from ._lib import lib
from .params import ParamSet, as_params

_CREATE = 1  # MF_ARCHIVE_CREATE

for _n, _r, _a in [
    ("mf_archive_open", _lib.I, [_lib.S, _lib.I, ctypes.POINTER(_lib.P), _lib.E]),
    ("mf_archive_close", None, [_lib.P]),
    ("mf_archive_engine", _lib.S, [_lib.P]),
    ("mf_archive_found_version", _lib.I, [_lib.P]),
    ("mf_archive_add", _lib.I, [_lib.P, _lib.P, _lib.P, _lib.P, ctypes.POINTER(_lib.P), _lib.E]),
    ("mf_archive_add_path", _lib.I, [_lib.P, _lib.S, _lib.P, ctypes.POINTER(_lib.P), _lib.E]),
    ("mf_archive_list", _lib.P, [_lib.P, _lib.E]),
    ("mf_archive_show", _lib.P, [_lib.P, _lib.S, _lib.E]),
    ("mf_archive_remove", _lib.I, [_lib.P, _lib.S, _lib.S, _lib.E]),
    ("mf_archive_export", _lib.P, [_lib.P, _lib.E]),
    ("mf_archive_trend", _lib.P, [_lib.P, _lib.S, _lib.I, _lib.D, _lib.S, ctypes.c_uint,
                                  _lib.E]),
    ("mf_archive_check", _lib.P, [_lib.P, _lib.P, _lib.S, ctypes.c_uint, _lib.E]),
    ("mf_archive_place", _lib.P, [_lib.P, _lib.P, _lib.S, ctypes.c_uint, _lib.E]),
    ("mf_spc_rules_parse", _lib.I, [_lib.S, ctypes.POINTER(ctypes.c_uint), _lib.E]),
    ("mf_trend_figure", _lib.P, [_lib.P, _lib.S]),
    ("mf_report_trend_text", _lib.P, [_lib.P]),
    ("mf_report_history_check_text", _lib.P, [_lib.P]),
]:
    _lib._proto(_n, _r, *_a)


class _LotInfo(ctypes.Structure):
    """mf_archive_lot_info (include/matfit/archive.h)."""
    _fields_ = [("lot", _lib.S), ("operator_name", _lib.S), ("date", _lib.S),
                ("source", _lib.S)]


def _rules(rules: str) -> int:
    mask = ctypes.c_uint()
    err = _lib.Error()
    _lib.check(lib.mf_spc_rules_parse(_lib.b(rules), ctypes.byref(mask), ctypes.byref(err)),
               err)
    return mask.value


def _call_doc(fn, *args, what=None):
    err = _lib.Error()
    doc = fn(*args, ctypes.byref(err))
    if not doc:
        _lib.check(err.code or 3, err, what)
    return doc


class Trend(TextDocument):
    """One quantity's control chart across the lots (mf_archive_trend):
    the document as `matfit trend --json` (to_dict(), its keys as
    attributes), its table as `matfit trend` prints it (report(), str()),
    and the charted lots' columns as arrays (numpy where installed)."""

    def __init__(self, doc_handle):
        text = _lib.take_text(lib.mf_report_trend_text(doc_handle))
        self._figure = _lib.take_json(lib.mf_trend_figure(doc_handle, None))
        super().__init__(_lib.take_json(doc_handle), text)
        charted = [l for l in self._doc["lots"] if l.get("value") is not None]
        self.lot_names = [l["lot"] for l in charted]
        col = lambda k: _arr.floats([l.get(k) for l in charted])
        self.value, self.stderr, self.z = col("value"), col("stderr"), col("z")
        self.lcl, self.ucl = col("lcl"), col("ucl")

    def svg(self) -> str:
        """The control chart as SVG (the drawing `matfit trend --svg` makes)."""
        return _figure_svg(self._figure)


class Archive:
    """An open archive (a SQLite path or a postgresql:// URI); close() or
    use it as a context manager."""

    def __init__(self, location: Union[str, "os.PathLike[str]"], create: bool = False):
        self._h = None
        self.location = os.fspath(location)
        h = _lib.P()
        err = _lib.Error()
        _lib.check(lib.mf_archive_open(_lib.b(self.location), _CREATE if create else 0,
                                       ctypes.byref(h), ctypes.byref(err)), err, self.location)
        self._h = h
        self.engine = lib.mf_archive_engine(h).decode()
        self.found_version = lib.mf_archive_found_version(h)

    def close(self) -> None:
        if self._h:
            lib.mf_archive_close(self._h)
            self._h = None

    def __enter__(self) -> "Archive":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self):
        self.close()

    def add(self, what: Union[str, "os.PathLike[str]", ParamSet], lot: Optional[str] = None,
            operator: Optional[str] = None, date: Optional[str] = None) -> Dict[str, Any]:
        """Records a batch folder, a parameter file or a ParamSet as a lot:
        {"id", "lot", "added", "status", "date", "inputs"} ("added" False
        when the same inputs were on record: nothing written)."""
        info = _LotInfo(_lib.b(lot), _lib.b(operator), _lib.b(date), None)
        doc = _lib.P()
        err = _lib.Error()
        if isinstance(what, ParamSet):
            rc = lib.mf_archive_add(self._h, what._h, None, ctypes.byref(info),
                                    ctypes.byref(doc), ctypes.byref(err))
        else:
            rc = lib.mf_archive_add_path(self._h, _lib.b(os.fspath(what)), ctypes.byref(info),
                                         ctypes.byref(doc), ctypes.byref(err))
        _lib.check(rc, err)
        return _lib.take_json(doc)

    def list(self) -> List[Dict[str, Any]]:
        """Every lot in test order, as `matfit archive list --json`."""
        return _lib.take_json(_call_doc(lib.mf_archive_list, self._h))

    def show(self, lot: str) -> Dict[str, Any]:
        """One lot (by name or id prefix) with its inputs, quantities,
        warnings, summary statistics and parameter file."""
        return _lib.take_json(_call_doc(lib.mf_archive_show, self._h, _lib.b(lot)))

    def remove(self, lot: str, reason: str) -> None:
        """Marks the lot removed with the reason (kept on record)."""
        err = _lib.Error()
        _lib.check(lib.mf_archive_remove(self._h, _lib.b(lot), _lib.b(reason),
                                         ctypes.byref(err)), err)

    def export(self) -> Dict[str, Any]:
        """Every quantity of every lot: {"columns": [...], "rows": [[...]]}
        (the rows `matfit archive export --csv` writes)."""
        return _lib.take_json(_call_doc(lib.mf_archive_export, self._h))

    def trend(self, quantity: str, at: Optional[float] = None, material: Optional[str] = None,
              rules: str = "all") -> Trend:
        """The lot-to-lot control chart of quantity (a function's at `at`)."""
        doc = _call_doc(lib.mf_archive_trend, self._h, _lib.b(quantity), int(at is not None),
                        float(at) if at is not None else 0.0, _lib.b(material), _rules(rules),
                        what=quantity)
        return Trend(doc)

    def check(self, new: Union[str, "os.PathLike[str]", ParamSet],
              rules: str = "1") -> Dict[str, Any]:
        """A new lot against the history, as `matfit check NEW
        --against-history DB --json` (rule 1 at the gate's family-wise
        limit by default; "we" or "all" add the run rules)."""
        p = as_params(new)
        name = os.fspath(new) if not isinstance(new, ParamSet) else "<params>"
        return _lib.take_json(_call_doc(lib.mf_archive_check, self._h, p._h, _lib.b(name),
                                        _rules(rules)))

    def place(self, new: Union[str, "os.PathLike[str]", ParamSet]) -> Dict[str, Any]:
        """Every quantity's chart with the new lot appended (the batch
        report's lot history)."""
        p = as_params(new)
        return _lib.take_json(_call_doc(lib.mf_archive_place, self._h, p._h, None,
                                        _rules("all")))


def open(location: Union[str, "os.PathLike[str]"], create: bool = False) -> Archive:
    """Opens an archive (create: make one where there is none)."""
    return Archive(location, create)
