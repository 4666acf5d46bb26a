#!/bin/sh
# make demo: the main job on the bundled reference batch.
M=${1:-build/matfit}
set -e
echo "== matfit $($M --version | cut -d' ' -f2): the reference CPLA batch (datasets/cpla-ref)"
$M info datasets/cpla-ref/*.csv
