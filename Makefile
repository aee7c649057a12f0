# Makefile — the two entry points a newcomer needs, `make demo` and `make test`, plus
# their parts. Every target first installs what it needs when missing (scripts/ensure.sh:
# quiet when satisfied, the full log on failure).

SHELL := /bin/bash
.SHELLFLAGS := -euo pipefail -c
export PATH := $(HOME)/.cargo/bin:$(PATH)

ENSURE := scripts/ensure.sh
PORT ?= 8000
# Crates whose tests also run as wasm under node (`wasm-pack test --node`).
WASM_TEST_CRATES := maze sim tabular web
# Crates whose code also compiles for wasm32 with all their targets: clippy checks them for
# that target too, since their wasm-only tests (`#[cfg(target_arch = "wasm32")]`) are not
# seen by the native pass. (hierarchy and localise are left out: a dev-dependency of theirs
# pulls getrandom without its wasm backend.)
WASM_LINT_CRATES := maze sim tabular web files gridworld skills bounds
LOGS := target/ci

.PHONY: demo serve wasm lint bench bench-page test test-scripts test-native test-wasm test-e2e tools summary help tables regenerate reproduce thesis-study fresh-check

help:
	@echo "make demo   build the wasm package and serve the page on http://127.0.0.1:$(PORT)/"
	@echo "make test   native tests, wasm tests under node, browser tests in headless Chromium"
	@echo "make lint   style gates: rustfmt, clippy, rustdoc, unused dependencies (first in make test)"
	@echo "parts: make wasm | serve | lint | test-scripts | test-native | test-wasm | test-e2e | tools"
	@echo "make bench   speed of hrlnav train on maze 2 (wall, CPU, steps/s; figures, not a test)"
	@echo "make bench-page   the page's training speed against the native CLI's, in Chromium (figures)"
	@echo "make reproduce   regenerate docs/reproduction (the thesis's figures and tables beside ours)"
	@echo "make regenerate  web/tables and every docs block that reports them (1.5-2 hours; BLOCKS=... for some)"
	@echo "make thesis-study  the thesis recipe at its full budget, seeds 1-5 (about 20 minutes), for make reproduce"
	@echo "make fresh-check   install every tool into an empty temporary root and build (minutes; not in CI)"

## demo: install what is missing, build web/pkg, serve the page until Ctrl-C.
demo: wasm serve

serve:
	@$(ENSURE) node
	node scripts/serve.mjs $(PORT)

## wasm: the page's wasm package, web/pkg (release), then binaryen's wasm-opt -O3 on its
## module (from npm, scripts/binaryen: wasm-pack's own download of binaryen cannot work on a
## closed network, so crates/web/Cargo.toml turns it off). Floats are left as they are
## (no --fast-math): the page's runs stay the native ones, step for step.
WASM_OPT := scripts/binaryen/node_modules/.bin/wasm-opt
wasm:
	@$(ENSURE) wasm-target wasm-pack wasm-bindgen wasm-opt
	wasm-pack --log-level warn build crates/web --target web --out-dir ../../web/pkg
	$(WASM_OPT) -O3 web/pkg/web_bg.wasm -o web/pkg/web_bg.opt.wasm
	mv web/pkg/web_bg.opt.wasm web/pkg/web_bg.wasm

## bench: the speed figures (printed, not asserted): `hrlnav train --maze mazes/maze2.json
## --episodes 500` on the simulated E-puck, three runs in one process — wall and CPU seconds,
## the training's control steps per second, the load average.
bench:
	cargo build --release --quiet -p cli
	target/release/hrlnav bench --train mazes/maze2.json --episodes 500 --repeat 3

## bench-page: the page's training on maze 2 against the native CLI's, the same work in
## rounds of one native run and one in headless Chromium (tests/e2e/bench-page.mjs; figures,
## not a test). BENCH_ARGS: e.g. `--rounds 21 --low-level topo --episodes 5000`.
bench-page: wasm
	@$(ENSURE) chromium e2e-deps
	cargo build --release --quiet -p cli
	cd tests/e2e && node bench-page.mjs $(BENCH_ARGS)

## tools: everything `make test` needs.
tools:
	@$(ENSURE) wasm-target wasm-pack wasm-bindgen wasm-opt chromium e2e-deps

## lint: the style gates, each naming the file and the rule it breaks. rustfmt.toml is the
## format; clippy's lints are the workspace's [workspace.lints]; rustdoc catches broken
## intra-doc links; cargo-machete finds declared dependencies no source uses.
lint:
	@$(ENSURE) wasm-target cargo-machete
	@mkdir -p $(LOGS)
	@rc=0; \
	  echo "== cargo fmt --all --check"; cargo fmt --all --check || rc=$$?; \
	  echo "== cargo clippy --workspace --all-targets --all-features -- -D warnings"; \
	  cargo clippy --workspace --all-targets --all-features -- -D warnings || rc=$$?; \
	  echo "== cargo clippy --target wasm32-unknown-unknown $(addprefix -p ,$(WASM_LINT_CRATES)) --all-targets -- -D warnings"; \
	  cargo clippy --target wasm32-unknown-unknown $(addprefix -p ,$(WASM_LINT_CRATES)) --all-targets --all-features -- -D warnings || rc=$$?; \
	  echo "== cargo doc --workspace --no-deps (warnings are errors)"; \
	  RUSTDOCFLAGS=-Dwarnings cargo doc --workspace --no-deps --quiet || rc=$$?; \
	  echo "== cargo machete"; cargo machete || rc=$$?; \
	  if [ $$rc != 0 ]; then echo "make lint: FAILED (see above)"; fi; exit $$rc

## test: all tests (each part runs even if an earlier one fails); the closing lines
## summarise every part. Incremental caches are off for the test parts: they are no use on
## a fresh clone and would double what target/ takes on disk.
test test-native test-wasm test-e2e: export CARGO_INCREMENTAL = 0
# PRUNE=1 (CI: .ci/run) deletes each part's build once it has run, so that the disk holds
# one part's build at a time (measured: 2.0 GB at the end of a run without it).
PRUNE ?=
prune = if [ -n "$(PRUNE)" ]; then echo "== PRUNE: removing $(1) ($$(du -sh $(1) 2>/dev/null | cut -f1))"; rm -rf $(1); fi
test: tools
	@mkdir -p $(LOGS) && rm -f $(LOGS)/*.log
	@scripts/disk.sh start
	@rc=0; \
	  $(MAKE) --no-print-directory lint > $(LOGS)/lint.log 2>&1 || rc=$$?; cat $(LOGS)/lint.log; \
	  $(MAKE) --no-print-directory test-scripts || rc=$$?; \
	  $(MAKE) --no-print-directory test-native || rc=$$?; \
	  $(call prune,target/debug); \
	  $(MAKE) --no-print-directory test-wasm || rc=$$?; \
	  $(call prune,target/wasm32-unknown-unknown/debug); \
	  $(MAKE) --no-print-directory test-e2e || rc=$$?; \
	  $(MAKE) --no-print-directory summary; \
	  if [ $$rc != 0 ]; then echo "make test: FAILED (see above)"; fi; exit $$rc

## test-scripts: the install script's fallback, against a stub cargo (no network), and the
## splice of generated tables into the docs.
test-scripts:
	@mkdir -p $(LOGS)
	{ rc=0; bash scripts/test-ensure.sh || rc=$$?; bash scripts/test-splice.sh || rc=$$?; exit $$rc; } 2>&1 \
	  | tee $(LOGS)/scripts-test.log

test-native:
	@mkdir -p $(LOGS)
	cargo test --workspace --features cli/localise --no-fail-fast 2>&1 | tee $(LOGS)/cargo-test.log

test-wasm:
	@$(ENSURE) wasm-target wasm-pack wasm-bindgen
	@mkdir -p $(LOGS)
	@: > $(LOGS)/wasm-test.log
	for c in $(WASM_TEST_CRATES); do \
	  echo "== wasm-pack test --node crates/$$c"; \
	  wasm-pack --log-level warn test --node crates/$$c 2>&1 | tee -a $(LOGS)/wasm-test.log; \
	done

test-e2e: wasm
	@$(ENSURE) chromium e2e-deps
	@mkdir -p $(LOGS)
	cd tests/e2e && node --test --test-reporter=spec --test-concurrency=1 . 2>&1 | tee ../../$(LOGS)/e2e.log

summary:
	@echo
	@scripts/disk.sh end
	@echo "== summary: make lint"
	@grep -E '^make lint: FAILED' $(LOGS)/lint.log || \
	  { [ -s $(LOGS)/lint.log ] && echo "lint: clean"; } || echo "(no lint results)"
	@echo "== summary: scripts/test-ensure.sh, scripts/test-splice.sh"
	@grep -E '^(# splice: )?[0-9]+ passed, [0-9]+ failed' $(LOGS)/scripts-test.log || echo "(no script-test results)"
	@echo "== summary: cargo test --workspace"
	@grep -E '^test result:' $(LOGS)/cargo-test.log || echo "(no cargo test results)"
	@echo "== summary: wasm-pack test --node ($(WASM_TEST_CRATES))"
	@grep -E '^test result:' $(LOGS)/wasm-test.log || echo "(no wasm test results)"
	@echo "== summary: browser tests (node --test)"
	@grep -E '^ℹ (tests|pass|fail|skipped|duration_ms)' $(LOGS)/e2e.log || echo "(no browser test results)"

## tables: the pretrained low-level tables in web/tables (forward, left, right, turnaround,
## report.json, curve.svg), trained from scratch by `hrlnav skills train` with the default
## recipe, its own training mazes (mazes/training/, none an evaluation maze) and a fixed seed
## (docs/low-level.md).
tables:
	cargo run --release -p cli -- skills train --recipe default --out web/tables --seed 1 --json > /dev/null
	@echo "web/tables: $$(du -ch web/tables/*.table | tail -1)"

## regenerate: after a change to the default low-level recipe, the shipped tables and every
## generated docs block that reports them, each spliced in only when its command succeeded
## (scripts/regenerate.sh; about 1.5–2 hours of both cores). BLOCKS="study ablations" makes
## only those.
BLOCKS ?=
regenerate:
	scripts/regenerate.sh $(BLOCKS)

## reproduce: the reproduction report, docs/reproduction/README.md and its SVG figures,
## regenerated from seeds (every thesis figure and table the project reproduces; at most
## 20 minutes on two cores, a progress line per item). QUICK=1 runs the small budgets.
## Table 3.4's thesis recipe comes from docs/reproduction/thesis-study.json where it exists
## (`make thesis-study`), else it is trained on the report's cut corridor budget.
QUICK ?=
THESIS_STUDY = docs/reproduction/thesis-study.json
reproduce:
	cargo build --release -p cli --features localise
	target/release/hrlnav reproduce --out docs/reproduction $(if $(QUICK),--quick,$(if $(wildcard $(THESIS_STUDY)),--thesis-study $(THESIS_STUDY)))

## thesis-study: the thesis recipe (§3.3–3.5 as written, the full 17 500 simulated hours of
## corridor training) trained from seeds 1–5 and evaluated by both protocols in the
## low-level maze, 500 door actions each: about 5 CPU-minutes per seed (19 minutes on two
## cores, measured).
thesis-study:
	cargo build --release -p cli
	target/release/hrlnav skills study --recipe thesis --driver thesis --seeds 1-5 --per-action 500 --random 0 --groups lowlevel=mazes/lowlevel.json --json > target/thesis-study.json.tmp
	mv target/thesis-study.json.tmp $(THESIS_STUDY)

## fresh-check: the fresh-machine path for real, for whoever changes scripts/ensure.sh. A clone
## of HEAD in a temporary folder, with an empty CARGO_HOME (registry included), an empty
## CARGO_INSTALL_ROOT, an empty npm cache and a PATH holding only rustup's cargo/rustc/rustup
## and the system's tools, installs wasm-pack, wasm-bindgen-cli, cargo-machete and the npm packages and
## builds the page's wasm package. Chromium is a system package (apt-get) and is not
## re-installed. The temporary folder is removed afterwards (KEEP=1 keeps it). FRESH_FULL=1
## then runs `bash .ci/run` in that clone with those tools: the whole CI as on a new machine.
fresh-check:
	@scripts/fresh-check.sh
