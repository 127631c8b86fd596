#!/usr/bin/env bash
# Evaluates the study's models (scripts/study/train.sh) and the interp
# baseline on 64 (or 32) validation clips, then builds the tables and plots of
# docs/results.md with `mofa eval-report`. A result already written is kept,
# so the script resumes (after a kill, remove the stale OUT/json/*.claim);
# models not trained yet are skipped. Two instances may run side by side.
#   scripts/study/eval.sh [RUN_DIR (runs/study)] [OUT (docs/results)]
set -euo pipefail
cd "$(dirname "$0")/../.."
RUNS=${1:-runs/study}
OUT=${2:-docs/results}
BIN=${MOFA_BIN:-build/mofa}
ENC=${MOFA_ENCODER:-assets/models/motion-encoder.mofa}
mkdir -p "$OUT/json"
base=(--split val --samples 2 --repeats 2 --seed 0 --encoder "$ENC" --threads 1)

# eval NAME PROTOCOL K MODEL_FLAGS...
run_eval() {
  local name=$1 protocol=$2 k=$3
  shift 3
  local json=$OUT/json/$protocol-$name.json
  [ -f "$json" ] && return 0
  mkdir "$json.claim" 2>/dev/null || return 0  # another instance has it (two may run, one per core)
  # The paired table on 64 clips; the other protocols on 32 of them (the budget).
  local flags=(--max-windows 32)
  case $protocol in
    paired) flags=(--max-windows 64) ;;
    exact | study-exact) flags+=(--exact-path) ;;
    unpaired) flags+=(--unpaired) ;;
  esac
  echo "== $protocol $name"
  # Each run's own table and plots stay in runs/eval; the JSON is what the report reads.
  local work=runs/eval/$protocol-$name
  mkdir -p runs/eval
  if [ -f "$work.json" ] || "$BIN" eval "${base[@]}" --k "$k" "${flags[@]}" "$@" --json "$work.json" >"$work.log" 2>&1; then
    cp "$work.json" "$json"
  else
    echo "failed: $protocol $name (see $work.log)"
  fi
  rmdir "$json.claim"
}
# eval_run NAME PROTOCOL K: a study run's model, when its training is done.
eval_run() {
  if [ -f "$RUNS/$1/done" ]; then run_eval "$1" "$2" "$3" --model "$RUNS/$1/model.mofa"; fi
}

all_k=1,3,5,7,10
some_k=1,5,10
study_k=5  # the budget allows one K for the study rows
run_eval interp paired $all_k --baseline interp
for m in mofa-qadt base mofa-noqadt; do eval_run $m paired $all_k; done
run_eval shipped paired $all_k --model assets/models/mofa-cpu.mofa
run_eval interp exact $some_k --baseline interp
for m in mofa-qadt base; do eval_run $m exact $some_k; done
run_eval shipped exact $some_k --model assets/models/mofa-cpu.mofa
run_eval interp unpaired $some_k --baseline interp
eval_run mofa-qadt unpaired $some_k
run_eval shipped unpaired $some_k --model assets/models/mofa-cpu.mofa
# The study at one K: the trajectory imputed (local motion quality) for every
# run, and as a condition (Traj.err) for the QADT runs.
study=(mofa-qadt base mofa-noqadt mofa-qadt-foot fusion no-cim no-lmrs no-tami)
qadt=(qadt10-dh qadt10-all-hq qadt10-qadt qadt30-dh qadt30-all-hq qadt30-qadt qadt50-dh qadt50-all-hq qadt50-qadt)
for m in "${study[@]}" "${qadt[@]}"; do eval_run $m study-exact $study_k; done
for m in mofa-qadt "${qadt[@]}"; do eval_run $m study $study_k; done
echo "evaluations done"
