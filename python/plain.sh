#!/bin/sh
# The package without numpy: python/tests/plain_python.py on the suite's
# interpreter with numpy hidden, and on the user's python3 (PATH) as well
# when that is another interpreter.
set -e
B=$1 PY=$2 PYU=$3 LIB=$4
run() {
    MATFIT_LIBRARY="$LIB" MATFIT_CLI="$B/matfit" PYTHONPATH=python:python/tests \
        PYTHONDONTWRITEBYTECODE=1 "$1" -W ignore::UserWarning python/tests/plain_python.py
}
run "$PY"
a=$(command -v "$PY" 2>/dev/null || true) u=$(command -v "$PYU" 2>/dev/null || true)
if [ -n "$u" ] && [ "$(readlink -f "$a")" != "$(readlink -f "$u")" ]; then
    # the user's interpreter may be any python3 >= 3.9 (requires-python)
    if "$u" -c 'import sys; sys.exit(sys.version_info < (3, 9))'; then run "$u"; fi
fi
