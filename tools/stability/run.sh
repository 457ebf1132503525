#!/bin/bash
# SPH-HYPDIFF diffusion stability suite (tests.md §6); see tools/stability/README.md.
#   bash tools/stability/run.sh                      # all cases, build/lmp, ~1.5 min on 2 cores
#   bash tools/stability/run.sh --lmp PATH --only "1 ,7"   # other binary / cases by name prefix
# Writes tools/stability/out/results.md (and out/inputs, out/logs, out/dumps); prints the table.
# Exit status 1 if any case FAILs (expected failures count as PASS when detected).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
exec /usr/bin/python3 "$here/stability.py" "$@"
