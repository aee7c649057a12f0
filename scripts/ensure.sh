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
#   wasm-opt      npm ci in scripts/binaryen (binaryen's wasm-opt for make wasm, pinned likewise)
#   cargo-machete cargo install cargo-machete --version =0.9.1 (unused dependency check of make lint)
#
# Each step is idempotent: silent when already satisfied, one line and a timing when it
# installs, and the full log on failure (logs live in target/install-logs/).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# ENSURE_LOG_DIR moves the logs (scripts/test-ensure.sh keeps its stub runs out of target/).
LOGDIR="${ENSURE_LOG_DIR:-$ROOT/target/install-logs}"
mkdir -p "$LOGDIR"
# `cargo install` puts tools in $CARGO_INSTALL_ROOT/bin when set (make fresh-check), else in
# ~/.cargo/bin; either must be on PATH for the checks below to see what was installed.
[ -n "${CARGO_INSTALL_ROOT:-}" ] && export PATH="$CARGO_INSTALL_ROOT/bin:$PATH"
export PATH="$HOME/.cargo/bin:$PATH"

# run_logged NAME CMD... — run CMD with its output in a log; on failure name the step, the
# command and the log, print the log and exit non-zero.
run_logged() {
  local name="$1"; shift
  local log="$LOGDIR/$name.log" t0=$SECONDS
  echo "ensure: installing $name (log: ${log#"$ROOT"/})"
  if "$@" >"$log" 2>&1 </dev/null; then
    echo "ensure: $name installed in $((SECONDS - t0)) s"
  else
    local rc=$?
    echo "ensure: FAILED to install $name (exit $rc) — command: $* — log: $log" >&2
    cat "$log" >&2
    exit "$rc"
  fi
}

# cargo_install NAME ARGS... — `cargo install ARGS --locked` (the tool's own lock file, so the
# build is reproducible); when that resolution fails (a registry may not serve every version a
# tool's lock file names), once more without `--locked`, said on one line. Both attempts go to
# the same log; a failure of both names the step, the commands and the log.
cargo_install() {
  local name="$1"; shift
  local log="$LOGDIR/$name.log" t0=$SECONDS
  echo "ensure: installing $name (log: ${log#"$ROOT"/})"
  echo "== attempt 1: cargo install $* --locked" >"$log"
  if cargo install "$@" --locked >>"$log" 2>&1 </dev/null; then
    echo "ensure: $name installed in $((SECONDS - t0)) s"
    return 0
  fi
  echo "ensure: $name: the locked build failed (its lock file does not resolve here); retrying without --locked"
  echo "== attempt 2: cargo install $*" >>"$log"
  local rc=0
  cargo install "$@" >>"$log" 2>&1 </dev/null || rc=$?
  if [ "$rc" = 0 ]; then
    echo "ensure: $name installed in $((SECONDS - t0)) s (without --locked)"
    return 0
  fi
  echo "ensure: FAILED to install $name (exit $rc) — commands: cargo install $* [--locked] — log: $log" >&2
  cat "$log" >&2
  exit "$rc"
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
  cargo_install wasm-pack wasm-pack
}

ensure_wasm_bindgen() {
  local want; want="$(lock_wasm_bindgen_version)"
  if [ -z "$want" ]; then echo "ensure: no wasm-bindgen in Cargo.lock" >&2; exit 1; fi
  have() { command -v wasm-bindgen >/dev/null && command -v wasm-bindgen-test-runner >/dev/null &&
           [ "$(wasm-bindgen --version 2>/dev/null)" = "wasm-bindgen $want" ]; }
  have && return 0
  wait_for "cargo install wasm-bindgen-cli"
  have && return 0
  cargo_install "wasm-bindgen-cli-$want" wasm-bindgen-cli --version "=$want" --force
  if ! have; then
    echo "ensure: wasm-bindgen-cli: installed, but 'wasm-bindgen --version' is not $want" \
      "(got: $(wasm-bindgen --version 2>&1 | head -1))" >&2
    exit 1
  fi
}

# A pinned version: cargo-machete 0.10 needs a newer Rust than the toolchain here (it uses
# `Path::is_empty`, unstable in 1.95), so an unpinned install fails on a fresh machine.
MACHETE_VERSION=0.9.1
ensure_cargo_machete() {
  command -v cargo-machete >/dev/null && return 0
  wait_for "cargo install cargo-machete"
  command -v cargo-machete >/dev/null && return 0
  cargo_install "cargo-machete-$MACHETE_VERSION" cargo-machete --version "=$MACHETE_VERSION"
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

# npm_ci DIR PACKAGE NAME — `npm ci` in DIR unless node_modules/PACKAGE is there and was
# installed from the package-lock.json that is there now (a stamp copy of it).
npm_ci() {
  ensure_node
  local dir="$ROOT/$1" stamp="$ROOT/$1/node_modules/.ensure-stamp"
  if [ -d "$dir/node_modules/$2" ] && [ -f "$stamp" ] && cmp -s "$stamp" "$dir/package-lock.json"; then
    return 0
  fi
  run_logged "$3" bash -c "cd '$dir' && npm ci --no-audit --no-fund"
  cp "$dir/package-lock.json" "$stamp"
}

ensure_e2e_deps() { npm_ci tests/e2e playwright-core e2e-npm-ci; }
ensure_wasm_opt() { npm_ci scripts/binaryen binaryen binaryen-npm-ci; }

[ $# -gt 0 ] || { sed -n '2,14p' "$0"; exit 2; }
for step in "$@"; do
  case "$step" in
    wasm-target)  ensure_wasm_target ;;
    wasm-pack)    ensure_wasm_pack ;;
    wasm-bindgen) ensure_wasm_bindgen ;;
    chromium)     ensure_chromium ;;
    node)         ensure_node ;;
    e2e-deps)     ensure_e2e_deps ;;
    wasm-opt)     ensure_wasm_opt ;;
    cargo-machete) ensure_cargo_machete ;;
    *) echo "ensure: unknown step '$step'" >&2; exit 2 ;;
  esac
done
