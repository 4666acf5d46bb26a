"""Figures and tables for a notebook: a figure document of the library
(data, fitted curve, residuals) drawn as SVG, and the lmfit-style table of
parameters.  Drawing only: every number comes from the library."""
import html
import math

W, H_TOP, H_RES, ML, MR, MT, MB = 640, 300, 120, 70, 150, 28, 40
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf"]


def esc(s):
    return html.escape(str(s), quote=True)


def _finite(vals):
    return [v for v in vals if v is not None and math.isfinite(v)]


def _ticks(lo, hi, n=5):
    if not (hi > lo):
        hi = lo + 1
    step = 10 ** math.floor(math.log10((hi - lo) / n))
    for m in (1, 2, 5, 10):
        if (hi - lo) / (step * m) <= n:
            step *= m
            break
    t = math.ceil(lo / step) * step
    out = []
    while t <= hi + 1e-9 * step:
        out.append(t)
        t += step
    return out


def _pane(series, x0, x1, top, height, ylabel, xlabel, ylog, legend):
    ys = []
    for s in series:
        ys += _finite(s["y"]) + _finite(s.get("y2", []))
    if ylog:
        ys = [math.log10(v) for v in ys if v > 0]
    if not ys:
        return ""
    y0, y1 = min(ys), max(ys)
    if y1 == y0:
        y0, y1 = y0 - 1, y1 + 1
    pad = 0.05 * (y1 - y0)
    y0, y1 = y0 - pad, y1 + pad
    pw = W - ML - MR

    def X(v):
        return ML + (v - x0) / (x1 - x0) * pw

    def Y(v):
        if ylog:
            v = math.log10(v) if v and v > 0 else None
        return None if v is None else top + height - (v - y0) / (y1 - y0) * height

    out = ['<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#888"/>'
           % (ML, top, pw, height)]
    for t in _ticks(y0, y1, 4):
        yy = top + height - (t - y0) / (y1 - y0) * height
        lab = ("%.3g" % (10 ** t)) if ylog else ("%.4g" % t)
        out.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#eee"/>'
                   '<text x="%d" y="%.1f" font-size="10" text-anchor="end">%s</text>'
                   % (ML, ML + pw, yy, yy, ML - 4, yy + 3, lab))
    for t in _ticks(x0, x1, 6):
        xx = X(t)
        out.append('<line x1="%.1f" x2="%.1f" y1="%d" y2="%d" stroke="#eee"/>'
                   % (xx, xx, top, top + height))
        if xlabel is not None:
            out.append('<text x="%.1f" y="%d" font-size="10" text-anchor="middle">%.4g</text>'
                       % (xx, top + height + 12, t))
    for i, s in enumerate(series):
        c = COLOURS[i % len(COLOURS)]
        pts = [(X(x), Y(y)) for x, y in zip(s["x"], s["y"])
               if x is not None and y is not None and math.isfinite(x) and math.isfinite(y)]
        pts = [(a, b) for a, b in pts if b is not None]
        if s.get("kind") == "band":
            # an interval's two edges, the area between them shaded
            lo = [(X(x), Y(y)) for x, y in zip(s["x"], s["y"]) if y is not None]
            hi = [(X(x), Y(y)) for x, y in zip(s["x"], s["y2"]) if y is not None]
            pts = " ".join("%.1f,%.1f" % p for p in lo + hi[::-1] if p[1] is not None)
            out.append('<polygon points="%s" fill="%s" opacity="0.2" stroke="none"/>'
                       % (pts, COLOURS[(i - 1) % len(COLOURS)]))
        elif s.get("kind") == "points":
            out += ['<circle cx="%.1f" cy="%.1f" r="1.3" fill="%s"/>' % (a, b_, c)
                    for a, b_ in pts]
        else:
            # a gap (null) breaks the line
            segs, cur = [], []
            for x, y in zip(s["x"], s["y"]):
                yy = Y(y) if y is not None and x is not None else None
                if yy is None:
                    if cur:
                        segs.append(cur)
                    cur = []
                else:
                    cur.append("%.1f,%.1f" % (X(x), yy))
            if cur:
                segs.append(cur)
            out += ['<polyline fill="none" stroke="%s" stroke-width="1.6" points="%s"/>'
                    % (c, " ".join(sg)) for sg in segs]
        if legend:
            if s.get("kind") == "band":
                c = COLOURS[(i - 1) % len(COLOURS)]  # its line's colour
            ly = top + 12 + 14 * i
            out.append('<rect x="%d" y="%d" width="10" height="3" fill="%s"/>'
                       '<text x="%d" y="%d" font-size="10">%s</text>'
                       % (W - MR + 8, ly - 3, c, W - MR + 22, ly, esc(s["name"])))
    out.append('<text x="14" y="%d" font-size="11" transform="rotate(-90 14 %d)" '
               'text-anchor="middle">%s</text>' % (top + height / 2, top + height / 2,
                                                   esc(ylabel)))
    return "".join(out)


def figure(doc):
    """An SVG of a figure document (mf_fitset_figure, mf_diagnosis_figure)."""
    if not doc:
        return ""
    xs = []
    series = doc.get("series", [])
    res = doc.get("residual", {}).get("series", [])
    for s in series + res:
        xs += _finite(s["x"])
    if not xs:
        return ""
    x0, x1 = min(xs), max(xs)
    if x1 == x0:
        x1 = x0 + 1
    hres = H_RES if res else 0
    h = MT + H_TOP + (hres + 20 if res else 0) + MB
    body = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" '
            'font-family="sans-serif">' % (W, h),
            '<text x="%d" y="16" font-size="12" font-weight="bold">%s</text>'
            % (ML, esc(doc.get("title", "")))]
    for a, bnd in doc.get("regions", []):
        pw = W - ML - MR
        xa, xb = ML + (a - x0) / (x1 - x0) * pw, ML + (bnd - x0) / (x1 - x0) * pw
        body.append('<rect x="%.1f" y="%d" width="%.1f" height="%d" fill="orange" '
                    'opacity="0.2"/>' % (xa, MT, max(xb - xa, 1), H_TOP))
    body.append(_pane(series, x0, x1, MT, H_TOP, doc["y"]["label"],
                      None if res else doc["x"]["label"], doc["y"].get("log"), True))
    if res:
        body.append(_pane(res, x0, x1, MT + H_TOP + 20, H_RES,
                          doc["residual"].get("label", ""), doc["x"]["label"], False, False))
    body.append('<text x="%d" y="%d" font-size="11" text-anchor="middle">%s</text>'
                % (ML + (W - ML - MR) / 2, h - 8, esc(doc["x"]["label"])))
    body.append("</svg>")
    return "".join(body)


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
