"""One function per fit kind, in the idiom of lmfit and SciPy: files or
arrays in, a result object out (attributes, .params, .warnings,
.to_dict() equal to the CLI's --json)."""
import ctypes
import os
from collections.abc import Mapping

from . import _lib, errors, options as _opt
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


def dsc(*sources, **options):
    """Glass transition (ASTM E1356 / ISO 11357-2), thermal events and
    crystallinity (ISO 11357-3), cp(T).  Options: filler_fraction, dh100,
    threshold, tg_before=(A, B), tg_after=(A, B)."""
    return fit("dsc", *sources, **options)


def tma(*sources, **options):
    """CTE below and above Tg, Tg by TMA (ASTM E831).  Options: break_."""
    if "break_" in options:
        options["break"] = options.pop("break_")
    return fit("tma", *sources, **options)


def modulus(*sources, machine_stiffness=None, machine_compliance=None, **options):
    """Young's modulus per specimen (ISO 527-1 chord, ASTM D638 toe) and
    E(T).  Options: method, toe, room, tg, params (Tg from tg_dsc), and as
    the CLI has them, machine_stiffness (N/mm) and machine_compliance (a
    table's path): the metadata every recording is read with."""
    meta = {}
    if machine_stiffness is not None:
        if not float(machine_stiffness) > 0:
            raise errors.InputError("modulus: machine_stiffness takes a positive N/mm, not %r"
                                    % (machine_stiffness,))
        meta["machine_stiffness_N_per_mm"] = machine_stiffness
    if machine_compliance is not None:
        meta["machine_compliance"] = os.fspath(machine_compliance)
    if meta:
        read = dict(options.pop("read", None) or {})
        given = read.get("meta") or {}
        if not isinstance(given, dict):
            given = dict(m.split("=", 1) for m in ([given] if isinstance(given, str) else given))
        read["meta"] = {**given, **meta}
        options["read"] = read
    return fit("modulus", *sources, **options)


def ogden(*sources, **options):
    """Ogden hyperelastic parameters of the silicone, jointly over modes.
    Options: terms, weight, validate=[paths]."""
    return fit("ogden", *sources, **options)


def resistivity(*sources, **options):
    """Linear rho(T) with hysteresis.  Options: ref."""
    return fit("resistivity", *sources, **options)


def joule(*sources, **options):
    """C and H of the paper's Eq. (2) from heating and cooling recordings.
    Options: params (R(T), Tg), tg, fix_ambient, starts."""
    return fit("joule", *sources, **options)
