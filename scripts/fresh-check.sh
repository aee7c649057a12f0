#!/usr/bin/env bash
# fresh-check.sh — what `make fresh-check` runs: the install steps of scripts/ensure.sh and the
# first build, as on a machine that never had the tools (see the Makefile's fresh-check).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/hrlnav-fresh.XXXXXX")"
[ -n "${KEEP:-}" ] || trap 'rm -rf "$tmp"' EXIT
echo "fresh-check: in $tmp"
mkdir -p "$tmp/bin" "$tmp/home"
for t in rustup cargo rustc; do
  src="$(command -v "$t" || echo "$HOME/.cargo/bin/$t")"
  [ -x "$src" ] || { echo "fresh-check: needs $t (rustup) on this machine" >&2; exit 1; }
  ln -s "$src" "$tmp/bin/$t"
done
git clone -q "$ROOT" "$tmp/clone"
t0=$SECONDS
# The install root's bin/ is on PATH as ~/.cargo/bin is on a rustup user's.
env -i PATH="$tmp/install-root/bin:$tmp/bin:/usr/local/bin:/usr/bin:/bin" HOME="$tmp/home" \
  RUSTUP_HOME="${RUSTUP_HOME:-$HOME/.rustup}" CARGO_HOME="$tmp/cargo-home" \
  CARGO_INSTALL_ROOT="$tmp/install-root" npm_config_cache="$tmp/npm-cache" \
  FRESH_FULL="${FRESH_FULL:-}" \
  bash -c 'set -euo pipefail
    cd "$0"
    scripts/ensure.sh wasm-target wasm-pack wasm-bindgen wasm-opt e2e-deps cargo-machete
    echo "fresh-check: tools: $(command -v wasm-pack) $(command -v wasm-bindgen)"
    make --no-print-directory wasm
    test -s web/pkg/web_bg.wasm
    echo "fresh-check: tools installed and web/pkg built in ${SECONDS} s"
    if [ -n "${FRESH_FULL:-}" ]; then bash .ci/run; fi' "$tmp/clone"
what="tools installed into an empty root, web/pkg built"
[ -z "${FRESH_FULL:-}" ] || what="$what, then bash .ci/run passed"
echo "fresh-check: OK in $((SECONDS - t0)) s ($what)"
