#!/usr/bin/env bash
# docs/results.md D: a model (default the shipped one) and interp in the
# drawn-path, unpaired and exact-path protocols on 64 validation clips, the
# walks alone with a drawn path, and the editor's own requests
# (mofa eval-drawn), each JSON written once (rerun to fill in what is missing).
# usage: scripts/study/issue28.sh NAME [MODEL]    -> docs/results/json/issue28-NAME-*.json
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
name="$1"; model="${2:-$root/assets/models/mofa-cpu.mofa}"
out="$root/docs/results/json"
mofa="$root/build/mofa"
export OMP_WAIT_POLICY=PASSIVE
common=(--split val --k 1,3,5,10 --samples 2 --repeats 2 --threads "${THREADS:-2}")
eval_once() {  # TAG WINDOWS ARGS...
  local tag="$1" windows="$2"; shift 2
  [ -f "$out/issue28-$tag.json" ] ||
    "$mofa" eval "${common[@]}" --max-windows "$windows" "$@" --json "$out/issue28-$tag.json" > /dev/null
}
m=(--model "$model")
eval_once "$name-drawn" 64 "${m[@]}" --drawn-path --exact-path --path-fit 0.5
eval_once "$name-drawn-imputed" 64 "${m[@]}" --drawn-path --exact-path
eval_once "$name-exact" 64 "${m[@]}" --exact-path
eval_once "$name-unpaired-exact" 64 "${m[@]}" --unpaired --exact-path
eval_once "$name-walk-drawn" 48 "${m[@]}" --drawn-path --exact-path --path-fit 0.5 --match walk
eval_once "interp-drawn" 64 --baseline interp --drawn-path --exact-path
eval_once "interp-walk-drawn" 48 --baseline interp --drawn-path --exact-path --match walk
for lock in "" "--lock-feet"; do
  f="$out/issue28-$name-editor${lock:+-locked}.json"
  [ -f "$f" ] || "$mofa" eval-drawn --model "$model" --seeds 3 $lock --json "$f" > /dev/null
done
