#!/usr/bin/env bash
# A long run's trend between sessions (docs/training.md, runs/big2m): its
# current model.mofa on the train walks with their own path (does it fit its
# own feet?) and on the editor's requests (mofa eval-drawn, 3 seeds), JSON
# named by the step the run is at, so a lost machine loses no figures.
# usage: scripts/study/checkpoint_trend.sh RUN_DIR   -> docs/results/json/trend-RUN-STEP-*.json
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
run="$1"; model="$run/model.mofa"
# The steps the model file was saved at, from its JSON header.
step="$(head -c 65536 "$model" | grep -ao '"samples":[0-9]*,"steps":[0-9]*' | head -n 1 | sed 's/.*"steps"://')"
out="$root/docs/results/json/trend-$(basename "$run")-$step"
mofa="$root/build/mofa"
export OMP_WAIT_POLICY=PASSIVE
[ -f "$out-train-walks.json" ] || "$mofa" eval --model "$model" --split train --match _walk_ --k 1 --exact-path \
  --max-windows 24 --samples 1 --repeats 1 --threads 1 --json "$out-train-walks.json" > /dev/null
[ -f "$out-editor-seeds3.json" ] || "$mofa" eval-drawn --model "$model" --seeds 3 --json "$out-editor-seeds3.json" > /dev/null
echo "$out-*.json"
