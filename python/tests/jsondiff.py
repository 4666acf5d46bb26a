"""Two JSON documents compared but for what differs run to run (no pytest,
no numpy: the plain-interpreter check uses it too)."""


def differences(a, b, path=""):
    """Where two JSON documents differ: a list of "path: a != b"."""
    if isinstance(a, dict) and isinstance(b, dict):
        out = []
        for k in sorted(set(a) | set(b)):
            out += differences(a.get(k), b.get(k), path + "/" + k)
        return out
    if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        out = []
        for i, (x, y) in enumerate(zip(a, b)):
            out += differences(x, y, "%s/%d" % (path, i))
        return out
    return [] if a == b else ["%s: %r != %r" % (path or "/", a, b)]


def scrub(doc):
    """A document without what differs run to run: the time a parameter
    file or its provenance was written."""
    if isinstance(doc, dict):
        return {k: scrub(v) for k, v in doc.items() if k not in ("created", "time")}
    if isinstance(doc, list):
        return [scrub(v) for v in doc]
    return doc


def same(a, b):
    d = differences(scrub(a), scrub(b))
    assert not d, "documents differ at %d places: %s" % (len(d), "; ".join(d[:8]))
