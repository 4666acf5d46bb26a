#!/bin/sh
# Stages the Python package in BUILD/python: its sources, its version (the
# library's) and the shared library itself (not a link: the package
# carries it), ready for pip.
set -e
B=$1 V=$2
rm -rf "$B/python"
mkdir -p "$B/python/matfit"
cp python/pyproject.toml python/setup.py "$B/python/"
cp python/matfit/*.py python/matfit/py.typed "$B/python/matfit/"
cp docs/tolerances.json "$B/python/matfit/"  # matfit.check's default
printf '%s\n' "$V" > "$B/python/VERSION"
cp -L "$B/libmatfit.so.${V%%.*}" "$B/python/matfit/libmatfit.so.0"
