#!/usr/bin/env bash
# Installs what the test command needs, idempotently: each tool is installed only when missing
# or at the wrong version. Versions are pinned in ../shared/TOOLCHAIN.md terms: wasm-bindgen must
# equal the `wasm-bindgen` pin in Cargo.toml exactly, trunk 0.21.14 (0.22 needs a newer rustc).
set -euo pipefail

WASM_BINDGEN_VERSION=0.2.130
TRUNK_VERSION=0.21.14
WASM_PACK_VERSION=0.15.1

say() { printf '\033[1m[install]\033[0m %s\n' "$*" >&2; }

APT_PACKAGES=(chromium chromium-driver xvfb xauth imagemagick libgl1-mesa-dri mesa-vulkan-drivers)

missing_apt=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing_apt+=("$p")
done
if [ ${#missing_apt[@]} -gt 0 ]; then
  if [ "$(id -u)" -eq 0 ]; then
    say "apt-get install ${missing_apt[*]}"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq "${missing_apt[@]}" >/dev/null
  else
    say "missing system packages: ${missing_apt[*]}"
    say "run as root:  sudo apt-get update && sudo apt-get install -y ${missing_apt[*]}"
    exit 1
  fi
else
  say "system packages present"
fi

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
else
  say "wasm32 target present"
fi

has_version() { command -v "$1" >/dev/null 2>&1 && "$1" --version 2>/dev/null | grep -q "$2"; }

if ! has_version wasm-bindgen "$WASM_BINDGEN_VERSION" || ! command -v wasm-bindgen-test-runner >/dev/null; then
  say "cargo install wasm-bindgen-cli $WASM_BINDGEN_VERSION (about 8 min cold)"
  # Not --locked: a locked dependency is missing from the registry mirror (TOOLCHAIN.md).
  cargo install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
else
  say "wasm-bindgen $WASM_BINDGEN_VERSION present"
fi

if ! has_version wasm-pack "$WASM_PACK_VERSION"; then
  say "cargo install wasm-pack $WASM_PACK_VERSION (about 2 min cold)"
  cargo install --locked wasm-pack --version "$WASM_PACK_VERSION" --force
else
  say "wasm-pack $WASM_PACK_VERSION present"
fi

if ! has_version trunk "$TRUNK_VERSION"; then
  say "cargo install trunk $TRUNK_VERSION (about 10 min cold)"
  cargo install --locked trunk --version "$TRUNK_VERSION" --force
else
  say "trunk $TRUNK_VERSION present"
fi

if [ ! -d web/node_modules/playwright-core ]; then
  say "npm install (playwright-core, no browser download)"
  (cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm install --no-audit --no-fund --silent)
else
  say "node packages present"
fi
