#!/usr/bin/env bash
# README command 1: set up, build and launch the editor. Until the editor
# lands this runs the command-line tool.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/setup.sh"
export OMP_WAIT_POLICY=PASSIVE
exec "${MOFA_BUILD_DIR:-$ROOT/build}/mofa" --help
