#!/usr/bin/env bash
# README command 1: set up, build and launch the editor (arguments go to
# mofa-editor, e.g. a project or a .bvh to open). With no display it says so
# and how to run headless or under xvfb-run.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$ROOT/scripts/setup.sh"
export OMP_WAIT_POLICY=PASSIVE
exec "${MOFA_BUILD_DIR:-$ROOT/build}/mofa-editor" "$@"
