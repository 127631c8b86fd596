#!/usr/bin/env bash
# Fuzzes every reader for MINUTES each (default 30), one after the other, on
# the build's fuzzers (tests/fuzz). A crash input is copied into
# tests/fuzz/regressions/NAME/, where the ctest smoke runs replay it from then
# on; the line per fuzzer says executions, seconds and crashes.
#   scripts/fuzz.sh [MINUTES] [bvh request project character model]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MOFA_BUILD_DIR:-$ROOT/build}"
MINUTES="${1:-30}"
[[ "$MINUTES" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: MINUTES must be a whole number >= 1" >&2; exit 2; }
shift || true
NAMES=("$@")
[ ${#NAMES[@]} -gt 0 ] || NAMES=(bvh request project character model)
declare -A SEEDS=([bvh]="tests/data/bvh_good tests/data/bvh_bad" [request]="tests/fuzz/seeds/request"
                  [project]="tests/data/editor" [character]="tests/data/characters" [model]="tests/data/models")
declare -A MAXLEN=([bvh]=65536 [request]=65536 [project]=262144 [character]=131072 [model]=65536)
declare -A DICT=([bvh]=bvh.dict [request]=json.dict [project]=json.dict [character]="" [model]="")
# As tests/fuzz/CMakeLists.txt: assimp's FBX reader leaks on broken files (a
# project's character reaches it too).
declare -A LEAKS=([character]=0 [project]=0)
status=0
for name in "${NAMES[@]}"; do
  fuzzer="$BUILD/tests/fuzz/${name}_fuzz"
  cmake --build "$BUILD" --target "${name}_fuzz_clang" >/dev/null 2>&1 || cmake --build "$BUILD" --target "${name}_fuzz" >/dev/null
  [ -x "$fuzzer" ] || { echo "fuzz.sh: $fuzzer not built (clang++ missing?)" >&2; exit 1; }
  corpus="$BUILD/tests/fuzz/${name}_corpus"; mkdir -p "$corpus"
  out="$BUILD/tests/fuzz/${name}-long"; mkdir -p "$out"; rm -f "$out"/crash-* "$out"/leak-* "$out"/timeout-* "$out"/oom-*
  seeds=(); for s in ${SEEDS[$name]}; do seeds+=("$ROOT/$s"); done
  [ -d "$ROOT/tests/fuzz/regressions/$name" ] && seeds+=("$ROOT/tests/fuzz/regressions/$name")
  dict=(); [ -n "${DICT[$name]}" ] && dict=(-dict="$ROOT/tests/fuzz/${DICT[$name]}")
  log="$out/log.txt"
  set +e
  ASAN_OPTIONS="detect_leaks=${LEAKS[$name]:-1}" OMP_WAIT_POLICY=PASSIVE "$fuzzer" -max_total_time=$((MINUTES * 60)) -rss_limit_mb=2048 -timeout=10 \
    -max_len="${MAXLEN[$name]}" "${dict[@]}" -artifact_prefix="$out/" -print_final_stats=1 \
    "$corpus" "${seeds[@]}" > "$log" 2>&1
  set -e
  runs=$(grep -o "stat::number_of_executed_units: [0-9]*" "$log" | awk '{print $2}' | tail -1)
  crashes=$(ls "$out" | grep -cE "^(crash|leak|timeout|oom)-" || true)
  echo "{\"fuzzer\":\"$name\",\"minutes\":$MINUTES,\"executions\":${runs:-0},\"crashes\":$crashes,\"log\":\"$log\"}"
  if [ "$crashes" -gt 0 ]; then
    mkdir -p "$ROOT/tests/fuzz/regressions/$name"
    cp "$out"/crash-* "$out"/leak-* "$out"/timeout-* "$out"/oom-* "$ROOT/tests/fuzz/regressions/$name/" 2>/dev/null || true
    status=1
  fi
done
exit $status
