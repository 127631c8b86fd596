#!/usr/bin/env bash
# The sizing study (issue 16, docs/results.md section 12 "Model size" and
# section B "Base, MoFA and QADT"): three sizes, then base and MoFA without
# QADT at the cpu size, each trained for the same wall time on both cores with
# the shipped recipe, then evaluated at K=5 in both protocols and timed with `mofa bench
# sample`. One step at a time, so no run shares the cores with another or with
# an eval. Each step whose output exists is skipped, so the script resumes.
#   scripts/study/sizes.sh [HOURS (0.5)] [RUNS (runs/sizes)] [OUT (docs/results/json)]
set -euo pipefail
cd "$(dirname "$0")/../.."
HOURS=${1:-0.5}
RUNS=${2:-runs/sizes}
OUT=${3:-docs/results/json}
BIN=${MOFA_BIN:-build/mofa}
export OMP_WAIT_POLICY=PASSIVE
mkdir -p "$RUNS" "$OUT"

# name|train flags over the shipped recipe (the sizes with its low-quality
# pool of degraded copies; base: single stage on high-quality data only, as
# the paper's; mofa-noqadt: MoFA without that pool, today's default)
runs=("0.6m|--lq-degraded on" "2m|--size d_model=192 --lq-degraded on"
  "6m|--size d_model=320,heads=4 --lq-degraded on" "base|--variant base" "mofa-noqadt|")
for entry in "${runs[@]}"; do
  name=${entry%%|*}
  read -ra flags <<< "${entry#*|}"
  dir=$RUNS/$name
  if [ ! -f "$dir/trained" ]; then  # a run cut off resumes from its checkpoint, its hours counted
    if [ -f "$dir/checkpoint.pt" ]; then
      "$BIN" train --out "$dir" --resume --nproc 2 > "$dir/train.log" 2>&1
    else
      mkdir -p "$dir"
      "$BIN" train --out "$dir" --hours "$HOURS" --lr 1e-3 --nproc 2 --bf16 --weights contact=0.1,foot=0.01 \
        --seed 3 --checkpoint-minutes 5 ${flags[@]+"${flags[@]}"} > "$dir/train.log" 2>&1
    fi
    # A slow machine spends the hours before the plan's steps: finish the
    # plan, so every run ends its learning-rate schedule (the log says how long).
    while tail -1 "$dir/train.log" | grep -q '"stopped":"hours budget spent"'; do
      "$BIN" train --out "$dir" --resume --hours 0.05 --nproc 2 >> "$dir/train.log" 2>&1
    done
    touch "$dir/trained"
  fi
  e=("$BIN" eval --split val --max-windows 64 --k 5 --samples 2 --threads 1 --model "$dir/model.mofa")
  [ -f "$OUT/sizes-$name-exact.json" ] ||
    "${e[@]}" --exact-path --repeats 2 --json "$OUT/sizes-$name-exact.json" > "$dir/exact.log" 2>&1 &
  [ -f "$OUT/sizes-$name-cond.json" ] ||
    "${e[@]}" --repeats 2 --json "$OUT/sizes-$name-cond.json" > "$dir/cond.log" 2>&1 &
  wait
  rm -f "$OUT"/sizes-"$name"-*.{png,csv,md}  # mofa eval's plots and tables: the JSON is the record
  [ -f "$OUT/sizes-$name-bench.json" ] ||
    "$BIN" bench sample --model "$dir/model.mofa" --threads 1 | tail -1 > "$OUT/sizes-$name-bench.json"
done
