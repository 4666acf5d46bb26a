#!/usr/bin/python3
"""One large recording fitted as a notebook would: numpy's loadtxt, then
SciPy's curve_fit / least_squares or numpy's polyfit on the same model
matfit fits (the notebook's answer only: no branches, model comparison or
lack-of-fit test).  `python_rows.py KIND FILE` fits once; `python_rows.py
read FILE` only reads.  Prints the answer as one JSON line; bench/run.sh
times the whole process beside `matfit KIND FILE`."""
import json, math, sys

import numpy as np

np.seterr(all="ignore")
kind, path = sys.argv[1], sys.argv[2]


def load(path):
    """The metadata lines, then loadtxt past the header row (as a user
    reads a contract file: the '#' lines and the header skipped)."""
    meta, skip = {}, 0
    with open(path) as fh:
        for line in fh:
            skip += 1
            if line.startswith("#"):
                if "=" in line:
                    k, v = line[1:].split("=", 1)
                    meta[k.strip()] = v.strip()
                continue
            header = line.strip().split(",")
            break
    a = np.loadtxt(path, delimiter=",", skiprows=skip)
    return meta, {h: a[:, i] for i, h in enumerate(header)}


meta, c = load(path)
out = {"rows": len(next(iter(c.values())))}
if kind == "read":
    pass
elif kind == "resistivity":
    # rho(T) = rho25 (1 + alpha (T - 25)): a straight line in T
    geo = float(meta["width_mm"]) * float(meta["thickness_mm"]) / float(meta["length_mm"]) * 1e-3
    slope, rho25 = np.polyfit(c["temperature_C"] - 25, c["resistance_ohm"] * geo, 1)
    out.update(rho25=rho25, slope=slope)
elif kind == "tensile":
    # the chord modulus between 0.05 % and 0.25 % strain (ISO 527-1)
    e, s = c["strain"], c["stress_MPa"]
    sel = (e >= 0.0005) & (e <= 0.0025)
    out["E_MPa"] = np.polyfit(e[sel], s[sel], 1)[0]
else:
    from scipy.optimize import curve_fit, least_squares
    if kind == "tma":
        # two lines joined smoothly at Tb (softplus), five starts of Tb
        def model(T, e0, b1, b2, Tb, w):
            x = T - Tb
            z = np.clip(x / w, -30, 30)
            sp = np.where(x / w > 30, x, w * np.log1p(np.exp(z)))
            return e0 + b1 * x + (b2 - b1) * sp
        T = c["temperature_C"]
        eps = c["dimension_change_um"] * 1e-3 / float(meta["initial_height_mm"])
        best = None
        for Tb in np.linspace(T.min() + 0.2 * np.ptp(T), T.max() - 0.2 * np.ptp(T), 5):
            try:
                p, _ = curve_fit(model, T, eps, p0=[np.interp(Tb, T, eps), 1e-4, 3e-4, Tb, 1.0],
                                 method="lm", maxfev=5000)
            except RuntimeError:
                continue
            r = float(np.sum((model(T, *p) - eps) ** 2))
            if best is None or r < best[0]:
                best = (r, p)
        out.update(alpha_glass=best[1][1], alpha_rubber=best[1][2], Tb=best[1][3])
    elif kind == "dsc":
        # the glass step: a line and a logistic step, in a window about Tg
        T, q = c["temperature_C"], c["heat_flow_mW"]
        sel = (T > 40) & (T < 80)
        def model(T, a, b, h, Tg, w):
            return a + b * (T - 60) + h / (1 + np.exp(-(T - Tg) / w))
        p, _ = curve_fit(model, T[sel], q[sel], p0=[q[sel][0], 0, -0.5, 60, 2], method="lm",
                         maxfev=5000)
        out["Tg_C"] = p[3]
    elif kind == "joule":
        # the heating's rise to its plateau: an exponential of time
        t, I, T = c["time_s"], c["current_A"], c["temperature_C"]
        on = I > 0
        t0 = t[on][0]
        def model(t, Ta, dT, tau):
            return Ta + dT * (1 - np.exp(-(t - t0) / tau))
        p, _ = curve_fit(model, t[on], T[on], p0=[T[0], T[on][-1] - T[0], 20], method="lm",
                         maxfev=5000)
        out.update(dT=p[1], tau_s=p[2])
    elif kind == "ogden":
        # a two-term Ogden model, relative residuals, two starts
        lam, P = c["stretch"], c["nominal_stress_MPa"]
        keep = lam > 1.0005
        lam, P = lam[keep], P[keep]
        def res(p):
            s = p[0] * (lam ** (p[1] - 1) - lam ** (-p[1] / 2 - 1)) + \
                p[2] * (lam ** (p[3] - 1) - lam ** (-p[3] / 2 - 1))
            return (s - P) / P
        best = None
        for x0 in ([0.1, 2, -0.01, -2], [0.05, 4, 0.05, -2]):
            try:
                r = least_squares(res, x0, method="lm", max_nfev=2000)
            except Exception:
                continue
            if best is None or r.cost < best.cost:
                best = r
        out["relative_rms"] = math.sqrt(2 * best.cost / len(P))
print(json.dumps({k: float(v) for k, v in out.items()}))
