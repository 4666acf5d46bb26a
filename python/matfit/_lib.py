"""The shared library, loaded once, and the prototypes of what the package calls.

Everything crosses the boundary as opaque handles, C strings, arrays of
doubles and JSON documents made by the library itself (the same bytes the
CLI prints): no C struct is mirrored here except the error buffer.
"""
import ctypes
import ctypes.util
import json
import os

from . import errors

_HERE = os.path.dirname(os.path.abspath(__file__))


def _candidates():
    env = os.environ.get("MATFIT_LIBRARY")
    if env:
        yield env
    yield os.path.join(_HERE, "libmatfit.so.0")
    # a checkout: python/matfit/ beside build/
    yield os.path.join(_HERE, os.pardir, os.pardir, "build", "libmatfit.so.0")
    found = ctypes.util.find_library("matfit")
    if found:
        yield found


def _load():
    tried = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            tried.append(path)
            continue
        try:
            return ctypes.CDLL(path)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
    raise ImportError("matfit: libmatfit.so.0 not found (tried %s); build it with 'make' "
                      "or set MATFIT_LIBRARY" % ", ".join(tried))


lib = _load()


class Error(ctypes.Structure):
    """mf_error (include/matfit/error.h)."""
    _fields_ = [("code", ctypes.c_int), ("msg", ctypes.c_char * 1024)]


P = ctypes.c_void_p
S = ctypes.c_char_p
D = ctypes.c_double
Z = ctypes.c_size_t
I = ctypes.c_int
E = ctypes.POINTER(Error)
DP = ctypes.POINTER(ctypes.c_double)


def _proto(name, res, *args):
    f = getattr(lib, name)
    f.restype = res
    f.argtypes = list(args)
    return f


# Strings the library returns for the caller to free come back as c_void_p,
# so that they can be freed with mf_free after the copy.
for _n, _r, _a in [
    ("mf_version", S, []),
    ("mf_free", None, [P]),
    ("mf_json_text", P, [P]),
    # datasets
    ("mf_dataset_open", I, [S, P, ctypes.c_uint, ctypes.POINTER(P), E]),
    ("mf_dataset_from_arrays", I, [S, S, ctypes.POINTER(S), Z, ctypes.POINTER(S),
                                   ctypes.POINTER(DP), Z, Z, ctypes.POINTER(P), E]),
    ("mf_dataset_free", None, [P]),
    ("mf_dataset_describe", P, [P]),
    ("mf_dataset_recipe", P, [P, P]),
    ("mf_dataset_rows", Z, [P]),
    ("mf_dataset_column", DP, [P, S, E]),
    ("mf_read_config_alloc", P, []),
    ("mf_read_config_free", None, [P]),
    ("mf_read_config_set", I, [P, S, S, E]),
    ("mf_read_config_opts", P, [P]),
    # fit kinds and sets
    ("mf_fitkind_find", P, [S]),
    ("mf_fitkind_opts_alloc", P, [P]),
    ("mf_fitkind_opts_free", None, [P, P]),
    ("mf_fitkind_opts_set", I, [P, P, S, S, E]),
    ("mf_fitset_alloc", I, [P, P, ctypes.POINTER(S), Z, ctypes.POINTER(P), E]),
    ("mf_fitset_run_file", None, [P, Z, P]),
    ("mf_fitset_fit_dataset", None, [P, Z, P]),
    ("mf_fitset_finish", I, [P, ctypes.c_uint, I]),
    ("mf_fitset_json", P, [P]),
    ("mf_fitset_report_text", P, [P]),
    ("mf_fitset_figure", P, [P, Z]),
    ("mf_fitset_to_params", I, [P, P, E]),
    ("mf_fitset_status_json", P, [P]),
    ("mf_fitset_warnings_json", P, [P]),
    ("mf_fitset_free", None, [P]),
    ("mf_fitkind_opts_params", I, [P, P, P, E]),
    # parameter files
    ("mf_params_alloc", P, [S, S]),
    ("mf_params_free", None, [P]),
    ("mf_params_read", I, [S, ctypes.POINTER(P), E]),
    ("mf_params_parse", I, [S, S, Z, ctypes.POINTER(P), E]),
    ("mf_params_write", I, [P, S, E]),
    ("mf_params_lock", I, [S]),
    ("mf_tolerances_read", I, [S, ctypes.POINTER(P), E]),
    ("mf_check_json", P, [P, P, P, I, S, S]),
    ("mf_params_unlock", None, [I]),
    ("mf_params_dumps", P, [P]),
    ("mf_params_eval", I, [P, S, D, DP, DP, ctypes.POINTER(I), E]),
    ("mf_params_set_text", I, [P, S, S, E]),
    # batch
    ("mf_batch_discover", I, [S, S, S, P, ctypes.c_uint, ctypes.POINTER(P), E]),
    ("mf_batch_files_free", None, [P]),
    ("mf_batch_options_alloc", P, []),
    ("mf_batch_options_free", None, [P]),
    ("mf_batch_options_set", I, [P, S, S, E]),
    ("mf_batch_options_set_read", None, [P, P]),
    ("mf_batch_run", I, [P, P, ctypes.POINTER(P), E]),
    ("mf_batch_result_json", P, [P]),
    ("mf_batch_result_params", P, [P]),
    ("mf_batch_html", I, [S, P, Z, I, E]),
    ("mf_batch_result_free", None, [P]),
    ("mf_batch_run_materials", I, [P, P, ctypes.POINTER(P), E]),
    ("mf_batch_runs_free", None, [P]),
    ("mf_batch_runs_count", Z, [P]),
    ("mf_batch_runs_material", S, [P, Z]),
    ("mf_batch_runs_out", S, [P, Z]),
    ("mf_batch_runs_result", P, [P, Z]),
    ("mf_batch_runs_rc", I, [P, Z]),
    ("mf_batch_runs_message", S, [P, Z]),
    # predictions
    ("mf_predict_options_alloc", P, [S, E]),
    ("mf_predict_options_free", None, [P]),
    ("mf_predict_set", I, [P, S, S, E]),
    ("mf_predict_params_json", I, [P, S, P, P, ctypes.POINTER(P), ctypes.c_char_p, Z, E]),
    # diagnosis
    ("mf_calibrate_params", I, [P, S, P, P, S, ctypes.POINTER(P), ctypes.POINTER(P),
                                ctypes.POINTER(P), E]),
    ("mf_predict_figure_text", P, [S, S]),
    ("mf_report_predict_text", P, [S, S, I]),
    # export and the StRD self-check
    ("mf_export_options_alloc", P, []),
    ("mf_export_options_free", None, [P]),
    ("mf_export_options_set", I, [P, S, S, E]),
    ("mf_export_cards_text", I, [P, P, ctypes.POINTER(P), E]),
    ("mf_strd_check", I, [S, I, D, ctypes.POINTER(P), ctypes.POINTER(I), E]),
    ("mf_report_strd_text", P, [P]),
    ("mf_svg_figure_text", P, [S]),
    ("mf_gnuplot_figure_text", P, [S, E]),
    ("mf_diag_options_alloc", P, []),
    ("mf_diag_options_free", None, [P]),
    ("mf_diag_options_set", I, [P, S, S, E]),
    ("mf_diagnosis_run", I, [P, P, I, P, ctypes.POINTER(P), E]),
    ("mf_diagnosis_free", None, [P]),
    ("mf_diagnosis_json", P, [P, P]),
    ("mf_diagnosis_text", P, [P]),
    ("mf_diagnosis_figure", P, [P]),
    ("mf_dsc_rates_fit", I, [ctypes.POINTER(P), Z, ctypes.POINTER(P), E]),
    ("mf_dsc_rates_free", None, [P]),
    ("mf_report_dsc_rates_json", P, [P, ctypes.POINTER(S)]),
    ("mf_report_dsc_rates_text", P, [P, ctypes.POINTER(S)]),
]:
    _proto(_n, _r, *_a)


def b(s):
    """A Python string (or path) as C bytes; None stays NULL."""
    if s is None:
        return None
    return os.fsencode(s) if not isinstance(s, bytes) else s


def take_text(p):
    """A malloc'd C string from the library, copied and freed."""
    if not p:
        raise MemoryError("matfit: out of memory")
    try:
        return ctypes.string_at(p).decode("utf-8", "replace")
    finally:
        lib.mf_free(p)


def take_json(doc):
    """A json_t* (a new reference) as Python data, through the library's
    own text (mf_json_text frees the document)."""
    if not doc:
        raise MemoryError("matfit: out of memory")
    return json.loads(take_text(lib.mf_json_text(doc)))


def check(rc, err, path=None):
    """Raises the exception for a failed call (rc != 0)."""
    if rc != 0:
        raise errors.from_code(rc, err.msg.decode("utf-8", "replace"), path)
