"""Mints a series of lots for tests/archive.sh from one parameter file:
lot k's inputs get hashes of their own (so each is a lot of its own), its
metadata a date, an operator and a lot name, and its Tg a draw from the
process (centre 57 degC, between-lot sd 0.3) with a step of STEP degC from
lot STEP_AT on.  Usage: archive_lots.py BASE.json OUTDIR N STEP_AT STEP SEED"""
import hashlib
import json
import random
import sys

base, out, n, step_at, step, seed = sys.argv[1:7]
random.seed(int(seed))
src = json.load(open(base))
for k in range(int(n)):
    p = json.loads(json.dumps(src))
    p["batch"] = "lot%02d" % k
    day = "2026-%02d-%02d" % (1 + k // 28, 1 + k % 28)
    for q in p["quantities"].values():
        for f in q.get("provenance", {}).get("files", []):
            f["sha256"] = hashlib.sha256(("%s %s %d" % (f["path"], seed, k)).encode()).hexdigest()
            f["metadata"].update({"date": day, "operator": "op%d" % (k % 3), "lot": "L%02d" % k})
    # every other quantity scatters too: a scalar, and each parameter of
    # a function, by twice its stderr
    for name, q in p["quantities"].items():
        if isinstance(q.get("stderr"), float):
            q["value"] += random.gauss(0, 2 * q["stderr"])
        for pv in q.get("function", {}).get("parameters", {}).values():
            if isinstance(pv.get("stderr"), float):
                pv["value"] += random.gauss(0, 2 * pv["stderr"])
    tg = 57 + random.gauss(0, 0.3) + (float(step) if k >= int(step_at) else 0)
    p["quantities"]["tg_dsc"]["value"] = tg
    p["quantities"]["tg_dsc"]["stderr"] = 0.05
    json.dump(p, open("%s/p%02d.json" % (out, k), "w"), indent=1)
