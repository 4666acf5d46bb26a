"""The bundled actuator model on a parameter file: heating, bending and
locking, with the options of `matfit predict` and arrays out."""
import ctypes
import json
import os


from . import _arr, _lib, options as _opt
from ._doc import Document
from ._lib import lib
from .params import as_params


class Prediction(Document):
    """A prediction: .to_dict() (the CLI's --json document), its keys as
    attributes (lists of numbers as numpy arrays, lists without numpy), .assumed (what the
    parameter file lacked and the model assumed)."""

    def __init__(self, what, doc, assumed):
        self.what = what
        self._doc = doc
        self.assumed = assumed

    def _value(self, v):
        if isinstance(v, list) and v and all(isinstance(x, (int, float)) or x is None
                                             for x in v):
            return _arr.floats(v)
        return v

    def __repr__(self):
        return "<matfit.Prediction %s: %s>" % (self.what, ", ".join(self._doc))

    def figure(self, which=None):
        """The library's figure of the prediction (mf_predict_figure): the
        history of a heating run or of the protocol in time, or joint 1
        against the pressure per hinge set with its 95 % band; None for a
        prediction without one (lock, a sweep).  which="sensitivity": the
        tornado of a prediction made with sensitivity=True."""
        kind = which or self.what
        p = lib.mf_predict_figure_text(json.dumps(self._doc).encode(), kind.encode())
        return json.loads(_lib.take_text(p)) if p else None

    def text(self, csv: bool = False) -> str:
        """The prediction as matfit predict prints it (csv=True: its history
        or rows as CSV, as --csv), rendered by the library from the
        document."""
        p = lib.mf_report_predict_text(json.dumps(self._doc).encode(), self.what.encode(),
                                       int(bool(csv)))
        if not p:
            raise ValueError("matfit: the %s prediction has no text" % self.what)
        return _lib.take_text(p)

    def __str__(self):
        return self.text()

    def _repr_html_(self):
        from . import svg
        scalars = "".join("<tr><td>%s</td><td>%s</td><td>%s</td></tr>"
                          % (svg.esc(k), svg.esc("%.6g" % v),
                             svg.esc(self._doc.get(k + "_ci95") or ""))
                          for k, v in self._doc.items()
                          if isinstance(v, (int, float)) and not isinstance(v, bool))
        return "<div>%s<table><tr><th>output</th><th>value</th><th>95 %% interval</th></tr>" \
               "%s</table></div>" % (svg.figure(self.figure()), scalars)


class Bending(Prediction):
    """Bending rows: .pressure_psi, .active (hinge sets), .joint_deg (rows x
    the actuator's hinges), .tip_x_mm, .tip_y_mm, .tip_angle_deg as arrays; .rows the documents."""

    @property
    def rows(self):
        return self._doc["rows"]

    def _col(self, key):
        return _arr.floats([r[key] for r in self.rows])

    @property
    def pressure_psi(self):
        return self._col("pressure_psi")

    @property
    def active(self):
        return [r["active"] for r in self.rows]

    @property
    def joint_deg(self):
        rows = [_arr.floats(r["joint_deg"]) for r in self.rows]
        nh = len(rows[0]) if rows else 0  # the actuator's hinges
        return _arr.np.array(rows, dtype=float).reshape(-1, nh) if _arr.np is not None else rows

    @property
    def tip_x_mm(self):
        return self._col("tip_x_mm")

    @property
    def tip_y_mm(self):
        return self._col("tip_y_mm")

    @property
    def tip_angle_deg(self):
        return self._col("tip_angle_deg")


def _set(o, key, value, err):
    if value is None or value is False and key not in ("stop_at_tg", "nonlinear"):
        return
    name = _opt.name(key)
    if key == "sample" and isinstance(value, (tuple, list)):
        value = "x".join("%r" % float(v) for v in value)
    elif key == "sweep" and isinstance(value, (tuple, list)):
        value = "thickness=%r:%r:%r" % tuple(float(v) for v in value)
    elif key == "active" and isinstance(value, (tuple, list)):
        value = ",".join(str(v) for v in value)
    elif key == "active" and isinstance(value, int):
        value = str(value)
    _lib.check(lib.mf_predict_set(o, _lib.b(name), _lib.b(_opt.text(value)),
                                  ctypes.byref(err)), err)


def _run(what, params, geometry=None, **options):
    ps = as_params(params)
    err = _lib.Error()
    o = lib.mf_predict_options_alloc(what.encode(), ctypes.byref(err))
    if not o:
        _lib.check(err.code or 3, err)
    try:
        for key, value in options.items():
            _set(o, key, value, err)
        doc = ctypes.c_void_p()
        assumed = ctypes.create_string_buffer(256)
        g = os.fspath(geometry) if geometry is not None else None
        _lib.check(lib.mf_predict_params_json(ps._h, _lib.b(g), o, None, ctypes.byref(doc),
                                              assumed, 256, ctypes.byref(err)), err, g)
        d = _lib.take_json(doc.value)
    finally:
        lib.mf_predict_options_free(o)
    cls = Bending if what == "bending" else Prediction
    return cls(what, d, assumed.value.decode())


def heating(params, geometry=None, **options):
    """The hinge's temperature history under a drive: voltage= or current=,
    on=, duration=, dt=, stop_at_tg=, sample=(L, W, t) for a bare sample,
    sweep=(from, to, step) for the cooling time against thickness.
    Arrays: .time_s, .temperature_C, .silicone_C, .current_A."""
    return _run("heating", params, geometry, **options)


def bending(params, geometry=None, **options):
    """Joint angles and tip pose: pressure=[psi...], unit="psi"|"kPa",
    active=["none", 1, 123], nonlinear=, hinge_temperature=, voltage=,
    compare=path (a bending recording)."""
    return _run("bending", params, geometry, **options)


def lock(params, geometry=None, **options):
    """Locked angles after pressure off and the tip payload: pressure=,
    active=, tolerance=, object= (mm), state= ("passive" or "active"),
    mount= (the base axis below the horizontal, deg: 90 pointing down)."""
    return _run("lock", params, geometry, **options)


def transient(params, geometry=None, **options):
    """The activation and locking protocol as one run: pressure= held to
    release= s, the drive (voltage= or current=, on= s), duration=, dt=,
    active=.  Arrays: .time_s, .current_A, .hinge_C, .E_hinge_Pa,
    .pressure_psi, .joint1_deg, .joint2_deg, ... (one per hinge); .locked_joint_deg."""
    return _run("transient", params, geometry, **options)
