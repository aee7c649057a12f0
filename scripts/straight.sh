#!/usr/bin/env bash
# straight.sh — the `straight` probe (crates/skills/examples/straight.rs) for the default
# corridor reward and the two beyond-thesis terms, as a Markdown table for
# docs/low-level.md:
#
#   scripts/straight.sh | scripts/splice.sh docs/low-level.md straight
#
# Each row trains seeds 1–10 (the corridor phase only); about 2 minutes a row on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet -p skills --example straight
probe=target/release/examples/straight
echo "| corridor reward | centre band (m) | progress reward | F in the centred state | seconds for 2.4 m, seeds 1–10 (mean of 3 drives) |"
echo "|---|---|---|---|---|"
"$probe"
"$probe" --centre-band 0.01
"$probe" --progress-reward 10
"$probe" --centre-band 0.01 --progress-reward 10
"$probe" --state-table
"$probe" --state-table --progress-reward 10
