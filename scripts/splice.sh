#!/usr/bin/env bash
# splice.sh FILE NAME — replaces the lines between `<!-- generated: NAME -->` and
# `<!-- end generated: NAME -->` in FILE by standard input, so that a results table in the
# docs is the output of the command named beside it, never a hand-copied one:
#
#   scripts/presets.sh | scripts/splice.sh docs/high-level.md presets
#
# FILE is rewritten through a temporary file in its folder and renamed over it, so an
# error (no such markers, a full disk) leaves it as it was.
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: splice.sh FILE NAME < content" >&2; exit 2; }
file=$1 name=$2
begin="<!-- generated: $name -->" end="<!-- end generated: $name -->"
[ -f "$file" ] || { echo "splice.sh: $file: no such file" >&2; exit 1; }
grep -qxF "$begin" "$file" && grep -qxF "$end" "$file" || {
  echo "splice.sh: $file has no lines '$begin' … '$end'" >&2; exit 1; }
content=$(mktemp "${TMPDIR:-/tmp}/splice.XXXXXX")
tmp=$(mktemp "$(dirname "$file")/.splice.XXXXXX")
trap 'rm -f "$content" "$tmp"' EXIT
cat > "$content"
awk -v begin="$begin" -v end="$end" -v content="$content" '
  $0 == begin { print; while ((getline line < content) > 0) print line; skip = 1; next }
  $0 == end { skip = 0 }
  !skip { print }
' "$file" > "$tmp"
mv "$tmp" "$file"
trap 'rm -f "$content"' EXIT
