"""Where a model and a recording differ, and why: matfit.diagnose."""
import ctypes
import os

from . import _lib
from . import options as _opt
from ._doc import Document, TextDocument
from ._handle import Rebuilt
from ._lib import lib
from .dataset import Dataset, read
from .params import as_params


class Diagnosis(Rebuilt, Document):
    """.verdict ("none", a mechanism id, "a+b" for two at once, or
    "unexplained"), .mechanisms (the ids the verdict names), .regions (where
    the residual is structured), .candidates (each mechanism or pair with
    its parameters and ΔBIC), .empirical (for an unexplained mismatch: the
    generic form, its parameters, the share of the excess it removes; None
    otherwise), .detection_limits ({id: {parameter, value, unit, ...}}),
    .advice, .to_dict() (the CLI's --json document), .report() (its text),
    .figure() (recording, base model, the model with the mechanisms or the
    empirical form, residual, regions)."""

    def __init__(self, handle, ds):
        self._h = handle
        self._ds = ds  # the diagnosis points into its columns
        self._doc = _lib.take_json(lib.mf_diagnosis_json(handle, ds._h))
        self.verdict = self._doc.get("verdict")
        self.regions = self._doc.get("regions", [])
        self.candidates = self._doc.get("candidates", [])
        self.mechanisms = self._doc.get("mechanisms", [])
        self.empirical = self._doc.get("empirical")
        self.detection_limits = self._doc.get("detection_limits", {})
        self.advice = self._doc.get("advice", [])

    def report(self):
        return _lib.take_text(lib.mf_diagnosis_text(self._h))

    def __str__(self):
        return self.report()

    def figure(self):
        return _lib.take_json(lib.mf_diagnosis_figure(self._h))

    def __repr__(self):
        return "<matfit.Diagnosis %s: %s>" % (self._ds.path, self.verdict)

    def _repr_html_(self):
        from . import svg
        return "<div>%s<pre>%s</pre></div>" % (svg.figure(self.figure()), svg.esc(self.report()))

    def __del__(self):
        h, self._h = getattr(self, "_h", None), None
        if h:
            lib.mf_diagnosis_free(h)


def diagnose(source, params=None, recalibrate=False, limits=True, pairs=True, empirical=True,
             replicates=32, seed=1, threads=2, geometry=None, **read_options):
    """Diagnoses a Joule recording (against Eq. (2); with params= its R(T)
    and, unless recalibrate, its simulation) or a TMA run.  source: a path
    or a Dataset.  limits: the detection limits (replicates noise
    realisations, seeded); pairs: the second-mechanism search; empirical:
    the empirical block of an unexplained mismatch; threads: 1 or 2 for the
    mechanisms' fits; geometry: a bending recording's actuator (a JSON file
    of docs/ACTUATOR.md; params= is required for a bending recording).  As
    `matfit diagnose`."""
    ds = source if isinstance(source, Dataset) else read(source, **read_options)
    ps = as_params(params) if params is not None else None
    h = ctypes.c_void_p()
    err = _lib.Error()
    o = lib.mf_diag_options_alloc()
    if not o:
        raise MemoryError("out of memory")
    try:
        geo = _lib.b(_opt.text(geometry)) if geometry is not None else None
        for k, v in (("limits", limits), ("pairs", pairs), ("empirical", empirical),
                     ("replicates", replicates), ("seed", seed), ("threads", threads)):
            _lib.check(lib.mf_diag_options_set(o, k.encode(), _lib.b(_opt.text(v)),
                                               ctypes.byref(err)), err)
        if geo is not None:  # the library reads the path during the run: kept alive here
            _lib.check(lib.mf_diag_options_set(o, b"geometry", geo, ctypes.byref(err)), err)
        _lib.check(lib.mf_diagnosis_run(ds._h, ps._h if ps else None, int(bool(recalibrate)), o,
                                        ctypes.byref(h), ctypes.byref(err)), err, ds.path)
    finally:
        lib.mf_diag_options_free(o)
    d = Diagnosis(h, ds)
    d._params = ps
    d._recipe = (diagnose, (ds, ps), dict(read_options, recalibrate=recalibrate, limits=limits,
                                          pairs=pairs, empirical=empirical,
                                          replicates=replicates, seed=seed, threads=threads,
                                          geometry=geometry))
    return d


class AcrossRates(TextDocument):
    """One sample's DSC scans at several rates (matfit.across_rates):
    .verdict (thermal_lag, glass_kinetics, none, rate_dependent or
    unexplained), .why, .scans ([{file, rate_C_per_min, tg_midpoint_C,
    stderr_C}]), .lag ({tau_s, tau_stderr_s, tg0_C, ...}), .kinetics
    ({K_per_decade, ...}), .to_dict() (the CLI's --json document),
    .report() (its text)."""

    def __repr__(self):
        return "<matfit.AcrossRates %d scans: %s>" % (len(self._doc.get("scans", [])),
                                                      self._doc.get("verdict"))


def across_rates(sources, **read_options):
    """The lag between sensor and sample from one sample's DSC heating
    scans at several rates (sources: paths or Datasets): the glass
    transition's midpoint against the rate as a lag and as the glass's own
    kinetics.  As `matfit diagnose --across-rates`."""
    dss = [s if isinstance(s, Dataset) else read(s, **read_options) for s in sources]
    n = len(dss)
    hs = (ctypes.c_void_p * max(n, 1))(*[d._h for d in dss])
    paths = (ctypes.c_char_p * max(n, 1))(*[_lib.b(d.path) for d in dss])
    r = ctypes.c_void_p()
    err = _lib.Error()
    _lib.check(lib.mf_dsc_rates_fit(hs, n, ctypes.byref(r), ctypes.byref(err)), err)
    try:
        doc = _lib.take_json(lib.mf_report_dsc_rates_json(r, paths))
        text = _lib.take_text(lib.mf_report_dsc_rates_text(r, paths))
    finally:
        lib.mf_dsc_rates_free(r)
    return AcrossRates(doc, text)
