#!/usr/bin/env bash
# ensure.sh — install the tools a make target needs, only when they are missing.
#
# Usage: scripts/ensure.sh STEP...   with STEP one of
#   wasm-target   rustup target wasm32-unknown-unknown
#   wasm-pack     cargo install wasm-pack
#   wasm-bindgen  cargo install wasm-bindgen-cli at the exact version in Cargo.lock
#   chromium      apt-get install chromium (headless browser for tests/e2e)
#   node          node + npm (apt-get) when absent
#   e2e-deps      npm ci in tests/e2e (playwright-core, pinned by package-lock.json)
#
# Each step is idempotent: silent when already satisfied, one line and a timing when it
# installs, and the full log on failure (logs live in target/install-logs/).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
LOGDIR="$ROOT/target/install-logs"
mkdir -p "$LOGDIR"
export PATH="$HOME/.cargo/bin:$PATH"

# run_logged NAME CMD... — run CMD with its output in a log; print it all if CMD fails.
run_logged() {
  local name="$1"; shift
  local log="$LOGDIR/$name.log" t0=$SECONDS
  echo "ensure: installing $name (log: ${log#"$ROOT"/})"
  if "$@" >"$log" 2>&1 </dev/null; then
    echo "ensure: $name installed in $((SECONDS - t0)) s"
  else
    local rc=$?
    echo "ensure: FAILED to install $name (exit $rc) — command: $*" >&2
    cat "$log" >&2
    exit "$rc"
  fi
}

# as_root CMD... — run CMD as root (directly, or through sudo when available).
as_root() {
  if [ "$(id -u)" = 0 ]; then "$@"
  elif command -v sudo >/dev/null; then sudo -n "$@"
  else echo "ensure: need root for: $* (no sudo)" >&2; return 1
  fi
}

# wait_for PATTERN — wait while another process matching PATTERN (e.g. a background
# install started by hand) is running, so that we never run two installs at once.
wait_for() {
  local waited=0
  while pgrep -f "$1" >/dev/null 2>&1; do
    [ "$waited" = 0 ] && echo "ensure: waiting for a running '$1' to finish"
    waited=1; sleep 5
  done
}

# The wasm-bindgen version pinned in Cargo.lock (the CLI must match it exactly).
lock_wasm_bindgen_version() {
  awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' "$ROOT/Cargo.lock"
}

apt_install() {
  as_root env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 update -q &&
  as_root env DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=900 install -y -q "$@"
}

ensure_wasm_target() {
  if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
    run_logged wasm32-target rustup target add wasm32-unknown-unknown
  fi
}

ensure_wasm_pack() {
  command -v wasm-pack >/dev/null && return 0
  wait_for "cargo install wasm-pack"
  command -v wasm-pack >/dev/null && return 0
  run_logged wasm-pack cargo install wasm-pack --locked
}

ensure_wasm_bindgen() {
  local want; want="$(lock_wasm_bindgen_version)"
  if [ -z "$want" ]; then echo "ensure: no wasm-bindgen in Cargo.lock" >&2; exit 1; fi
  have() { command -v wasm-bindgen >/dev/null && command -v wasm-bindgen-test-runner >/dev/null &&
           [ "$(wasm-bindgen --version 2>/dev/null)" = "wasm-bindgen $want" ]; }
  have && return 0
  wait_for "cargo install wasm-bindgen-cli"
  have && return 0
  run_logged "wasm-bindgen-cli-$want" cargo install wasm-bindgen-cli --version "=$want" --locked --force
}

ensure_chromium() {
  [ -x /usr/bin/chromium ] && return 0
  wait_for "apt-get install"
  [ -x /usr/bin/chromium ] && return 0
  run_logged chromium apt_install chromium
}

ensure_node() {
  command -v node >/dev/null && command -v npm >/dev/null && return 0
  run_logged nodejs apt_install nodejs npm
}

ensure_e2e_deps() {
  ensure_node
  local dir="$ROOT/tests/e2e" stamp="$ROOT/tests/e2e/node_modules/.ensure-stamp"
  if [ -d "$dir/node_modules/playwright-core" ] && [ -f "$stamp" ] && cmp -s "$stamp" "$dir/package-lock.json"; then
    return 0
  fi
  run_logged e2e-npm-ci bash -c "cd '$dir' && npm ci --no-audit --no-fund"
  cp "$dir/package-lock.json" "$stamp"
}

[ $# -gt 0 ] || { sed -n '2,13p' "$0"; exit 2; }
for step in "$@"; do
  case "$step" in
    wasm-target)  ensure_wasm_target ;;
    wasm-pack)    ensure_wasm_pack ;;
    wasm-bindgen) ensure_wasm_bindgen ;;
    chromium)     ensure_chromium ;;
    node)         ensure_node ;;
    e2e-deps)     ensure_e2e_deps ;;
    *) echo "ensure: unknown step '$step'" >&2; exit 2 ;;
  esac
done
