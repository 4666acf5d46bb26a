"""The Python package's cost over the C library: the same fit of a
1000-point recording through matfit.<kind>(path) and matfit.<kind>(arrays)
as `bench api` times in C (the calls the package makes, without Python).
Prints JSON lines; the overhead is the difference of the medians."""
import json
import os
import statistics
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), os.pardir, "python"))
import matfit  # noqa: E402

if sys.argv[1] == "make":
    # a resistance sweep of 1000 points, heating then cooling (the
    # cheapest fit: what is timed is the package, not the fit)
    import numpy as np
    rng = np.random.default_rng(1000)
    T = np.concatenate([np.linspace(23, 55, 500), np.linspace(55, 23, 500)])
    R = (0.5 + 0.0022 * (T - 25)) * 10 / (10 * 2) * 1e3 + rng.normal(0, 0.5, T.size)
    with open(sys.argv[2], "w") as f:
        f.write("# test = resistance\n# length_mm = 10\n# width_mm = 10\n# thickness_mm = 2\n"
                "time_s,temperature_C,resistance_ohm\n")
        for i, (t, r) in enumerate(zip(T, R)):
            f.write("%d,%.4f,%.6f\n" % (i, t, r))
    sys.exit(0)

path, kind = sys.argv[1], sys.argv[2]
fit = getattr(matfit, kind)
ds = matfit.read(path)
cols, meta = ds.columns, ds.metadata


def median_time(call, reps=51):
    for _ in range(5):
        call()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        call()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts)


for label, call in (("path", lambda: fit(path)), ("arrays", lambda: fit(cols, meta=meta))):
    print(json.dumps({"bench": "api_%s_py_%s" % (kind, label), "median_s": median_time(call),
                      "rows": ds.rows}))
