#!/usr/bin/env bash
# shipped-eval.sh [TABLES] — the low-level tables TABLES (default web/tables, what the page
# and the high level drive with) evaluated with both protocols on the evaluation mazes:
# lowlevel.json and stubs.json with 500 door actions per action, maze2.json and
# deadends.json with 200. Prints the markdown table docs/low-level.md shows:
#
#   cargo build --release -p cli && scripts/shipped-eval.sh | scripts/splice.sh docs/low-level.md shipped
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
TABLES="${1:-web/tables}"
BIN="$ROOT/target/release/hrlnav"
[ -x "$BIN" ] || { echo "shipped-eval.sh: build first: cargo build --release -p cli" >&2; exit 1; }
command -v jq > /dev/null || { echo "shipped-eval.sh: needs jq" >&2; exit 1; }
[ -f "$TABLES/forward.table" ] || { echo "shipped-eval.sh: no tables in $TABLES" >&2; exit 1; }

echo "Tables \`$TABLES\`, \`hrlnav skills eval --tables $TABLES --maze M --per-action N --protocol both --json\`:"
echo
echo '| maze | converge | doors fwd / left / right failed, laps protocol | same, teleported trials | legs failed (of them through a dead end) | turnarounds failed | collisions |'
echo '|---|---|---|---|---|---|---|'
for spec in lowlevel:500 stubs:500 maze2:200 deadends:200; do
  name=${spec%%:*} n=${spec##*:}
  "$BIN" skills eval --tables "$TABLES" --maze "mazes/$name.json" --per-action "$n" --protocol both --json |
    jq -r --arg name "$name" '
      def doors(d): "\(d.forward.fails) / \(d.left.fails) / \(d.right.fails) of \(d.forward.trials)";
      def turn(t): if t.trials == 0 then "—" else "\(t.fails) of \(t.trials)" end;
      "| `\($name).json` (\(.per_action) each)"
      + " | \(.converge.converged)/\(.converge.trials), mean offset \(.converge.mean_abs_offset_m * 1000 * 10 | round / 10) mm"
      + " | \(doors(.laps_protocol.doors)) (\(.laps_protocol.resets) resets)"
      + " | \(doors(.trials))"
      + " | \(.legs.fails) of \(.legs.trials) (\(.legs.dead_end_fails) of \(.legs.dead_end_trials))"
      + " | \(turn(.dead_ends))"
      + " | \(.collisions) |"'
done
echo '| Table 3.4 (thesis, 500 laps) | — | 0 / 0.8 / 7.0 % | — | — | — | — |'
