"""The CI gate, as `matfit check NEW --against REF`: the library's decision
(mf_check_json), the same document as `matfit check --json`."""
import ctypes
import os
from typing import Any, Dict, Optional, Union

from . import _lib
from ._lib import lib
from .params import ParamSet, as_params

Params = Union[ParamSet, str, "os.PathLike[str]"]


def default_tolerances() -> str:
    """The tolerance file the package ships (docs/tolerances.json)."""
    here = os.path.join(os.path.dirname(__file__), "tolerances.json")
    if os.path.exists(here):
        return here
    repo = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "tolerances.json")
    return os.path.normpath(repo)


def check(new: Params, against: Params, tolerances: Union[str, "os.PathLike[str]", None] = None,
          fail_on_warning: bool = False) -> Dict[str, Any]:
    """Every quantity of new against the reference: {"pass", "failures",
    "rows": [{quantity, at, reference, new, difference, limit, unit,
    result}], "warnings"}, as `matfit check --json`.  tolerances: a
    tolerance file (default: the package's docs/tolerances.json);
    fail_on_warning: a warning the new file carries fails too."""
    n, r = as_params(new), as_params(against)
    path = os.fspath(tolerances) if tolerances is not None else default_tolerances()
    tol = ctypes.c_void_p()
    err = _lib.Error()
    _lib.check(lib.mf_tolerances_read(_lib.b(path), ctypes.byref(tol), ctypes.byref(err)), err,
               path)
    try:
        name = lambda p: os.fspath(p) if isinstance(p, (str, os.PathLike)) else "<params>"
        doc = lib.mf_check_json(n._h, r._h, tol, int(bool(fail_on_warning)),
                                _lib.b(name(new)), _lib.b(name(against)))
        return _lib.take_json(doc)
    finally:
        _lib.take_json(tol)  # frees the tolerances (mf_json_text takes the reference)
