"""Figures and tables for a notebook: a figure document of the library
(data, fitted curve, residuals) drawn as SVG by the library
(mf_svg_figure_text, the drawing `matfit predict --figure` and the batch's
report make), and the lmfit-style table of parameters.  Every number
comes from the library."""
import ctypes
import html
import json

from . import _lib
from ._lib import lib


def esc(s):
    return html.escape(str(s), quote=True)


def figure(doc):
    """An SVG of a figure document (mf_fitset_figure, mf_diagnosis_figure,
    mf_predict_figure): drawn by gnuplot as the report and `--figure` draw
    it (one look) where gnuplot is installed, else by the library's own
    in-process renderer; "" for none."""
    if not doc:
        return ""
    text = json.dumps(doc).encode()
    err = _lib.Error()
    p = lib.mf_gnuplot_figure_text(text, ctypes.byref(err))
    if not p:  # no gnuplot here: the library draws it itself
        p = lib.mf_svg_figure_text(text)
    return _lib.take_text(p)


def params_table(params):
    """The lmfit-style table: name, value, standard error (and %), unit."""
    rows = []
    for p in params:
        if p.is_function:
            for n, q in (p.parameters or {}).items():
                v, se = q.get("value"), q.get("stderr")
                rows.append((p.name + "." + n, v, se, q.get("unit", "")))
        else:
            rows.append((p.name, p.value, p.stderr, p.unit))
    out = ['<table><tr><th>name</th><th>value</th><th>standard error</th>'
           '<th>relative error</th><th>unit</th></tr>']
    for n, v, se, u in rows:
        rel = "(%.2f%%)" % (100 * abs(se / v)) if se is not None and v else ""
        out.append("<tr><td>%s</td><td>%.6g</td><td>%s</td><td>%s</td><td>%s</td></tr>"
                   % (esc(n), v, "null" if se is None else "%.4g" % se, rel, esc(u)))
    out.append("</table>")
    return "".join(out)


def warnings_list(ws):
    if not ws:
        return ""
    return "<ul>%s</ul>" % "".join("<li><b>%s</b>: %s</li>" % (esc(w.get("severity", "")),
                                                            esc(w.get("message", "")))
                                   for w in ws)
