#!/usr/bin/env bash
# README command 2: set up, build, run the whole test suite.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/setup.sh"
export OMP_WAIT_POLICY=PASSIVE
cd "${MOFA_BUILD_DIR:-$ROOT/build}"
ctest --output-on-failure -j "${MOFA_JOBS:-$(nproc)}" "$@"
