#!/usr/bin/env bash
# Runs a cargo command with clippy's lints compiled in: clippy-driver becomes the compiler of this
# workspace's own crates (RUSTC_WORKSPACE_WRAPPER, as `cargo clippy` sets it), so one build both
# lints (`-D warnings`) and compiles, and the dependencies are compiled once, instead of checked
# once for clippy and built once for the tests or the page (on a fresh machine the native check
# alone took 11m39s, the wasm32 one 5m06s: docs/PERFORMANCE.md). The dependencies are compiled
# by plain rustc, as under `cargo clippy`.
#
#   scripts/with-clippy.sh cargo test --all-targets --no-run
#   WITH_CLIPPY_PLAIN=dp_lab_core scripts/with-clippy.sh cargo build …   (that crate by rustc)
#
# Every build of the test profile in the checks (check.sh's clippy and test steps,
# scripts/window-check.sh, web/run-e2e.sh) and the page's build (web/build.sh) go through here:
# cargo's fingerprint of this workspace's crates includes the wrapper, so a build without it would
# rebuild them (the dependencies are not affected). clippy-driver leaves MIR unoptimised (LLVM
# still optimises): the page's build leaves the simulation core to rustc (WITH_CLIPPY_PLAIN),
# since the core compiled by the driver ran 4–7 % slower in the page; it is linted by the wasm32
# clippy step.
#
# This script is also the wrapper that cargo calls (`with-clippy.sh …/rustc ARGS…`, told apart by
# its first argument and by WITH_CLIPPY_DRIVER, which only the outer call sets).
set -euo pipefail
if [ -n "${WITH_CLIPPY_DRIVER:-}" ] && [ "$(basename -- "${1:-}")" = rustc ]; then
  prev=""
  for arg in "$@"; do
    if [ "$prev" = --crate-name ] && [[ " ${WITH_CLIPPY_PLAIN:-} " == *" $arg "* ]]; then
      exec "$@"
    fi
    prev="$arg"
  done
  exec "$WITH_CLIPPY_DRIVER" "$@"
fi
sysroot="$(rustc --print sysroot)"
driver="$sysroot/bin/clippy-driver"
if [ ! -x "$driver" ]; then
  echo "with-clippy.sh: no clippy-driver in $sysroot/bin (rustup component add clippy)" >&2
  exit 1
fi
export WITH_CLIPPY_DRIVER="$driver"
RUSTC_WORKSPACE_WRAPPER="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/with-clippy.sh"
export RUSTC_WORKSPACE_WRAPPER
# How cargo-clippy hands `-- -D warnings` to the driver (clippy's src/main.rs).
export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
exec "$@"
