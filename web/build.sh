#!/usr/bin/env bash
# Builds the page into dist/: `trunk build --release` (the `wasm-release` profile, then wasm-opt
# -Oz) with scripts/bin first on PATH, so that trunk's wasm-opt is binaryen 132 from
# web/node_modules, cached by scripts/bin/wasm-opt. check.sh, web/serve.sh and web/run-e2e.sh
# build through it; extra arguments go to trunk.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
PATH="$PWD/scripts/bin:$PATH" exec trunk build --release "$@"
