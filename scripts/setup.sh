#!/usr/bin/env bash
# Shared by the README's two commands: installs the Debian packages the build
# needs (only what is missing), unpacks the mocap corpus into data/ (checked
# against its sha256, only when needed) and builds. Safe to run again.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SHARED="${MOFA_SHARED:-$ROOT/../shared}"
BUILD="${MOFA_BUILD_DIR:-$ROOT/build}"
JOBS="${MOFA_JOBS:-$(nproc)}"

# Our binaries use OpenMP (LibTorch, OpenBLAS); idle worker threads must sleep,
# not spin, or they steal the cores the UI and the other threads need. libgomp
# reads this once at start-up, so it must be in the environment beforehand.
export OMP_WAIT_POLICY=PASSIVE

PACKAGES=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  clang libclang-rt-14-dev
  libtorch-dev libgloo-dev libopenblas0-openmp
  libglm-dev nlohmann-json3-dev libgtest-dev libgmock-dev libassimp-dev
  zstd
  libglfw3-dev libimgui-dev libosmesa6-dev libstb-dev libtinygltf-dev
  xvfb xauth xdotool
  blender python3-numpy
)
# npm for the glTF validator below. Only where no npm is on the PATH: a nodejs
# from outside Debian (NodeSource's, on our machine image) bundles its own and
# conflicts with Debian's npm package ("held broken packages").
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}" ${MOFA_EXTRA_PACKAGES:-}; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The corpus. The marker records the archive's checksum, so a changed archive
# is unpacked again and an interrupted unpack (no marker) is redone.
ARCHIVE="$SHARED/data/bandai-namco-motion.tar.zst"
MARKER="$ROOT/data/.unpacked"
if [ -f "$ARCHIVE" ]; then
  want="$(cut -d' ' -f1 "$ARCHIVE.sha256")"
  if [ "$(cat "$MARKER" 2>/dev/null)" != "$want" ]; then
    got="$(sha256sum "$ARCHIVE" | cut -d' ' -f1)"
    if [ "$got" != "$want" ]; then
      echo "setup: $ARCHIVE: sha256 $got does not match $ARCHIVE.sha256 ($want)" >&2
      exit 1
    fi
    echo "setup: unpacking the corpus into data/"
    rm -rf "$ROOT/data/bandai-namco-motion" "$MARKER"
    mkdir -p "$ROOT/data"
    zstd -q -d --long=27 -c "$ARCHIVE" | tar -x -C "$ROOT/data"
    echo "$want" > "$MARKER"
  fi
else
  echo "setup: $ARCHIVE not found; corpus tests will be skipped" >&2
fi

# The Khronos glTF-Validator for the export tests (npm, from Debian above).
# Without a network the tests that need it say so and skip, except under CI
# (CI set), where a missing tool fails them.
VALIDATOR="$ROOT/tools/node/node_modules/gltf-validator"
if [ ! -d "$VALIDATOR" ]; then
  if command -v npm >/dev/null 2>&1; then
    mkdir -p "$ROOT/tools/node"
    npm install --prefix "$ROOT/tools/node" --no-audit --no-fund --silent gltf-validator@2.0.0-dev.3.10 >/dev/null 2>&1 \
      || echo "setup: npm could not install gltf-validator; the validator tests will be skipped" >&2
  else
    echo "setup: npm not found; the glTF validator tests will be skipped" >&2
  fi
fi

GENERATOR=()
[ -f "$BUILD/CMakeCache.txt" ] || GENERATOR=(-G Ninja)
cmake -S "$ROOT" -B "$BUILD" "${GENERATOR[@]}" -DCMAKE_BUILD_TYPE=Release ${MOFA_CMAKE_ARGS:-} >/dev/null
cmake --build "$BUILD" -j "$JOBS"
