"""Where the tests find the CLI they are held against, the reference batch
and ../shared/ (beside the checkout)."""
import json
import os
import subprocess

import pytest

from jsondiff import differences, same, scrub  # noqa: F401 (the tests' helpers)

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), os.pardir, os.pardir))
CLI = os.environ.get("MATFIT_CLI", os.path.join(ROOT, "build", "matfit"))
REF = os.path.join(ROOT, "datasets", "cpla-ref")
SHARED = os.environ.get("MATFIT_SHARED", os.path.join(ROOT, os.pardir, "shared"))
REAL = os.path.join(SHARED, "real")
# The files' provenance times from one clock reading (the library honours
# SOURCE_DATE_EPOCH): the tests that compare the package's parameter file
# with the CLI's byte for byte run them in different seconds
os.environ.setdefault("SOURCE_DATE_EPOCH", "1798761600")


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
