#!/usr/bin/env bash
# gridworld-difficulty.sh — the difficulty figures of the §2.1.3 grids (Fig. 2.2's A–D and
# mazes/gridworld/room.json), each from `hrlnav gridworld --json`'s "difficulty", as the
# markdown table docs/gridworld.md shows (HRLNAV names another binary):
#
#   cargo build --release -p cli && scripts/gridworld-difficulty.sh | scripts/splice.sh docs/gridworld.md difficulty
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
BIN="${HRLNAV:-$ROOT/target/release/hrlnav}"
[ -x "$BIN" ] || { echo "gridworld-difficulty.sh: build first: cargo build --release -p cli" >&2; exit 1; }
command -v jq > /dev/null || { echo "gridworld-difficulty.sh: needs jq" >&2; exit 1; }

row() { # name, what it looks like, hrlnav gridworld arguments...
  local name=$1 looks=$2; shift 2
  "$BIN" --json gridworld --episodes 1 "$@" | jq -r --arg n "$name" --arg l "$looks" '.difficulty |
    "| \($n) | \($l) | \(.free_cells) | \(.mean_distance * 100 | round / 100) | \(.longest_path) | \(.dead_ends) | \(.loops) |"'
}
echo '| grid | looks like | free cells | mean distance | longest | dead ends | loops |'
echo '|---|---|---|---|---|---|---|'
row A 'nine 2×2 blocks between one-cell streets' --maze A
row B 'walls that force detours' --maze B
row C 'corridors and rooms' --maze C
row D 'a labyrinth of one-cell corridors' --maze D
row '`room.json`' 'an open room, 7 obstacle cells, the goal near the middle' --grid mazes/gridworld/room.json
