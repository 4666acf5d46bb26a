"""matfit for Python: the C library in-process (ctypes over libmatfit.so),
numpy in and out when it is installed (lists without it).

    import matfit
    r = matfit.dsc("dsc.csv")             # or arrays: matfit.dsc({...}, meta={...})
    r.tg["midpoint_C"], r.params["tg_dsc"], r.to_dict()   # == matfit dsc --json
    b = matfit.batch("datasets/cpla-ref"); b.save("params.json")
    h = matfit.predict.heating(b.params, voltage=12); h.temperature_C
    with matfit.archive.open("lots.db", create=True) as a: a.add("out/"); a.trend("E", at=25)

Errors are exceptions carrying the file, the line and the library's
message (InputError is a ValueError); nothing prints.
"""
from . import _lib
from .errors import MatfitError, InputError, MatfitIOError, ConvergenceError
from .dataset import Dataset, read, dataset
from .params import Param, ParamSet, load_params
from .fits import FitResult, fit, dsc, tma, modulus, ogden, resistivity, joule
from .batch import Batch, batch
from .diagnose import AcrossRates, Diagnosis, across_rates, diagnose
from .calibrate import Calibration, calibrate
from .check import check
from .selfcheck import StrdCheck, export, strd
from . import predict
from . import archive
from .design import Design, design

__version__ = _lib.lib.mf_version().decode()

__all__ = ["MatfitError", "InputError", "MatfitIOError", "ConvergenceError", "Dataset",
           "read", "dataset", "Param", "ParamSet", "load_params", "FitResult", "fit", "dsc",
           "tma", "modulus", "ogden", "resistivity", "joule", "Batch", "batch", "Diagnosis",
           "diagnose", "AcrossRates", "across_rates", "Calibration", "calibrate", "check",
           "export", "strd", "StrdCheck", "predict", "archive", "Design", "design", "__version__"]
