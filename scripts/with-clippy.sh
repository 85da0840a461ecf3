#!/usr/bin/env bash
# Runs a cargo command with clippy's lints compiled in: clippy-driver becomes the compiler of this
# workspace's own crates (RUSTC_WORKSPACE_WRAPPER, exactly as `cargo clippy` sets it), so one
# build of the test profile both lints (`-D warnings`) and compiles, and the native dependencies
# are compiled once, instead of checked once for clippy and built once for the tests (on a fresh
# machine the check alone took 11m39s: docs/PERFORMANCE.md). The dependencies are compiled by
# plain rustc, as under `cargo clippy`.
#
#   scripts/with-clippy.sh cargo test --all-targets --no-run
#
# Every build of the test profile in the checks (check.sh's clippy and test steps,
# scripts/window-check.sh, web/run-e2e.sh) and the page's build (web/build.sh) go through here:
# cargo's fingerprint of this workspace's crates includes the wrapper, so a build without it would
# rebuild them (the dependencies are not affected). clippy-driver leaves MIR unoptimised (LLVM
# still optimises): the page's module is 2.5 KB (gzip -9) larger for it.
set -euo pipefail
sysroot="$(rustc --print sysroot)"
driver="$sysroot/bin/clippy-driver"
if [ ! -x "$driver" ]; then
  echo "with-clippy.sh: no clippy-driver in $sysroot/bin (rustup component add clippy)" >&2
  exit 1
fi
export RUSTC_WORKSPACE_WRAPPER="$driver"
# How cargo-clippy hands `-- -D warnings` to the driver (clippy's src/main.rs).
export CLIPPY_ARGS="-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__"
exec "$@"
