"""One function per fit kind, in the idiom of lmfit and SciPy: files or
arrays in, a result object out (attributes, .params, .warnings,
.to_dict() equal to the CLI's --json)."""
import ctypes

import os
from collections.abc import Mapping, Sequence
from typing import Any, Dict, Optional, Tuple, Union

from . import _arr, _lib, errors, options as _opt
from ._doc import Document
from ._handle import Rebuilt
from ._lib import lib
from .dataset import Dataset, ReadConfig, READ_OPTIONS, _arrays
from .params import ParamSet, as_params

# the raw-file kind each fit takes (FORMATS.md)
TEST = {"dsc": "dsc", "tma": "tma", "modulus": "tensile", "ogden": "uniaxial",
        "resistivity": "resistance", "joule": "joule"}


class FitResult(Rebuilt, Document):
    """A fit over one or more files.

    .kind; .to_dict() (the CLI's --json document, the combined values at
    the top); every key of it as an attribute (r.tg, r.cte_below_per_C,
    ...); .params (a ParamSet: what --write-params adds); .warnings (what
    the data do not support: [{severity, quantity, message}]); .report()
    (the CLI's text); .figure(i) (data, fitted curve and residuals of file
    i); .files (each file's path); in a notebook the figure and the table."""

    def __init__(self, kind, set_handle, opts, keep, names):
        self.kind = kind
        self._set = set_handle
        self._opts = opts
        self._keep = keep  # what the set points into (parameter file, strings)
        self.files = names
        self._doc = _lib.take_json(lib.mf_fitset_json(set_handle))
        self.warnings = _lib.take_json(lib.mf_fitset_warnings_json(set_handle))
        self._params = None

    @property
    def params(self):
        if self._params is None:
            ps = ParamSet._new()
            err = _lib.Error()
            _lib.check(lib.mf_fitset_to_params(self._set, ps._h, ctypes.byref(err)), err)
            self._params = ps
        return self._params

    # the fit kind's fitted function in its parameter file: what eval()
    # evaluates unless a quantity is named
    _FUNCTION = {"dsc": "cp", "modulus": "E", "ogden": "silicone", "resistivity": "resistivity"}

    def _function(self, quantity):
        name = quantity or self._FUNCTION.get(self.kind)
        if name is None or name not in self.params or not self.params[name].is_function:
            raise ValueError("matfit: the %s fit has no fitted function%s; its parameter "
                             "quantities are %s" % (self.kind, " '%s'" % quantity if quantity
                                                    else "", ", ".join(self.params.keys())))
        return name

    def eval(self, x, quantity: Optional[str] = None):
        """The fitted function at x (a number or an array), as lmfit's
        ModelResult.eval: the kind's own (DSC cp(T), modulus E(T), Ogden's
        silicone(stretch), resistivity rho(T)) or the quantity named."""
        return self.params.eval(self._function(quantity), x)[0]

    def eval_uncertainty(self, x, sigma: float = 1, quantity: Optional[str] = None):
        """The fitted function's standard error at x times sigma (the
        delta method over the parameters' covariance; NaN where none was
        estimated), as lmfit's ModelResult.eval_uncertainty."""
        se = self.params.eval(self._function(quantity), x)[1]
        if se is None or isinstance(se, float):
            return None if se is None else se * sigma
        return _arr.scaled(list(se), sigma)

    def to_pandas(self):
        """The parameter quantities as a pandas DataFrame (name, value,
        stderr, unit; a function's parameters one row each), when pandas is
        installed."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError("matfit: to_pandas() needs pandas (python3-pandas)") from e
        rows = []
        for name in self.params:
            q = self.params[name]
            if q.is_function:
                for pn, pv in (q.parameters or {}).items():
                    rows.append({"quantity": name, "parameter": pn, "value": pv.get("value"),
                                 "stderr": pv.get("stderr"), "unit": pv.get("unit", "")})
            else:
                rows.append({"quantity": name, "parameter": "", "value": q.value,
                             "stderr": q.stderr, "unit": q.unit})
        return pd.DataFrame(rows)

    def plot(self, i: int = 0, ax=None):
        """The figure of file i (data, fitted curve, residuals: the
        library's figure document, the report's) drawn with matplotlib,
        when it is installed; returns the axes."""
        try:
            import matplotlib.pyplot as plt
        except ImportError as e:
            raise ImportError("matfit: plot() needs matplotlib (python3-matplotlib)") from e
        fig = self.figure(i)
        if fig is None:
            raise ValueError("matfit: the %s fit draws no figure" % self.kind)
        if ax is None:
            _, ax = plt.subplots()
        for s in fig.get("series", []):
            x = _arr.floats(s.get("x", []))
            y = _arr.floats(s.get("y", []))
            if s.get("kind") == "points":
                ax.plot(x, y, ".", label=s.get("name"), markersize=3)
            else:
                ax.plot(x, y, "-", label=s.get("name"))
        ax.set_title(fig.get("title", ""))
        ax.set_xlabel((fig.get("x") or {}).get("label", ""))
        ax.set_ylabel((fig.get("y") or {}).get("label", ""))
        ax.legend()
        return ax

    def report(self):
        return _lib.take_text(lib.mf_fitset_report_text(self._set))

    def __str__(self):
        return self.report()

    def figure(self, i=0):
        """The figure of file i as data: {title, x, y, series, residual}, or
        None where the kind draws none."""
        doc = lib.mf_fitset_figure(self._set, i)
        return _lib.take_json(doc) if doc else None

    def __repr__(self):
        return "<matfit.FitResult %s over %d file(s): %s>" % (
            self.kind, len(self.files), ", ".join(self.files))

    def _repr_html_(self):
        from . import svg
        figs = "".join(svg.figure(self.figure(i)) for i in range(min(len(self.files), 6))
                       if self.figure(i))
        return "<div>%s%s%s</div>" % (figs, svg.params_table([self.params[k]
                                                              for k in self.params]),
                                      svg.warnings_list(self.warnings))

    def __del__(self):
        s, self._set = getattr(self, "_set", None), None
        if s:
            lib.mf_fitset_free(s)
        o, self._opts = getattr(self, "_opts", None), None
        if o:
            lib.mf_fitkind_opts_free(lib.mf_fitkind_find(self.kind.encode()), o)


def _sources(args):
    out = []
    for a in args:
        if isinstance(a, (list, tuple)) and not isinstance(a, str):
            out.extend(a)
        else:
            out.append(a)
    return out


def fit(kind, *sources, params=None, meta=None, read=None, validate=None, strict=False,
        **options):
    """Fits files (paths), datasets (matfit.read / matfit.dataset) or
    arrays (a mapping of canonical column names to arrays, with meta=
    its metadata) with one kind; options are the CLI's (filler_fraction=,
    tg_before=(40, 50), method="chord", ...), params= a ParamSet or path
    (Joule: R(T) and Tg; modulus: Tg), read= reading options for the
    paths (kind, meta, map, ...); meta= applies to paths (as --meta) and
    arrays alike; strict=True fails a fit that warns (an
    implausible value, a lack of fit), as --strict.  Raises InputError naming the file and
    line of the first failure; a fit that did not converge raises
    ConvergenceError."""
    k = lib.mf_fitkind_find(kind.encode())
    if not k:
        raise ValueError("matfit: no fit kind '%s' (there are: %s)" % (kind, ", ".join(TEST)))
    srcs = _sources(sources)
    if not srcs:
        raise TypeError("matfit.%s: no input (paths, datasets or arrays)" % kind)
    opts = lib.mf_fitkind_opts_alloc(k)
    if not opts:
        raise MemoryError("matfit: out of memory")
    keep = []
    try:
        err = _lib.Error()
        for key, value in options.items():
            if value is None:
                continue
            v = _opt.pair(value) if key in ("tg_before", "tg_after") else _opt.text(value)
            _lib.check(lib.mf_fitkind_opts_set(k, opts, _lib.b(_opt.name(key)), _lib.b(v),
                                               ctypes.byref(err)), err)
        for path in ([validate] if isinstance(validate, (str, os.PathLike)) else validate or []):
            _lib.check(lib.mf_fitkind_opts_set(k, opts, b"validate", _lib.b(path),
                                               ctypes.byref(err)), err, path)
        if params is not None:
            ps = as_params(params)
            keep.append(ps)
            _lib.check(lib.mf_fitkind_opts_params(k, opts, ps._h, ctypes.byref(err)), err)
        # meta= is the metadata of every source: arrays take it as theirs,
        # paths as --meta (never ignored for one kind of source)
        rd = dict(read or {})
        if meta and any(isinstance(x, (str, os.PathLike)) for x in srcs):
            given = rd.get("meta") or {}
            if not isinstance(given, Mapping):
                given = dict(str(g).split("=", 1) for g in
                             ([given] if isinstance(given, str) else given))
            rd["meta"] = dict(given, **meta)
        cfg = ReadConfig(**rd)
        keep.append(cfg)
        names, handles = [], []
        for i, s in enumerate(srcs):
            if isinstance(s, (str, os.PathLike)):
                names.append(os.fspath(s))
                handles.append(None)
            elif isinstance(s, Dataset):
                names.append(s.path)  # read again with its own options
                handles.append(s._new_handle())
            elif isinstance(s, Mapping) or hasattr(s, "columns"):
                name = "<arrays %d>" % (i + 1) if len(srcs) > 1 else "<arrays>"
                names.append(name)
                handles.append(_arrays(TEST[kind], s, meta, name))
            else:
                raise TypeError("matfit.%s: %r is not a path, a dataset or a mapping of "
                                "arrays" % (kind, s))
        cnames = (ctypes.c_char_p * len(names))(*[_lib.b(n) for n in names])
        keep.append(cnames)
        sh = ctypes.c_void_p()
        _lib.check(lib.mf_fitset_alloc(k, opts, cnames, len(names), ctypes.byref(sh),
                                       ctypes.byref(err)), err)
        for i, h in enumerate(handles):
            if h is None:
                lib.mf_fitset_run_file(sh, i, cfg.opts)
            else:
                lib.mf_fitset_fit_dataset(sh, i, h)
        rc = lib.mf_fitset_finish(sh, 2 if strict else 0, 1)  # MF_FITSET_STRICT
        if rc != 0:
            st = _lib.take_json(lib.mf_fitset_status_json(sh))
            lib.mf_fitset_free(sh)
            msgs = [f["message"] for f in st["files"] if f["message"]]
            if st["message"]:
                msgs.append(st["message"])
            msg = msgs[0] if msgs else "%s: the fit failed" % kind
            code = errors.ENOCONV if "converge" in msg else errors.EINPUT
            e = errors.from_code(code, msg)
            e.messages = msgs
            raise e
    except BaseException:
        lib.mf_fitkind_opts_free(k, opts)
        raise
    r = FitResult(kind, sh, opts, keep, names)
    # copied and pickled by fitting again (matfit/_handle.py)
    r._recipe = (fit, (kind,) + tuple(srcs), dict(options, params=params, meta=meta, read=read,
                                                   validate=validate, strict=strict))
    return r


# The sources a fit takes: paths, datasets (matfit.read), or mappings of
# canonical column names to arrays (with meta= their metadata).
Source = Union[str, "os.PathLike[str]", Dataset, Mapping[str, Any]]
Params = Union[ParamSet, str, "os.PathLike[str]", None]
Range = Optional[Tuple[float, float]]


def _common(params: Params, meta: Optional[Mapping[str, Any]],
            read: Optional[Mapping[str, Any]], strict: bool) -> Dict[str, Any]:
    return {"params": params, "meta": meta, "read": read, "strict": strict}


def dsc(*sources: Source, filler_fraction: Optional[float] = None,
        dh100: Optional[float] = None, threshold: Optional[float] = None,
        tg_before: Range = None, tg_after: Range = None, params: Params = None,
        meta: Optional[Mapping[str, Any]] = None, read: Optional[Mapping[str, Any]] = None,
        strict: bool = False) -> "FitResult":
    """Glass transition (ASTM E1356 / ISO 11357-2), thermal events and
    crystallinity (ISO 11357-3), cp(T), as `matfit dsc`.

    filler_fraction: w = 1 - F in the crystallinity (default: the file's
    filler_fraction metadata, else 0, said); dh100: J/g of the 100 %
    crystalline polymer (default PLA's 93, warned for another material);
    threshold: event detection in noise sd (6); tg_before, tg_after: the
    baseline ranges (degC) for Tg; params: a parameter file; meta: the
    sources' metadata (paths: as --meta); read: reading options (kind, map,
    delimiter, decimal, segment, skip_bad_rows, ...); strict: a warning
    fails the fit."""
    return fit("dsc", *sources, filler_fraction=filler_fraction, dh100=dh100,
               threshold=threshold, tg_before=tg_before, tg_after=tg_after,
               **_common(params, meta, read, strict))


def tma(*sources: Source, break_: Optional[float] = None, params: Params = None,
        meta: Optional[Mapping[str, Any]] = None, read: Optional[Mapping[str, Any]] = None,
        strict: bool = False) -> "FitResult":
    """CTE below and above Tg and Tg by TMA (ASTM E831), as `matfit tma`;
    break_: the break temperature fixed (degC) instead of fitted; the rest
    as dsc()."""
    return fit("tma", *sources, **{"break": break_}, **_common(params, meta, read, strict))


def modulus(*sources: Source, method: Optional[str] = None, toe: Optional[str] = None,
            room: Optional[float] = None, tg: Optional[float] = None,
            machine_stiffness: Optional[float] = None,
            machine_compliance: Union[str, "os.PathLike[str]", None] = None,
            params: Params = None, meta: Optional[Mapping[str, Any]] = None,
            read: Optional[Mapping[str, Any]] = None, strict: bool = False) -> "FitResult":
    """Young's modulus per specimen (ISO 527-1 chord, ASTM D638 toe) and
    E(T), as `matfit modulus`.  method: chord, regression, ...; toe: the
    toe compensation; room: E(room) at this degC (25); tg: for E(Tg)/E(room)
    (params gives tg_dsc); machine_stiffness (N/mm) and machine_compliance
    (a table's path): the metadata every recording is read with; the rest
    as dsc()."""
    extra = {}
    if machine_stiffness is not None:
        if not float(machine_stiffness) > 0:
            raise errors.InputError("modulus: machine_stiffness takes a positive N/mm, not %r"
                                    % (machine_stiffness,))
        extra["machine_stiffness_N_per_mm"] = machine_stiffness
    if machine_compliance is not None:
        extra["machine_compliance"] = os.fspath(machine_compliance)
    if extra:
        read = dict(read or {})
        given = read.get("meta") or {}
        if not isinstance(given, dict):
            given = dict(m.split("=", 1) for m in ([given] if isinstance(given, str) else given))
        read["meta"] = {**given, **extra}
    return fit("modulus", *sources, method=method, toe=toe, room=room, tg=tg,
               **_common(params, meta, read, strict))


def ogden(*sources: Source, terms: Optional[int] = None, weight: Optional[str] = None,
          validate: Union[str, "os.PathLike[str]", Sequence[str], None] = None,
          params: Params = None, meta: Optional[Mapping[str, Any]] = None,
          read: Optional[Mapping[str, Any]] = None, strict: bool = False) -> "FitResult":
    """The silicone's Ogden model jointly over modes, as `matfit ogden`.
    terms: 1, 2 or 3 (default by AICc); weight: relative, absolute or auto
    (default: the data's noise model, said); validate: recordings not
    fitted, for per-mode errors; the rest as dsc()."""
    return fit("ogden", *sources, terms=terms, weight=weight, validate=validate,
               **_common(params, meta, read, strict))


def resistivity(*sources: Source, ref: Optional[float] = None, params: Params = None,
                meta: Optional[Mapping[str, Any]] = None,
                read: Optional[Mapping[str, Any]] = None, strict: bool = False) -> "FitResult":
    """Linear rho(T) with its hysteresis, as `matfit resistivity`; ref: the
    reference temperature (degC, 25); the rest as dsc()."""
    return fit("resistivity", *sources, ref=ref, **_common(params, meta, read, strict))


def joule(*sources: Source, tg: Optional[float] = None, fix_ambient: Optional[bool] = None,
          starts: Optional[int] = None, params: Params = None,
          meta: Optional[Mapping[str, Any]] = None, read: Optional[Mapping[str, Any]] = None,
          strict: bool = False) -> "FitResult":
    """C and H of the paper's Eq. (2) from heating and cooling recordings,
    as `matfit joule`; params gives R(T) and Tg; tg: Tg (degC) where it does
    not; fix_ambient: hold the ambient at the recording's; starts: the
    multistart's count; the rest as dsc()."""
    return fit("joule", *sources, tg=tg, fix_ambient=fix_ambient, starts=starts,
               **_common(params, meta, read, strict))
