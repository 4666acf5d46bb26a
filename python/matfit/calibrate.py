"""The actuator's unknown constants from its own recordings:
matfit.calibrate (docs/ACTUATOR.md, "Calibration apart from prediction")."""
import ctypes

from . import _lib
from ._doc import TextDocument
from ._lib import lib
from .dataset import Dataset, read
from .params import ParamSet, as_params


class Calibration(TextDocument):
    """.params (the new ParamSet: the old one with actuator_hinge_width,
    conductivity where calibrated, actuator_body_continuity), .calibrated
    ({key: {value, stderr, unit, before, from, quantity}}), .validation
    (the other hinge sets, predicted: rms_deg beside rms_deg_default),
    .warnings, .to_dict() (`matfit calibrate --json`'s document without
    params_path), .report() (its text), .save(path) (the new parameter file,
    byte for byte as the CLI writes it)."""

    def __init__(self, params, doc, text):
        super().__init__(doc, text)
        self.params = params

    def save(self, path):
        self.params.save(path)

    def __repr__(self):
        return "<matfit.Calibration %s>" % ", ".join(
            "%s=%.4g" % (k, v["value"]) for k, v in self._doc.get("calibrated", {}).items())


def _open(source, read_options):
    if source is None:
        return None
    return source if isinstance(source, Dataset) else read(source, **read_options)


def calibrate(params, heating=None, bending=None, set=None, geometry=None, **read_options):
    """Calibrates the actuator on a parameter file from a hinge's heating
    recording (actuator_heating) and/or a bending recording on hinge set
    `set` (digits, "1", "12"; None: the recording's first); geometry: a
    JSON file of docs/ACTUATOR.md.  As `matfit calibrate`."""
    ps = as_params(params)
    hd, bd = _open(heating, read_options), _open(bending, read_options)
    out = ctypes.c_void_p()
    doc = ctypes.c_void_p()
    text = ctypes.c_void_p()
    err = _lib.Error()
    _lib.check(lib.mf_calibrate_params(ps._h, _lib.b(geometry), hd._h if hd else None,
                                       bd._h if bd else None, _lib.b(set), ctypes.byref(out),
                                       ctypes.byref(doc), ctypes.byref(text), ctypes.byref(err)),
               err)
    return Calibration(ParamSet(out.value), _lib.take_json(doc.value),
                       _lib.take_text(text.value))
