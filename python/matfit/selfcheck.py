"""The finite-element material cards and the StRD self-check, as `matfit
export` and `matfit strd`: the library's decisions and text."""
import ctypes
import os
from typing import Any, Dict, List, Optional, Union

from . import _lib, options as _opt
from ._lib import lib
from .params import ParamSet, as_params

Params = Union[ParamSet, str, "os.PathLike[str]"]


def export(params: Params, format: str = "calculix", poisson: Optional[float] = None,
           bulk_factor: Optional[float] = None, zero: Optional[float] = None,
           points: Optional[int] = None) -> str:
    """The material cards of a parameter file (format: calculix, abaqus or
    ansys), the text `matfit export` writes; the options are its
    (--poisson, --bulk-factor, --zero, --points), checked by the library
    (InputError naming what an option takes).  A quantity that cannot be
    written is an InputError naming the parameter file."""
    P = as_params(params)
    o = lib.mf_export_options_alloc()
    if not o:
        raise MemoryError("matfit: out of memory")
    err = _lib.Error()
    try:
        for name, v in (("format", format), ("poisson", poisson), ("bulk-factor", bulk_factor),
                        ("zero", zero), ("points", points)):
            if v is not None:
                _lib.check(lib.mf_export_options_set(o, name.encode(), _lib.b(_opt.text(v)),
                                                     ctypes.byref(err)), err)
        text = ctypes.c_void_p()
        where = os.fspath(params) if isinstance(params, (str, os.PathLike)) else None
        _lib.check(lib.mf_export_cards_text(P._h, o, ctypes.byref(text), ctypes.byref(err)),
                   err, where)
        return _lib.take_text(text.value)
    finally:
        lib.mf_export_options_free(o)


class StrdCheck(list):
    """The StRD verdicts (a list of {problem, difficulty, start, ok,
    lre_parameters, lre_stderr, lre_rss, nfev, reason, fit}, as `matfit strd
    --json`), .ok (every start agreed) and .text() (its lines)."""

    def __init__(self, rows, ok, doc_text):
        super().__init__(rows)
        self.ok = ok
        self._text = doc_text

    def text(self) -> str:
        return self._text


def strd(*paths, start: int = 0, min_digits: float = 6.0) -> StrdCheck:
    """Fits each NIST StRD problem file from its certified start 1, 2 or
    both (start=0) and judges it against the certified values, as `matfit
    strd`; a missing file is a MatfitIOError, a malformed one an InputError,
    each naming the file."""
    rows, text, ok = [], [], True
    for p in paths:
        p = os.fspath(p)
        doc = ctypes.c_void_p()
        all_ok = ctypes.c_int(0)
        err = _lib.Error()
        _lib.check(lib.mf_strd_check(_lib.b(p), int(start), float(min_digits), ctypes.byref(doc),
                                     ctypes.byref(all_ok), ctypes.byref(err)), err, p)
        text.append(_lib.take_text(lib.mf_report_strd_text(doc)))
        rows += _lib.take_json(doc)
        ok &= bool(all_ok.value)
    return StrdCheck(rows, ok, "".join(text))
