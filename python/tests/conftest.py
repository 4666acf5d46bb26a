"""Where the tests find the CLI they are held against, the reference batch
and ../shared/ (beside the checkout)."""
import json
import os
import subprocess

import pytest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), os.pardir, os.pardir))
CLI = os.environ.get("MATFIT_CLI", os.path.join(ROOT, "build", "matfit"))
REF = os.path.join(ROOT, "datasets", "cpla-ref")
SHARED = os.environ.get("MATFIT_SHARED", os.path.join(ROOT, os.pardir, "shared"))
REAL = os.path.join(SHARED, "real")


def cli(*args, ok=True):
    """The CLI's stdout (its exit status checked)."""
    p = subprocess.run([CLI] + [str(a) for a in args], capture_output=True, text=True)
    if ok and p.returncode != 0:
        raise AssertionError("matfit %s: exit %d: %s" % (" ".join(map(str, args)),
                                                         p.returncode, p.stderr))
    return p


def cli_json(*args):
    return json.loads(cli(*args, "--json").stdout)


@pytest.fixture(scope="session")
def real():
    """../shared/real/, which CI always has: a test that needs it says so
    plainly when it is absent."""
    if not os.path.isdir(REAL):
        pytest.skip("skipped only because %s is absent (CI always has it)" % REAL)
    return REAL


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
