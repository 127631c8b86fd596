#!/usr/bin/env bash
# The evaluation study's training runs (docs/results.md): every model gets the
# same budget (STEPS steps of batch 64, one thread, seed 0, lr 1e-3). Runs are
# taken in order by however many workers are started (`train.sh` twice for
# two cores); a claimed run is skipped by the others, a killed one resumes.
#   scripts/study/train.sh [RUN_DIR (runs/study)]
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-runs/study}
STEPS=${STEPS:-400}
BIN=${MOFA_BIN:-build/mofa}
mkdir -p "$OUT"
common=(--steps "$STEPS" --lr 1e-3 --threads 1 --seed 0 --val-windows 64 --checkpoint-minutes 3)
# name | flags. Order is priority: the main table first, then the QADT study.
runs=(
  "mofa-qadt|"
  "base|--variant base --lq-degraded off"
  "mofa-noqadt|--lq-degraded off"
  "mofa-qadt-foot|--weights foot=1"
  "qadt30-dh|--lq-degraded off --dl-share 0.3 --dl-mode drop"
  "qadt30-all-hq|--lq-degraded off --dl-share 0.3 --dl-mode high"
  "qadt30-qadt|--lq-degraded off --dl-share 0.3 --dl-mode low --lq-ratio 0.3"
  "fusion|--variant fusion"
  "no-cim|--variant no-cim"
  "no-lmrs|--variant no-lmrs"
  "no-tami|--variant no-tami"
  "qadt10-dh|--lq-degraded off --dl-share 0.1 --dl-mode drop"
  "qadt10-all-hq|--lq-degraded off --dl-share 0.1 --dl-mode high"
  "qadt10-qadt|--lq-degraded off --dl-share 0.1 --dl-mode low --lq-ratio 0.1"
  "qadt50-dh|--lq-degraded off --dl-share 0.5 --dl-mode drop"
  "qadt50-all-hq|--lq-degraded off --dl-share 0.5 --dl-mode high"
  "qadt50-qadt|--lq-degraded off --dl-share 0.5 --dl-mode low --lq-ratio 0.5"
)
for entry in "${runs[@]}"; do
  name=${entry%%|*}
  flags=${entry#*|}
  dir=$OUT/$name
  [ -f "$dir/done" ] && continue
  mkdir "$OUT/$name.claim" 2>/dev/null || continue  # another worker has it
  trap 'rmdir "$OUT/$name.claim" 2>/dev/null' EXIT
  # A private copy of the binary: a rebuild during the study cannot swap it mid-run.
  bin=$OUT/$name.bin
  cp "$BIN" "$bin"
  if [ -f "$dir/checkpoint.pt" ]; then
    "$bin" train --out "$dir" --resume >>"$dir.log" 2>&1
  else
    # shellcheck disable=SC2086
    "$bin" train --out "$dir" "${common[@]}" $flags >>"$dir.log" 2>&1
  fi && touch "$dir/done"
  rm -f "$bin"
  rmdir "$OUT/$name.claim"
  trap - EXIT
done
