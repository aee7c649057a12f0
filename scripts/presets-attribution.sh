#!/usr/bin/env bash
# presets-attribution.sh train|tour [SEEDS] — which of the thesis preset's settings costs
# what: the defaults (--preset ours) with one chapter-4 setting each, on maze 2 (train, 500
# episodes: --q-init 0, --literal-reward, --no-invert) or the city tour (--q-init 0,
# --literal-reward, --thesis-paths), simulated E-puck, seeds SEEDS (default "1 2 3 4").
# JSON per run in target/presets/attr/ (docs/high-level.md quotes seeds 1-4).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
B=target/release/hrlnav
O=target/presets/attr
mkdir -p "$O"
kind=${1:?usage: $0 train|tour [SEEDS]}
for seed in ${2:-1 2 3 4}; do
  if [ "$kind" = train ]; then
    for v in "q0:--q-init 0" "lit:--literal-reward" "noinv:--no-invert"; do
      n=${v%%:*}; f=${v#*:}
      # shellcheck disable=SC2086
      [ -s "$O/maze2-$n-$seed.json" ] || $B --json train --maze mazes/maze2.json --episodes 500 --seed "$seed" $f > "$O/maze2-$n-$seed.json"
    done
  else
    for v in "q0:--q-init 0" "lit:--literal-reward" "paths:--thesis-paths"; do
      n=${v%%:*}; f=${v#*:}
      # shellcheck disable=SC2086
      [ -s "$O/city-$n-$seed.json" ] || $B --json tour --maze mazes/city.json --route home,library,gym,restaurant,home --seed "$seed" $f > "$O/city-$n-$seed.json"
    done
  fi
done
