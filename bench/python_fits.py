#!/usr/bin/python3
"""The same fits as bench/bench.c with the Python stack users would
otherwise use (lmfit and SciPy), from the same starting values; prints one
JSON line per benchmark with the median time and the parameters."""
import json, math, statistics, sys, time

t_import = time.perf_counter()
import numpy as np
np.seterr(all="ignore")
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


def loglog(p, T):
    Eg, Er, Tm, s = p
    return Er + (Eg - Er) / (1 + ((T + 273.15) / (Tm + 273.15)) ** s)


def tma_model(T, e0, b1, b2, Tb, w):
    x = T - Tb
    z = np.clip(x / w, -30, 30)
    sp = np.where(x / w > 30, x, w * np.log1p(np.exp(z)))
    return e0 + b1 * x + (b2 - b1) * sp


def pipeline():
    """The reference batch in one Python process: reading every file, the
    tensile chords, E(T), TMA, resistivity, Ogden (20 starts, N = 1..3),
    the four Joule fits, and a JSON parameter file.  (The DSC analysis,
    which has no counterpart in lmfit or SciPy, is read but not analysed.)"""
    import glob, os
    files = sorted(glob.glob(f"{REF}/**/*.csv", recursive=True))
    data = {f: read_csv(f) for f in files}
    out = {}
    Ts, Es = [], []
    for f, (meta, c) in data.items():
        if meta.get("test") != "tensile":
            continue
        if "strain" in c:
            e, s = c["strain"], c["stress_MPa"] * 1e6
        else:
            e = c["extension_mm"] / float(meta["gauge_length_mm"])
            s = c["force_N"] / (float(meta["width_mm"]) * float(meta["thickness_mm"])) * 1e6
        sel = (e >= 0.0005) & (e <= 0.0025)
        Ts.append(float(meta["temperature_C"]))
        Es.append(np.polyfit(e[sel], s[sel], 1)[0])
    Ts, Es = np.array(Ts), np.array(Es)
    p, _ = curve_fit(lambda T, a, b, c, d: np.log(loglog([a, b, c, d], T)), Ts, np.log(Es),
                     p0=[1e9, 1e7, 55, 50], method="lm", maxfev=20000)
    out["E"] = list(p)
    for f, (meta, c) in data.items():
        t = meta.get("test")
        if t == "tma":
            eps = c["dimension_change_um"] * 1e-3 / float(meta["initial_height_mm"])
            q, _ = curve_fit(tma_model, c["temperature_C"], eps,
                             p0=[0.005, 1.5e-4, 4e-4, 52, 1.0], method="lm", maxfev=20000)
            out["tma"] = list(q)
        elif t == "resistance":
            geo = float(meta["width_mm"]) * float(meta["thickness_mm"]) / float(meta["length_mm"]) * 1e-3
            out["resistivity"] = list(np.polyfit(c["temperature_C"] - 25, c["resistance_ohm"] * geo, 1))
        elif t == "uniaxial":
            lam_, P_ = c["stretch"], c["nominal_stress_MPa"] * 1e6
            rng = np.random.default_rng(1)
            best = None
            for N in (1, 2, 3):
                for _ in range(20):
                    x0 = []
                    for i in range(N):
                        a = rng.uniform(-8, 8)
                        x0 += [rng.uniform(0.05e6, 1e6) * np.sign(a), a]
                    def res(p):
                        s = np.zeros_like(lam_)
                        for i in range(N):
                            s += p[2 * i] * (lam_ ** (p[2 * i + 1] - 1) - lam_ ** (-p[2 * i + 1] / 2 - 1))
                        return (s - P_) / P_
                    try:
                        r = least_squares(res, x0, method="lm", max_nfev=2000)
                    except Exception:
                        continue
                    if best is None or r.cost < best.cost:
                        best = r
            out["silicone"] = list(best.x)
        elif t == "joule":
            tt, I_, V_, T_ = c["time_s"], c["current_A"], c["voltage_V"], c["temperature_C"]
            on_ = I_ > 0
            a1, a0 = np.polyfit(T_[on_], V_[on_] / I_[on_], 1)
            L_, W_, h_ = (float(meta[k]) * 1e-3 for k in ("length_mm", "width_mm", "thickness_mm"))
            m_ = float(meta["density_kg_m3"]) * L_ * W_ * h_
            A_ = 2 * (L_ * W_ + L_ * h_ + W_ * h_)
            def sim(C, H, Ta, T0):
                o = np.empty_like(tt); o[0] = T0; Tc = T0
                for i in range(len(tt) - 1):
                    a = (I_[i] ** 2 * a1 - H) / C; b = (I_[i] ** 2 * a0 + H * Ta) / C
                    Tc = -b / a + (Tc + b / a) * math.exp(a * (tt[i + 1] - tt[i])); o[i + 1] = Tc
                return o
            q, _ = curve_fit(lambda x, C, H, Ta, T0: sim(C, H, Ta, T0), tt, T_,
                             p0=[m_ * 1500, A_ * 20, float(meta["ambient_C"]), T_[0]], method="lm")
            out.setdefault("joule", []).append(list(q))
    os.makedirs("build/bench", exist_ok=True)
    json.dump(out, open("build/bench/python_params.json", "w"))


if len(sys.argv) > 3 and sys.argv[3] == "--pipeline":
    pipeline()
    sys.exit(0)

print(json.dumps({"bench": "python_import", "median_s": t_import, "reps": 1}))

# E(T): the log-logistic in log E, lmfit leastsq from matfit's start
et = np.loadtxt("build/bench/et.csv", delimiter=",")
T, E = et[:, 0], et[:, 1]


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

    def lm20(N, draw):
        """20 Levenberg-Marquardt starts (alpha in U(-8, 8), mu of its sign in
        U(0.05, 1) MPa), 2000 evaluations each, the best kept"""
        best = None
        for _ in range(20):
            x0 = []
            for i in range(N):
                a = draw(-8, 8)
                x0 += [draw(0.05e6, 1e6) * (-1 if a < 0 else 1), a]
            try:
                r = least_squares(lambda p: (ogden(p, N) - Pd) / Pd, x0, method="lm",
                                  max_nfev=2000)
            except Exception:
                continue
            if best is None or r.cost < best.cost:
                best = r
        mu0 = sum(best.x[2 * i] * best.x[2 * i + 1] for i in range(N)) / 2
        return {"relative_rms": math.sqrt(2 * best.cost / len(Pd)), "mu0_Pa": mu0}

    for N in (2, 3):
        rng = np.random.default_rng(1)

        def ogden_fit():
            return lm20(N, rng.uniform)

        timed(f"ogden{N}_treloar", 3, ogden_fit)

    # the same with the starts of matfit's side: one generator (splitmix64)
    class SplitMix:
        def __init__(self):
            self.s = 1
        def uniform(self, a, b):
            M = 0xFFFFFFFFFFFFFFFF
            self.s = (self.s + 0x9E3779B97F4A7C15) & M
            z = self.s
            z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
            z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
            z ^= z >> 31
            return a + (b - a) * (z >> 11) * 2.0 ** -53

    for N in (2, 3):
        def ogden_lm20():
            return lm20(N, SplitMix().uniform)

        timed(f"ogden{N}_treloar_lm20", 3, ogden_lm20)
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
