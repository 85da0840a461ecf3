#!/usr/bin/env bash
# The one test command of DP Lab. Installs what is missing (scripts/install-tools.sh), then runs
# every check as a named step with a banner and its duration, and stops at the first failure with
# "FAILED: <step>" and a non-zero exit code.
#
#   ./check.sh            everything (what CI runs, through .ci/run)
#   ./check.sh --quick    skip the wasm, browser and window steps (fmt, clippy, docs, tests)
#   ./check.sh --list     print the steps and exit
#   CHECK_SKIP="e2e window" ./check.sh    skip the named steps (names as in --list)
#
# Each step's duration goes to target/ci/check-times.tsv. Build output stays out of git (dist/,
# target/, web/node_modules/, web/out/).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")"
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

QUICK=0
LIST=0
for arg in "$@"; do
  case "$arg" in
    --quick) QUICK=1 ;;
    --list) LIST=1 ;;
    -h | --help)
      sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    *)
      echo "check.sh: unknown argument \`$arg\` (try --help)" >&2
      exit 2
      ;;
  esac
done

bold=$'\033[1m'
red=$'\033[1;31m'
green=$'\033[1;32m'
reset=$'\033[0m'
if [ ! -t 1 ]; then bold='' red='' green='' reset=''; fi

mkdir -p target/ci
TIMES=target/ci/check-times.tsv
: >"$TIMES"
T_START=$SECONDS
declare -a SUMMARY=()

fmt_s() { printf '%dm%02ds' $(($1 / 60)) $(($1 % 60)); }

summary() {
  echo
  echo "${bold}step durations${reset}"
  for line in "${SUMMARY[@]}"; do echo "  $line"; done
  echo "  total $(fmt_s $((SECONDS - T_START)))"
}

# not_run NAME DESCRIPTION: with --list prints the step, with NAME in CHECK_SKIP records it as
# skipped; either way it succeeds, and the step is not to be run.
not_run() {
  if [ "$LIST" = 1 ]; then
    printf '  %-18s %s\n' "$1" "$2"
    return 0
  fi
  if [[ " ${CHECK_SKIP:-} " == *" $1 "* ]]; then
    echo "${bold}==> $1: skipped (CHECK_SKIP)${reset}"
    SUMMARY+=("$(printf '%-18s skipped' "$1")")
    return 0
  fi
  return 1
}

# CI reports only the tail of this output: a failed step's last lines (where cargo, the browser
# suite's summary of its failed tests and scripts/window-check.sh say what failed) are repeated
# after the summary, beside the verdict.
failed_tail() {
  echo
  echo "${bold}last lines of target/ci/$1.log:${reset}"
  tail -n 30 "target/ci/$1.log" | cut -c 1-400 | sed 's/^/  | /'
  echo
}

# step NAME DESCRIPTION COMMAND...   (NAME is what --list and CHECK_SKIP use)
step() {
  local name="$1" desc="$2"
  shift 2
  not_run "$name" "$desc" && return 0
  echo
  echo "${bold}==> [$name] $desc${reset}"
  echo "    \$ $*"
  local t0=$SECONDS status=0
  # Shown as it runs and kept in target/ci/NAME.log, whose tail a failure repeats (below).
  { "$@" 2>&1 | tee "target/ci/$name.log"; status=${PIPESTATUS[0]}; } || true
  local dt=$((SECONDS - t0))
  printf '%s\t%s\t%s\n' "$name" "$dt" "$status" >>"$TIMES"
  SUMMARY+=("$(printf '%-18s %s' "$name" "$(fmt_s "$dt")")")
  if [ "$status" -ne 0 ]; then
    summary
    failed_tail "$name"
    echo "${red}FAILED: $name${reset} ($desc; exit code $status, after $(fmt_s "$dt"))"
    exit 1
  fi
  echo "${green}ok${reset} [$name] in $(fmt_s "$dt")"
}

# step_bg NAME DESCRIPTION COMMAND...   starts a step in the background, its output to
# target/ci/NAME.log; `step_wait [NAME...]` waits for the named ones (every one without a name),
# prints each log in turn and fails at the first that failed. For the cargo tools' build and the
# browser and window checks: the last two are mostly real time (a soak, the waits of a page), and
# run in the time of one on two cores.
declare -a BG_NAMES=() BG_PIDS=() BG_DESCS=()
# A failed step ends the run: a background step still running is stopped with all its children.
kill_tree() {
  local p
  for p in $(pgrep -P "$1" 2>/dev/null); do kill_tree "$p"; done
  kill "$1" 2>/dev/null || true
}
trap 'for p in "${BG_PIDS[@]}"; do kill_tree "$p"; done' EXIT
step_bg() {
  local name="$1" desc="$2"
  shift 2
  not_run "$name" "$desc (in the background)" && return 0
  echo
  echo "${bold}==> [$name] $desc (in the background: target/ci/$name.log)${reset}"
  echo "    \$ $*"
  rm -f "target/ci/$name.seconds"
  (
    t0=$SECONDS rc=0
    "$@" || rc=$?
    echo $((SECONDS - t0)) >"target/ci/$name.seconds"
    exit "$rc"
  ) >"target/ci/$name.log" 2>&1 &
  BG_PIDS+=("$!")
  BG_NAMES+=("$name")
  BG_DESCS+=("$desc")
}
step_wait() {
  [ "$LIST" = 1 ] && return 0
  local i name status first_failed="" failed_desc="" failed_dt=0
  local -a waited=() statuses=() dts=() kept_names=() kept_pids=() kept_descs=()
  for i in "${!BG_PIDS[@]}"; do
    name="${BG_NAMES[$i]}"
    if [ "$#" -gt 0 ] && [[ " $* " != *" $name "* ]]; then
      kept_names+=("$name") kept_pids+=("${BG_PIDS[$i]}") kept_descs+=("${BG_DESCS[$i]}")
      continue
    fi
    status=0
    wait "${BG_PIDS[$i]}" || status=$?
    waited+=("$i")
    statuses[i]=$status
    dts[i]=$(cat "target/ci/$name.seconds" 2>/dev/null || echo 0)
  done
  for i in "${waited[@]}"; do
    echo
    echo "${bold}==> [${BG_NAMES[$i]}] ${BG_DESCS[$i]}: output${reset}"
    cat "target/ci/${BG_NAMES[$i]}.log"
    printf '%s\t%s\t%s\n' "${BG_NAMES[$i]}" "${dts[$i]}" "${statuses[$i]}" >>"$TIMES"
    SUMMARY+=("$(printf '%-18s %s (in the background)' "${BG_NAMES[$i]}" "$(fmt_s "${dts[$i]}")")")
    if [ "${statuses[$i]}" -eq 0 ]; then
      echo "${green}ok${reset} [${BG_NAMES[$i]}] in $(fmt_s "${dts[$i]}")"
    elif [ -z "$first_failed" ]; then
      first_failed="${BG_NAMES[$i]}" failed_desc="${BG_DESCS[$i]}" failed_dt="${dts[$i]}"
    fi
  done
  BG_PIDS=("${kept_pids[@]}") BG_NAMES=("${kept_names[@]}") BG_DESCS=("${kept_descs[@]}")
  if [ -n "$first_failed" ]; then
    summary
    failed_tail "$first_failed"
    echo "${red}FAILED: $first_failed${reset} ($failed_desc; after $(fmt_s "$failed_dt"))"
    exit 1
  fi
}

# --- the checks that need more than a shell line -----------------------------------------------

# The .wasm that trunk built, raw and gzip -9 (what a server would send). Above WASM_GZ_MAX bytes
# gzip -9 the step fails: the page's size is what a first visit on a slow link waits for, and
# each feature's share of it is measured before it lands (docs/PERFORMANCE.md). 1.3 MB, not
# 1.2 MB: the wave filter's controls, the touch sliders, the run-length PNG writer, the dynamic
# rose's table and the link notices took the page from 1 193 723 to 1 208 133 B, the compute
# pool's client and the toolbar's scenario menu to 1 214 762 B, and lessons in the app (the lesson
# files' reader, grammar and measures, the strip, the runner, the lesson link's packer, authoring)
# to 1 295 005 B; the lesson file then read and written without serde's derive (its instantiations
# were page code), with authoring of every question kind and checks: 1 278 243 B. The simulation
# core itself must stay in the page (the live run steps in its frames); the lessons' remaining
# share (docs/PERFORMANCE.md) is their own code, generic core code and egui's for their views.
WASM_GZ_MAX=1300000
wasm_size() {
  local wasm js
  wasm="$(ls dist/*_bg.wasm 2>/dev/null | head -n 1)"
  js="$(ls dist/*.js 2>/dev/null | grep -v '/sw.js$' | head -n 1)"
  [ -n "$wasm" ] || { echo "no dist/*_bg.wasm"; return 1; }
  local raw gz jsraw jsgz
  raw=$(stat -c %s "$wasm")
  gz=$(gzip -9 -c "$wasm" | wc -c)
  jsraw=$(stat -c %s "$js")
  jsgz=$(gzip -9 -c "$js" | wc -c)
  awk -v f="$wasm" -v r="$raw" -v g="$gz" \
    'BEGIN { printf "wasm size: %s %d bytes (%.2f MiB) raw, %d bytes (%.2f MiB) gzip -9\n", f, r, r / 1048576, g, g / 1048576 }'
  printf 'js glue:   %s %d bytes raw, %d bytes gzip -9\n' "$js" "$jsraw" "$jsgz"
  printf 'wasm\t%d\t%d\n' "$raw" "$gz" >target/ci/wasm-size.tsv
  if [ "$gz" -gt "$WASM_GZ_MAX" ]; then
    echo "the page's .wasm is $gz bytes gzip -9, above the limit of $WASM_GZ_MAX bytes (WASM_GZ_MAX in check.sh)"
    return 1
  fi
  echo "within the limit of $WASM_GZ_MAX bytes gzip -9 ($((WASM_GZ_MAX - gz)) bytes to spare)"
}

# The compute module of the page's Web Workers (dist/compute/, web/build-compute.sh, trunk's
# post_build hook): the core alone at opt-level 3, fetched only when a long computation first
# starts, so it has a budget of its own, beside the page's.
COMPUTE_GZ_MAX=250000
compute_size() {
  local wasm=dist/compute/dp_lab_compute_bg.wasm raw gz
  [ -f "$wasm" ] || { echo "no $wasm (web/build-compute.sh, trunk's post_build hook)"; return 1; }
  raw=$(stat -c %s "$wasm")
  gz=$(gzip -9 -c "$wasm" | wc -c)
  printf 'compute module: %s %d bytes raw, %d bytes gzip -9\n' "$wasm" "$raw" "$gz"
  printf 'compute\t%d\t%d\n' "$raw" "$gz" >>target/ci/wasm-size.tsv
  if [ "$gz" -gt "$COMPUTE_GZ_MAX" ]; then
    echo "the compute module is $gz bytes gzip -9, above the limit of $COMPUTE_GZ_MAX bytes (COMPUTE_GZ_MAX in check.sh)"
    return 1
  fi
  echo "within the limit of $COMPUTE_GZ_MAX bytes gzip -9 ($((COMPUTE_GZ_MAX - gz)) bytes to spare)"
}

trunk_build() {
  web/build.sh && wasm_size && compute_size
}


# --- the steps -----------------------------------------------------------------------------------
[ "$LIST" = 1 ] && echo "steps of ./check.sh:"

step install "install missing system packages, rustup parts, node packages (idempotent)" \
  scripts/install-tools.sh --system
# The cargo-installed tools (wasm-bindgen-cli, wasm-pack, trunk: ~15 min of compiling on a fresh
# machine) are needed only from the wasm steps on: they build beside fmt … test and are
# waited for before the wasm steps (the cold run's figures: docs/PERFORMANCE.md).
if [ "$QUICK" != 1 ]; then
  step_bg install-cargo "build missing cargo tools (wasm-bindgen-cli, wasm-pack, trunk; idempotent)" \
    scripts/install-tools.sh --cargo-tools
fi
step fmt "rustfmt" cargo fmt --all -- --check
# The wrapper that compiles the lints into the builds below is proved first: a lint in a scratch
# crate must fail its build (a toolchain whose clippy-driver stopped linting through it fails here).
step clippy-probe "scripts/with-clippy.sh --self-test: a clippy lint fails a build through the wrapper" \
  scripts/with-clippy.sh --self-test
# The native tests are built with the release profile (`cargo test --release`), the profile of the
# README's `cargo run --release`: the window that check runs below is the build a user runs, and
# its dependencies are compiled once for both (only eframe and egui-winit differ: the tests'
# egui_kittest turns on their accesskit feature). Clippy's lints run inside that build
# (scripts/with-clippy.sh: clippy-driver compiles this workspace's crates), so the native
# dependencies are built once, not also checked (the check alone took 11m39s on a fresh machine:
# docs/PERFORMANCE.md). The lints cover what `cargo clippy --all-targets` covers: the library
# with and without cfg(test), the binaries, the tests, the examples and the benches.
step clippy "clippy, native, all targets, -D warnings (in the build of cargo test --release --all-targets)" \
  scripts/with-clippy.sh cargo test --release --all-targets --no-run
# On wasm32 the lints of the library and the app run in the page's cargo build (web/build.sh,
# through scripts/with-clippy.sh), done here, before trunk is there, so that the trunk step finds
# the module compiled. The rest (dp-sim, the test files, without the gui feature) is a check.
step clippy-wasm "clippy, wasm32 lib and app, -D warnings (in the page's cargo build, wasm-release)" \
  web/build.sh --cargo-only
step clippy-wasm-tests "clippy, wasm32 test files and dp-sim (no gui), -D warnings" \
  cargo clippy --target wasm32-unknown-unknown --no-default-features --tests --bins -- -D warnings
# The wasm-pack steps' builds, done before wasm-pack is there: the two cargo calls that
# `wasm-pack test … -- ARGS` makes (wasm-pack 0.15: `cargo build --tests` with ARGS, then
# `cargo test` with ARGS), so that the wasm-pack steps find them compiled.
wasm_test_build() {
  local args=(--target wasm32-unknown-unknown --no-default-features --test 'wasm_*')
  cargo build --tests "${args[@]}" && cargo test --no-run "${args[@]}"
}
step wasm-build "build of the wasm32 test files (no gui) for wasm-pack" wasm_test_build
# rustdoc reads the dependencies' metadata, which the test build does not make: this step checks
# them (on a fresh machine 83 s; then no-gui reuses the ones whose features agree).
# The `dp-lab` binary is left out, as plain `cargo doc` leaves it out: its docs would overwrite
# the library's (the same name), and each run would document both again (11 s instead of 0.5 s).
step doc "cargo doc --no-deps (library, dp-sim, example), warnings denied (broken intra-doc links fail)" \
  env RUSTDOCFLAGS="-D warnings" cargo doc --no-deps --lib --bin dp-sim --examples
step no-gui "cargo check --no-default-features: the core and CLI need no egui" \
  cargo check --no-default-features --all-targets
step test "cargo test --release: every native test (core, CLI, GUI with kittest, doc tests)" \
  scripts/with-clippy.sh cargo test --release

# Every built-in lesson's claims, checked on the runs its steps set up (docs/LESSONS.md), with the
# dp-sim the test step built (the release profile).
step lessons "dp-sim lesson check assets/lessons/*.toml: every lesson's claims hold" \
  bash -c '"${CARGO_TARGET_DIR:-target}"/release/dp-sim lesson check assets/lessons/*.toml'

[ "$LIST" = 1 ] && echo "  (--quick stops here)"
if [ "$QUICK" = 1 ] && [ "$LIST" != 1 ]; then
  summary
  echo
  echo "${green}ALL QUICK CHECKS PASSED${reset} (wasm, browser and window steps skipped: run ./check.sh for all)"
  exit 0
fi

# The memory soaks are shorter here than when the scripts run alone (60 s in the page, 30 s in
# the window, instead of 180 s and 60 s): both wait for the history ring to be full (3–4 s of
# wall time at maximum speed on an idle machine, longer on a busy one) before their samples
# count, so a minute of steady state still shows any growth, and a warm run stays short.
# E2E_SOAK_S=180 WINDOW_CHECK_SOAK_S=60 ./check.sh soaks as long as before.
# The README's run commands, as a user runs them: `cargo run --release` is built here exactly
# (`cargo build --release --bin dp-lab`, no wrapper) and that binary is the one the window check
# starts under Xvfb (a frame drawn, then a soak); `web/serve.sh` serves the page the browser
# suite loads (web/tests/global-setup.mjs starts it). The window check starts now, beside the
# wasm steps, and then runs beside the browser suite (step_bg). Neither checks a timing, each
# waits for states with deadlines, and their outputs are printed whole, one after the other,
# when both are done.
run_window() {
  cargo build --release --bin dp-lab &&
    WINDOW_CHECK_SOAK_S="${WINDOW_CHECK_SOAK_S:-30}" \
      WINDOW_CHECK_BIN="${CARGO_TARGET_DIR:-target}/release/dp-lab" scripts/window-check.sh
}
step_bg window "cargo build --release --bin dp-lab, then that window under Xvfb (scripts/window-check.sh)" \
  run_window

step_wait install-cargo

# wasm-pack builds only the wasm test files (tests/wasm_*.rs) without the gui feature: the
# library's API and core are what they test, and egui would triple the wasm32 build time.
step wasm-chrome "wasm-pack test --headless --chrome (tests/wasm_browser.rs)" \
  wasm-pack test --headless --chrome -- --no-default-features --test 'wasm_*'
step wasm-node "wasm-pack test --node (tests/wasm_node.rs)" \
  wasm-pack test --node -- --no-default-features --test 'wasm_*'
step trunk "trunk build --release (dist/, and dist/compute/); the .wasm at most 1 300 000 bytes gzip -9, the compute module 250 000" trunk_build
step_bg e2e "browser suite of the page as web/serve.sh serves it (web/run-e2e.sh: Playwright Test, web/tests/)" \
  env E2E_SKIP_BUILD=1 E2E_SOAK_S="${E2E_SOAK_S:-60}" web/run-e2e.sh
step_wait

[ "$LIST" = 1 ] && exit 0
summary
echo
echo "${green}ALL CHECKS PASSED${reset} in $(fmt_s $((SECONDS - T_START)))"
