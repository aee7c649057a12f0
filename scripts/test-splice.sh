#!/usr/bin/env bash
# test-splice.sh — scripts/splice.sh replaces exactly its block, refuses a file without
# the markers and leaves it unchanged then; and every generated block in the docs is closed.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
pass=0 fail=0
check() { # check NAME STATUS
  if [ "$2" = 0 ]; then pass=$((pass + 1)); echo "ok - $1"; else fail=$((fail + 1)); echo "not ok - $1"; fi
}
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
printf 'head\n<!-- generated: t -->\nold 1\nold 2\n<!-- end generated: t -->\ntail\n' > "$tmp/doc.md"
printf 'new\n' | "$ROOT/scripts/splice.sh" "$tmp/doc.md" t
[ "$(cat "$tmp/doc.md")" = "$(printf 'head\n<!-- generated: t -->\nnew\n<!-- end generated: t -->\ntail')" ]
check "the block between the markers is replaced, the rest kept" $?
printf 'a\nb\n' | "$ROOT/scripts/splice.sh" "$tmp/doc.md" t
[ "$(sed -n 3,4p "$tmp/doc.md")" = "$(printf 'a\nb')" ] && [ "$(wc -l < "$tmp/doc.md")" = 6 ]
check "splicing again replaces the previous content" $?
cp "$tmp/doc.md" "$tmp/before.md"
err=$(printf 'x\n' | "$ROOT/scripts/splice.sh" "$tmp/doc.md" other 2>&1); rc=$?
[ $rc != 0 ] && [[ $err == *"doc.md has no lines"* ]] && cmp -s "$tmp/doc.md" "$tmp/before.md"
check "unknown markers: an error naming the file, the file unchanged" $?
[ -z "$(ls -A "$tmp" | grep '^\.splice')" ]
check "no temporary left beside the file" $?
bad=0
for f in "$ROOT"/README.md "$ROOT"/docs/*.md; do
  opened=$(grep -oE '^<!-- generated: [a-z0-9-]+ -->$' "$f" | sed 's/<!-- generated: //; s/ -->//' | sort)
  closed=$(grep -oE '^<!-- end generated: [a-z0-9-]+ -->$' "$f" | sed 's/<!-- end generated: //; s/ -->//' | sort)
  [ "$opened" = "$closed" ] || { echo "# $f: generated blocks opened [$opened] closed [$closed]"; bad=1; }
done
check "every generated block in README.md and docs/ is closed" $bad
echo "# splice: $pass passed, $fail failed"
[ "$fail" = 0 ]
