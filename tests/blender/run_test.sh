#!/bin/sh
# ctest -L blender: the Blender add-on (tools/blender/mofa_blender) headless
# in Blender 3.4, on a .glb of our rig that `mofa export` writes here
# (tests/blender/generate_test.py says what it checks).
#   sh tests/blender/run_test.sh MOFA_BINARY SOURCE_DIR
# Exit 77 (ctest: skipped) with a message where Blender is absent; under CI
# (CI set) that is a failure instead: scripts/setup.sh installs Blender.
mofa="$1"
src="$2"
if [ -z "$mofa" ] || [ -z "$src" ]; then
  echo "usage: sh run_test.sh MOFA_BINARY SOURCE_DIR" >&2
  exit 2
fi
if ! command -v blender >/dev/null 2>&1; then
  case "${CI:-}" in
    ""|false|0) echo "SKIPPED: needs blender (the Debian package, Blender 3.4; scripts/setup.sh installs it)"
                exit 77 ;;
    *) echo "FAILED: needs blender under CI (scripts/setup.sh installs it)"
       exit 1 ;;
  esac
fi
tmp=$(mktemp -d "${TMPDIR:-/tmp}/mofa_blender_test.XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-PASSIVE}"
"$mofa" export --project "$src/tests/data/editor/path.json" --out "$tmp/rig.glb" || exit 1
start=$(date +%s%N)
MOFA_BIN="$mofa" blender -b --factory-startup --python-exit-code 1 \
  --python "$src/tests/blender/generate_test.py" -- "$src" "$tmp/rig.glb"
rc=$?
end=$(date +%s%N)
ms=$(( (end - start) / 1000000 ))
echo "MOFA_TIMING the whole Blender run (start, imports, every generation, the failure cases, quit):" \
  "$((ms / 1000)).$(printf '%03d' $((ms % 1000))) s"
exit "$rc"
