#!/usr/bin/env bash
# The tables and plots of docs/results.md from scripts/study/eval.sh's JSON
# (docs/results/json). Results not there yet are left out of their table.
#   scripts/study/report.sh [OUT (docs/results)]
set -euo pipefail
cd "$(dirname "$0")/../.."
OUT=${1:-docs/results}
BIN=${MOFA_BIN:-build/mofa}
J=$OUT/json

# table STEM K|all "label=protocol-name" ...
table() {
  local stem=$1 k=$2
  shift 2
  local names=() files=()
  for entry in "$@"; do
    local file=$J/${entry#*=}.json
    [ -f "$file" ] || continue
    names+=("${entry%%=*}")
    files+=("$file")
  done
  [ ${#files[@]} -gt 0 ] || return 0
  local kflag=()
  [ "$k" = all ] || kflag=(--k "$k")
  (IFS=,; "$BIN" eval-report --out "$OUT/$stem" --name "${names[*]}" "${kflag[@]}" "${files[@]}") >/dev/null
  [ "$k" = all ] || rm -f "$OUT/$stem"-*.png  # one K: a plot against K says nothing
  echo "$OUT/$stem.md"
}

table paired all interp=paired-interp base=paired-base mofa-noqadt=paired-mofa-noqadt \
  mofa-qadt=paired-mofa-qadt shipped=paired-shipped
table exact all interp=exact-interp base=exact-base mofa-qadt=exact-mofa-qadt shipped=exact-shipped
table unpaired all interp=unpaired-interp mofa-qadt=unpaired-mofa-qadt shipped=unpaired-shipped
table variants 5 interp=exact-interp base=study-exact-base mofa-noqadt=study-exact-mofa-noqadt \
  mofa-qadt=study-exact-mofa-qadt mofa-qadt+foot=study-exact-mofa-qadt-foot fusion=study-exact-fusion \
  no-cim=study-exact-no-cim no-lmrs=study-exact-no-lmrs no-tami=study-exact-no-tami
for protocol in study-exact study; do
  args=()
  for share in 10 30 50; do
    args+=("${share}%-Dh-only=$protocol-qadt$share-dh" "${share}%-all-HQ=$protocol-qadt$share-all-hq"
      "${share}%-QADT=$protocol-qadt$share-qadt")
  done
  table "qadt-$protocol" 5 "${args[@]}"
done
