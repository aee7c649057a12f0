#!/usr/bin/env bash
# test-ensure.sh — the install fallback of scripts/ensure.sh, proved without the network.
#
# A stub `cargo` on PATH fails `cargo install … --locked` the way a registry that does not
# serve a locked dependency does, and succeeds without `--locked` by writing stub
# wasm-bindgen binaries that report the version in Cargo.lock. The test checks that the
# wasm-bindgen step then reports the tool installed, that the fallback was announced on one
# line, and that the log keeps both attempts; and that a failure of both attempts exits
# non-zero naming the step, the command and the log.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
want="$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$ROOT/Cargo.lock")"
pass=0 fail=0
check() { # check NAME CONDITION-STATUS
  if [ "$2" = 0 ]; then pass=$((pass + 1)); echo "ok - $1"; else fail=$((fail + 1)); echo "not ok - $1"; fi
}

# make_stub DIR MODE — a cargo that fails --locked (MODE=fallback) or always (MODE=broken).
make_stub() {
  mkdir -p "$1/bin"
  cat >"$1/bin/cargo" <<STUB
#!/usr/bin/env bash
case " \$* " in *" --locked "*)
  echo 'error: failed to select a version for the requirement \`webpki-roots = "^1.0.10"\` (locked to 1.0.11)' >&2
  exit 101 ;;
esac
[ "$2" = broken ] && { echo 'error: stub registry unreachable' >&2; exit 101; }
for t in wasm-bindgen wasm-bindgen-test-runner; do
  printf '#!/bin/sh\necho "%s $want"\n' "\$t" >"$1/bin/\$t"; chmod +x "$1/bin/\$t"
done
echo "    Installed package \\\`wasm-bindgen-cli v$want\\\`"
STUB
  chmod +x "$1/bin/cargo"
}

tmps=()
trap 'rm -rf "${tmps[@]}"' EXIT
run_case() { # run_case MODE → sets out, rc, logs
  local tmp; tmp="$(mktemp -d)"; tmps+=("$tmp")
  make_stub "$tmp" "$1"
  # HOME points at an empty folder, so ~/.cargo/bin (a real cargo, a real wasm-bindgen) is
  # not on PATH; only the stub and the system's tools are.
  out="$(env -i PATH="$tmp/bin:/usr/bin:/bin" HOME="$tmp/home" ENSURE_LOG_DIR="$tmp/logs" \
           bash "$ROOT/scripts/ensure.sh" wasm-bindgen 2>&1)"
  rc=$?
  logs="$tmp/logs"
}

run_case fallback
echo "$out" | sed 's/^/    | /'
check "fallback: the step succeeds" "$rc"
echo "$out" | grep -q "installed in .* (without --locked)"; check "fallback: reported installed" $?
[ "$(echo "$out" | grep -c 'retrying without --locked')" = 1 ]; check "fallback: announced on one line" $?
log="$logs/wasm-bindgen-cli-$want.log"
grep -q '^== attempt 1: cargo install .*--locked' "$log" && grep -q 'webpki-roots' "$log" &&
  grep -q '^== attempt 2: cargo install wasm-bindgen-cli --version =' "$log"
check "fallback: the log keeps both attempts" $?

run_case broken
echo "$out" | sed 's/^/    | /'
[ "$rc" != 0 ]; check "broken: exits non-zero" $?
echo "$out" | grep -q "FAILED to install wasm-bindgen-cli-$want .*commands: cargo install wasm-bindgen-cli .*log: $logs/"
check "broken: names the step, the command and the log" $?

echo "$pass passed, $fail failed"
[ "$fail" = 0 ]
