#!/usr/bin/python3
"""The same fits as bench/bench.c with the Python stack users would
otherwise use (lmfit and SciPy), from the same starting values; prints one
JSON line per benchmark with the median time and the parameters."""
import json, math, statistics, sys, time

t_import = time.perf_counter()
import numpy as np
import lmfit
from scipy.optimize import least_squares, curve_fit
t_import = time.perf_counter() - t_import

REF = sys.argv[1] if len(sys.argv) > 1 else "datasets/cpla-ref"
TRELOAR = sys.argv[2] if len(sys.argv) > 2 else "../shared/external/treloar"


def timed(label, reps, fn, **extra):
    ts, out = [], None
    for _ in range(reps):
        t0 = time.perf_counter()
        out = fn()
        ts.append(time.perf_counter() - t0)
    rec = {"bench": label, "median_s": statistics.median(ts), "reps": reps}
    rec.update(extra)
    if isinstance(out, dict):
        rec["parameters"] = out
    print(json.dumps(rec), flush=True)
    return out


def read_csv(path):
    meta, rows, header = {}, [], None
    for line in open(path):
        line = line.strip()
        if not line:
            continue
        if line.startswith("#"):
            if "=" in line:
                k, v = line[1:].split("=", 1)
                meta[k.strip()] = v.strip()
            continue
        if header is None:
            header = line.split(",")
            continue
        rows.append([float(x) for x in line.split(",")])
    a = np.array(rows)
    return meta, {h: a[:, i] for i, h in enumerate(header)}


print(json.dumps({"bench": "python_import", "median_s": t_import, "reps": 1}))

# E(T): the log-logistic in log E, lmfit leastsq from matfit's start
et = np.loadtxt("build/bench/et.csv", delimiter=",")
T, E = et[:, 0], et[:, 1]


def loglog(p, T):
    Eg, Er, Tm, s = p
    return Er + (Eg - Er) / (1 + ((T + 273.15) / (Tm + 273.15)) ** s)


def et_fit():
    pars = lmfit.Parameters()
    for n, v in zip(("E_glassy", "E_rubbery", "T_m", "s"), (1e9, 1e7, 55, 50)):
        pars.add(n, value=v)
    r = lmfit.minimize(lambda p: np.log(E) - np.log(loglog([p[k].value for k in p], T)),
                       pars, method="leastsq", xtol=1e-12, ftol=1e-15)
    return {k: r.params[k].value for k in r.params}


timed("et_logistic", 9, et_fit)


def et_curve_fit():
    p, _ = curve_fit(lambda T, a, b, c, d: np.log(loglog([a, b, c, d], T)), T, np.log(E),
                     p0=[1e9, 1e7, 55, 50], method="lm", xtol=1e-12, ftol=1e-15, maxfev=20000)
    return dict(zip(("E_glassy", "E_rubbery", "T_m", "s"), p))


timed("et_logistic_curve_fit", 9, et_curve_fit)

# TMA: the softplus-blended segmented model
tm = np.loadtxt("build/bench/tma.csv", delimiter=",")
Tt, eps = tm[:, 0], tm[:, 1]


def tma_model(T, e0, b1, b2, Tb, w):
    x = T - Tb
    z = np.clip(x / w, -30, 30)
    sp = np.where(x / w > 30, x, w * np.log1p(np.exp(z)))
    return e0 + b1 * x + (b2 - b1) * sp


def tma_fit():
    p, _ = curve_fit(tma_model, Tt, eps, p0=[0.005, 1.5e-4, 4e-4, 52, 1.0], method="lm",
                     xtol=1e-12, ftol=1e-15, maxfev=20000)
    return dict(zip(("eps_break", "cte_below", "cte_above", "T_break", "width"), p))


timed("tma_segmented", 9, tma_fit)

# Ogden N = 2, 3 on Treloar jointly: 20 seeded starts of LM, relative residuals
try:
    data = []
    for f, mode in (("treloar_uniaxial.csv", 0), ("treloar_equibiaxial.csv", 1),
                    ("treloar_planar.csv", 2)):
        _, c = read_csv(f"{TRELOAR}/{f}")
        for l, P in zip(c["stretch"], c["nominal_stress_MPa"]):
            data.append((mode, l, P * 1e6))
    md = np.array([d[0] for d in data]); lam = np.array([d[1] for d in data])
    Pd = np.array([d[2] for d in data])

    def ogden(p, N):
        s = np.zeros_like(lam)
        for i in range(N):
            mu, a = p[2 * i], p[2 * i + 1]
            sec = np.where(md == 1, lam ** (-2 * a - 1),
                           np.where(md == 2, lam ** (-a - 1), lam ** (-a / 2 - 1)))
            s += mu * (lam ** (a - 1) - sec)
        return s

    for N in (2, 3):
        rng = np.random.default_rng(1)

        def ogden_fit():
            best = None
            for _ in range(20):
                x0 = []
                for i in range(N):
                    a = rng.uniform(-8, 8)
                    x0 += [rng.uniform(0.05e6, 1e6) * np.sign(a), a]
                try:
                    r = least_squares(lambda p: (ogden(p, N) - Pd) / Pd, x0, method="lm",
                                      max_nfev=2000)
                except Exception:
                    continue
                if best is None or r.cost < best.cost:
                    best = r
            mu0 = sum(best.x[2 * i] * best.x[2 * i + 1] for i in range(N)) / 2
            return {"relative_rms": math.sqrt(2 * best.cost / len(Pd)), "mu0_Pa": mu0}

        timed(f"ogden{N}_treloar", 3, ogden_fit)
except FileNotFoundError:
    pass

# Joule: Eq. (2) with exact steps, P = I^2 R(T), R(T) linear from V/I
meta, c = read_csv(f"{REF}/joule_50mA_1.csv")
t, I, V, Tm = c["time_s"], c["current_A"], c["voltage_V"], c["temperature_C"]
on = I > 0
k1, k0 = np.polyfit(Tm[on], V[on] / I[on], 1)
L, W, th = (float(meta[k]) * 1e-3 for k in ("length_mm", "width_mm", "thickness_mm"))
m = float(meta["density_kg_m3"]) * L * W * th
A = 2 * (L * W + L * th + W * th)


def joule_sim(C, H, Ta, T0):
    out = np.empty_like(t)
    out[0] = T0
    Tc = T0
    for i in range(len(t) - 1):
        dt = t[i + 1] - t[i]
        a = (I[i] ** 2 * k1 - H) / C
        b = (I[i] ** 2 * k0 + H * Ta) / C
        Ts = -b / a
        Tc = Ts + (Tc - Ts) * math.exp(a * dt)
        out[i + 1] = Tc
    return out


def joule_fit():
    p, _ = curve_fit(lambda tt, C, H, Ta, T0: joule_sim(C, H, Ta, T0), t, Tm,
                     p0=[m * 1500, A * 20, float(meta["ambient_C"]), Tm[0]], method="lm",
                     maxfev=5000)
    return dict(zip(("C", "H", "Ta", "T0"), p))


timed("joule_fit", 5, joule_fit)
