#!/usr/bin/env bash
# disk.sh start|end — what `make test` takes on disk. A clean `make test` needs about
# NEED_MB free (builds for native tests, wasm tests and the page); `start` warns when less
# is free, so that a run that runs out of space says so before the compiler does.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
NEED_MB=2500  # measured: target/ peaks at 2.0 GB (0.8 GB with PRUNE=1), plus what cargo install builds on a fresh machine
free_mb=$(df -Pm "$ROOT" | awk 'NR == 2 { print $4 }')
used_mb=$( (du -sm "$ROOT/target" 2>/dev/null || echo 0) | awk '{ print $1 }')
case "${1:-}" in
  start)
    echo "disk: ${free_mb} MB free, target/ holds ${used_mb} MB"
    if [ "$free_mb" -lt "$NEED_MB" ]; then
      echo "disk: WARNING: a clean make test needs about $NEED_MB MB; expect 'No space left on device'" >&2
    fi ;;
  end) echo "== disk: target/ holds ${used_mb} MB, ${free_mb} MB free" ;;
  *) echo "usage: $0 start|end" >&2; exit 2 ;;
esac
