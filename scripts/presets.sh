#!/usr/bin/env bash
# presets.sh [SEEDS] [LOW_LEVEL] — chapter 4 as written (--preset thesis) beside this
# project's defaults (--preset ours): hrlnav train on maze 1 (300 episodes) and maze 2
# (500), the city tour and hrlnav dynamic on maze 2, for every seed of SEEDS (default
# "1 2 3 4 5 6 7 8 9 10") with LOW_LEVEL (default sim, the simulated E-puck; topo for the
# corridor-time model). Each run's JSON goes to target/presets/; the markdown tables
# docs/high-level.md shows are printed on stdout.
#
#   cargo build --release -p cli && scripts/presets.sh > target/presets/tables.md
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
SEEDS="${1:-1 2 3 4 5 6 7 8 9 10}"
LOW="${2:-sim}"
BIN="$ROOT/target/release/hrlnav"
OUT="$ROOT/target/presets/$LOW"
[ -x "$BIN" ] || { echo "presets.sh: build first: cargo build --release -p cli" >&2; exit 1; }
mkdir -p "$OUT"
# A run's JSON is kept (so that an interrupted run resumes) only while the binary and the
# tables it was made with are the same: any rebuild or retraining starts afresh.
STAMP="$(cat "$BIN" web/tables/*.json | sha256sum | cut -d' ' -f1)"
if [ "$(cat "$OUT/stamp" 2>/dev/null)" != "$STAMP" ]; then
  rm -f "$OUT"/*.json "$OUT"/*.json.tmp
  echo "$STAMP" > "$OUT/stamp"
fi

run() { # name preset seed args...
  local name=$1 preset=$2 seed=$3; shift 3
  local f="$OUT/$name-$preset-$seed.json"
  if [ ! -s "$f" ]; then
    "$BIN" --json "$@" --preset "$preset" --seed "$seed" --low-level "$LOW" > "$f.tmp"
    mv "$f.tmp" "$f"
  fi
}

for seed in $SEEDS; do
  for preset in ours thesis; do
    run maze1 "$preset" "$seed" train --maze mazes/maze1.json --episodes 300
    run maze2 "$preset" "$seed" train --maze mazes/maze2.json --episodes 500
    run city "$preset" "$seed" tour --maze mazes/city.json --route home,library,gym,restaurant,home
    run dynamic "$preset" "$seed" dynamic --maze mazes/maze2.json --block 13,1 --episodes 500
  done
done

n=$(wc -w <<< "$SEEDS")
echo "Low level: $LOW; seeds: $SEEDS."
echo
echo "| training | preset | start 1 | start 2 | start 3 | start 4 | seeds all within 5 % | capped episodes (mean) | decisions per episode, last 50 (mean) |"
echo "|---|---|---|---|---|---|---|---|---|"
for maze in maze1 maze2; do
  for preset in ours thesis; do
    jq -rs --arg m "$maze" --arg p "$preset" --argjson n "$n" '
      def r3: . * 1000 | round / 1000;
      def cell(i): [ .[] | .greedy[i] ] as $g
        | ([ $g[] | select(.reached) | .time_s / .oracle_time_s ]) as $r
        | (($g | map(select(.reached | not)) | length)) as $miss
        | if ($r | length) == 0 then "none reached"
          else "\($r | add / length | r3) / \($r | max | r3)" + (if $miss > 0 then " (\($miss) not reached)" else "" end) end;
      "| \($m) \(.[0].episodes) | \($p) | \(cell(0)) | \(cell(1)) | \(cell(2)) | \(cell(3)) | \(map(select(.all_within_5pct_of_oracle)) | length)/\($n) | \(map(.capped_episodes) | add / length) | \(map(.steps_per_episode[-50:] | add / length) | add / length | . * 10 | round / 10) |"
    ' "$OUT/$maze-$preset-"*.json
  done
done
echo
echo "Ratios are greedy time / oracle time, mean / worst over the seeds."
echo
echo "| preset | city tour ratio (mean / worst) | tours with every leg reached | dynamic: block detected | reached with the block | adapted (episodes, mean) | rediscovered after reopening | episodes to rediscover (mean) |"
echo "|---|---|---|---|---|---|---|---|"
for preset in ours thesis; do
  tour=$(jq -rs '
    def r3: . * 1000 | round / 1000;
    [ .[] | .ratio_to_oracle | select(. != null) ] as $r
    | "\($r | add / length | r3) / \($r | max | r3) | \(map(select(.all_reached)) | length)/\(length)"' "$OUT/city-$preset-"*.json)
  dyn=$(jq -rs '
    def mean: if length == 0 then "-" else add / length | . * 10 | round / 10 end;
    "\(map(select(.blocked.detected)) | length)/\(length) | \(map(select(.blocked.reached)) | length)/\(length) | \(map(.blocked.episodes_to_adapt | select(. != null)) | mean) | \(map(select(.reopened.rediscovered)) | length)/\(length) | \(map(.reopened.episodes | select(. != null)) | mean)"' "$OUT/dynamic-$preset-"*.json)
  echo "| $preset | $tour | $dyn |"
done
