#!/usr/bin/env bash
# regenerate.sh [BLOCK …] — everything that follows from the default low-level recipe, made
# again in order: the shipped tables and each generated block of the docs that reports
# them or the recipe (each command the one named beside its block). With no BLOCK, all of
# them, in this order (about 1.5–2 hours of both cores):
#
#   tables     make tables (web/tables, from seed 1)
#   shipped    scripts/shipped-eval.sh            → docs/low-level.md  shipped
#   study      hrlnav skills study (seeds 1–10)   → docs/low-level.md  study
#   ablations  hrlnav skills study --ablations    → docs/low-level.md  ablations
#   straight   scripts/straight.sh                → docs/low-level.md  straight
#   presets    scripts/presets.sh                 → docs/high-level.md presets
#   growth     hrlnav growth --low-level sim      → docs/high-level.md growth (+ docs/growth.svg)
#   reproduce  make reproduce                     (docs/reproduction/)
#
# Each block's output goes to a file under target/regenerate/ first and is spliced in only
# when its command succeeded, so a failed or interrupted command leaves its block as it was;
# a line on stderr says when each block starts and how long it took. The prose figures that
# quote these blocks are not rewritten: read the diff.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
ALL=(tables shipped study ablations straight presets growth reproduce)
BLOCKS=("$@")
[ ${#BLOCKS[@]} -gt 0 ] || BLOCKS=("${ALL[@]}")
for b in "${BLOCKS[@]}"; do
  [[ " ${ALL[*]} " == *" $b "* ]] || { echo "regenerate.sh: no block '$b' (blocks: ${ALL[*]})" >&2; exit 2; }
done
OUT="$ROOT/target/regenerate"
mkdir -p "$OUT"
cargo build --release --quiet -p cli
BIN="$ROOT/target/release/hrlnav"

# into FILE BLOCK CMD… — CMD's output spliced into FILE's BLOCK once CMD has succeeded.
into() {
  local file=$1 block=$2; shift 2
  "$@" > "$OUT/$block.md"
  scripts/splice.sh "$file" "$block" < "$OUT/$block.md"
}

for b in "${BLOCKS[@]}"; do
  start=$(date +%s)
  echo "regenerate.sh: $b ($(date +%H:%M))" >&2
  case $b in
    tables) make --no-print-directory tables ;;
    shipped) into docs/low-level.md shipped scripts/shipped-eval.sh ;;
    study) into docs/low-level.md study "$BIN" skills study --seeds 1-10 --per-action 200 \
      --random 20 --compare-drivers ;;
    ablations) into docs/low-level.md ablations "$BIN" skills study --seeds 1-5 --ablations \
      --per-action 200 --random 10 ;;
    straight) into docs/low-level.md straight scripts/straight.sh ;;
    presets) into docs/high-level.md presets scripts/presets.sh ;;
    growth) into docs/high-level.md growth "$BIN" growth --low-level sim --svg docs/growth.svg ;;
    reproduce) make --no-print-directory reproduce ;;
  esac
  took=$(( $(date +%s) - start ))
  echo "regenerate.sh: $b done in $((took / 60)) min $((took % 60)) s" >&2
done
