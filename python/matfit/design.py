"""The actuator designed to targets, as `matfit design` (docs/ACTUATOR.md,
"Design"): the model searched over the varied dimensions by NLopt with the
hinge's temperature limit and the designer's limits held.

    d = matfit.design("params.json", targets={"steady_current_A": 0.06},
                      vary={"hinge_width_mm": (2, 10)})
    d.feasible, d.design, d.targets, str(d)      # == matfit design --json
"""
import ctypes
import os
from typing import Dict, Iterable, Mapping, Optional, Tuple, Union

from . import _lib
from ._doc import TextDocument
from ._lib import lib
from .params import ParamSet, as_params

for _n, _r, _a in [
    ("mf_design_spec_alloc", _lib.P, []),
    ("mf_design_spec_free", None, [_lib.P]),
    ("mf_design_spec_add", _lib.I, [_lib.P, _lib.S, _lib.S, _lib.E]),
    ("mf_design_run", _lib.I, [_lib.P, _lib.S, _lib.P, ctypes.POINTER(_lib.P), _lib.E]),
    ("mf_report_design_text", _lib.P, [_lib.P]),
]:
    _lib._proto(_n, _r, *_a)


class Design(TextDocument):
    """A design (mf_design_run's document): .design, .targets, .limits,
    .active, .sensitivity, .feasible, .geometry (the geometry file predict
    takes), .message; report() and str() the CLI's text."""

    def save_geometry(self, path: Union[str, "os.PathLike[str]"]) -> None:
        """Writes the design as a geometry file (`predict --geometry`)."""
        import json
        with open(path, "w") as f:
            json.dump(self._doc["geometry"], f, indent=2)


def design(params: Union[ParamSet, str, "os.PathLike[str]"], targets: Mapping[str, float],
           vary: Mapping[str, Tuple[float, float]], limits: Iterable[str] = (),
           pressure: Optional[float] = None, active: Optional[str] = None,
           voltage: Optional[float] = None, current: Optional[float] = None,
           geometry: Union[str, "os.PathLike[str]", None] = None) -> Design:
    """The design meeting targets {KEY: value} over vary {NAME: (lo, hi)},
    with limits ["steady_current_A<=0.08", ...] held; the settings as
    `matfit design` takes them.  InputError for a specification the
    library refuses (it names what it expected)."""
    p = as_params(params)
    spec = lib.mf_design_spec_alloc()
    if not spec:
        raise MemoryError("matfit: out of memory")
    try:
        err = _lib.Error()
        adds = [("target", "%s=%.17g" % (k, v)) for k, v in targets.items()]
        adds += [("vary", "%s=%.17g:%.17g" % (k, lo, hi)) for k, (lo, hi) in vary.items()]
        adds += [("limit", str(l)) for l in limits]
        for kind, v in (("pressure", pressure), ("active", active), ("voltage", voltage),
                        ("current", current)):
            if v is not None:
                adds.append((kind, str(v) if kind == "active" else "%.17g" % v))
        for kind, text in adds:
            _lib.check(lib.mf_design_spec_add(spec, _lib.b(kind), _lib.b(text),
                                              ctypes.byref(err)), err)
        doc = _lib.P()
        g = os.fspath(geometry) if geometry is not None else None
        _lib.check(lib.mf_design_run(p._h, _lib.b(g), spec, ctypes.byref(doc),
                                     ctypes.byref(err)), err, g)
        text = _lib.take_text(lib.mf_report_design_text(doc))
        return Design(_lib.take_json(doc), text)
    finally:
        lib.mf_design_spec_free(spec)
