"""A filament batch end to end: matfit.batch(folder)."""
import ctypes
import os
import tempfile

from . import _lib, options as _opt
from ._doc import Document
from ._lib import lib
from .dataset import ReadConfig
from .params import ParamSet


class Batch(Document):
    """.params (the ParamSet the run built; .save(path) writes params.json
    byte for byte), .ok, .jobs (each fit kind: ran, ok, status, message,
    files), .diagnoses, .out (the folder written), .material (the run's),
    .report_written and .report_message (report=True), .to_dict()."""

    def __init__(self, doc, params, out, material=None):
        self._doc = doc
        self.material = material
        self.params = params
        self.out = out
        self.ok = doc["ok"]
        self.jobs = doc["jobs"]
        self.diagnoses = doc["diagnoses"]
        self.params_path = doc["params_path"] or None
        self.report_written = doc["report_written"]
        self.report_message = doc["report_message"] or None

    def save(self, path):
        if self.params is None:
            raise _lib.errors.InputError("batch: no parameter file was built")
        self.params.save(path)

    def __repr__(self):
        return "<matfit.Batch %s: %s, %d quantities>" % (
            self.out, "ok" if self.ok else "with failures",
            len(self.params) if self.params is not None else 0)

    def _repr_html_(self):
        from . import svg
        jobs = "".join("<tr><td>%s</td><td>%s</td><td>%s</td></tr>"
                       % (svg.esc(j["kind"]), "ok" if j["ok"] else
                          ("-" if not j["ran"] else "failed"), svg.esc(j["message"]))
                       for j in self.jobs)
        return ("<div><table><tr><th>fit</th><th>status</th><th></th></tr>%s</table>%s</div>"
                % (jobs, self.params._repr_html_() if self.params is not None else ""))


def batch(folder, out=None, material=None, batch=None, filler_fraction=None, only=None,
          reports=False, json=False, diagnose=True, actuator=True, report=False, png=False,
          threads=0, read=None, strict=False, follow_links=False):
    """Fits every raw file under folder (each fit kind, DSC's Tg handed to
    the modulus, the parameter file written once), then, as asked, the
    diagnosis of the Joule recordings and the actuator model; out= the
    output folder (a temporary one when None: the parameter file is in
    .params either way); report=True writes OUT/report.html as well (png=True: the figures as PNG
    too); a report that could not be written is in .report_message and
    makes .ok False.
    filler_fraction=None takes each DSC file's filler_fraction metadata
    (else 0, said); strict=True fails a fit that warns; follow_links=True
    follows a symbolic link that leaves the folder (by default left out).
    Per-fit failures are in .jobs (and .ok False); the call raises only
    when the batch cannot run at all.  A folder of several materials is
    never pooled: it gives a list of Batch, one per material (.material),
    each written into OUT/<material>/ as matfit batch does; only= runs one
    of them."""
    folder = os.fspath(folder)
    tmp = None
    if out is None:
        tmp = tempfile.TemporaryDirectory(prefix="matfit-batch-")
        out = tmp.name
    out = os.fspath(out)
    os.makedirs(out, exist_ok=True)
    cfg = ReadConfig(**(read or {}))
    err = _lib.Error()
    files = ctypes.c_void_p()
    follow = 1 if follow_links else 0  # MF_BATCH_FOLLOW_LINKS
    _lib.check(lib.mf_batch_discover(_lib.b(folder), _lib.b(out), None, cfg.opts, follow,
                                     ctypes.byref(files), ctypes.byref(err)), err, folder)
    o = lib.mf_batch_options_alloc()
    runs = ctypes.c_void_p()
    base = os.path.basename(os.path.normpath(folder))
    keep = {"out": out, "material": material, "batch": batch or base, "only": only}
    kept = []
    results = []
    try:
        for k, v in keep.items():
            if v is not None:
                bv = _lib.b(v)
                kept.append(bv)
                _lib.check(lib.mf_batch_options_set(o, k.encode(), bv, ctypes.byref(err)), err)
        for k, v in (("filler-fraction", filler_fraction), ("threads", threads),
                     ("reports", reports), ("json", json), ("diagnose", diagnose),
                     ("actuator", actuator), ("strict", strict), ("report", report),
                     ("png", png)):
            if v is None:
                continue
            _lib.check(lib.mf_batch_options_set(o, k.encode(), _lib.b(_opt.text(v)),
                                                ctypes.byref(err)), err)
        lib.mf_batch_options_set_read(o, cfg.opts)
        # the library splits the folder by material (mf_batch_run_materials)
        rc = lib.mf_batch_run_materials(files, o, ctypes.byref(runs), ctypes.byref(err))
        if not runs:
            _lib.check(rc or 3, err, folder)
        for i in range(lib.mf_batch_runs_count(runs)):
            mat = lib.mf_batch_runs_material(runs, i).decode("utf-8", "replace")
            rout = lib.mf_batch_runs_out(runs, i).decode("utf-8", "replace")
            r = lib.mf_batch_runs_result(runs, i)
            if not r:
                raise _lib.errors.from_code(lib.mf_batch_runs_rc(runs, i),
                                            lib.mf_batch_runs_message(runs, i).decode(
                                                "utf-8", "replace"), rout)
            doc = _lib.take_json(lib.mf_batch_result_json(r))
            P = lib.mf_batch_result_params(r)
            params = ParamSet._parse(_lib.take_text(lib.mf_params_dumps(P))) if P else None
            res = Batch(doc, params, None if tmp else rout, mat)
            res._tmp = tmp
            results.append(res)
    finally:
        if runs:
            lib.mf_batch_runs_free(runs)
        lib.mf_batch_options_free(o)
        lib.mf_batch_files_free(files)
    return results[0] if len(results) == 1 else results

