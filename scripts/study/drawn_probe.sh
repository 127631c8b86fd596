#!/usr/bin/env bash
# Compares models on what issue 28 asks (docs/results.md, "Drawn paths"): the
# walks of the validation side with a drawn path (as a condition, imputed,
# fitted), the runs, and the captured-path protocol the old goals hold.
# usage: scripts/study/drawn_probe.sh OUT_DIR MODEL [MODEL ...]   (JSON per model and protocol)
set -euo pipefail
out="$1"; shift
mkdir -p "$out"
export OMP_WAIT_POLICY=PASSIVE
mofa="$(dirname "$0")/../../build/mofa"
common=(--split val --k 3 --samples 1 --repeats 1 --threads 2)
for model in "$@"; do
  name="$(basename "$(dirname "$model")")-$(basename "$model" .mofa)"
  run() { local tag="$1"; shift; [ -f "$out/$name-$tag.json" ] || "$mofa" eval --model "$model" "${common[@]}" "$@" --json "$out/$name-$tag.json" > /dev/null; }
  run walk-drawn-cond --match walk --max-windows 48 --drawn-path
  run walk-drawn-exact --match walk --max-windows 48 --drawn-path --exact-path
  run walk-drawn-fit --match walk --max-windows 48 --drawn-path --exact-path --path-fit 0.5
  run run-drawn-cond --match run --max-windows 24 --drawn-path
  run all-exact --max-windows 64 --exact-path
done
# One table, each row named by its file (model-protocol).
names="$(for f in "$out"/*.json; do basename "$f" .json; done | paste -sd,)"
"$mofa" eval-report --out "$out/table" --k 3 --name "$names" "$out"/*.json
