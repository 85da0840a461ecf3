#!/usr/bin/env bash
# Installs what ./check.sh needs, idempotently: each tool is installed only when it is missing or at
# the wrong version, so a second run costs a second. Run from anywhere; as root for the apt part.
#
#   apt (Debian 12): chromium chromium-driver (wasm-pack browser tests, Playwright), xvfb xauth
#                    imagemagick libgl1-mesa-dri mesa-vulkan-drivers (native window check)
#   rustup:          wasm32-unknown-unknown target, rustfmt, clippy
#   cargo install:   wasm-bindgen-cli 0.2.130 (must equal Cargo.toml's `wasm-bindgen = "=0.2.130"`,
#                    else trunk and wasm-pack fetch or build another), wasm-pack 0.15.1,
#                    trunk 0.21.14 (0.22 needs a newer rustc than 1.95)
#   npm:             web/node_modules from web/package-lock.json (@playwright/test and
#                    playwright-core, no browser download: Playwright drives Debian's
#                    /usr/bin/chromium; pngjs for the suite's pictures; binaryen 132, whose
#                    wasm-opt trunk runs on the page through scripts/bin/wasm-opt)
#
# Cold, on 2 cores, the three cargo installs take 12 min with the downloads, beside ./check.sh's
# native steps (docs/PERFORMANCE.md). Set INSTALL_TOOLS_DRY_RUN=1 to print what would be done
# and do nothing.
#
#   scripts/install-tools.sh                 everything
#   scripts/install-tools.sh --system        apt, rustup and npm only
#   scripts/install-tools.sh --cargo-tools   the cargo-installed tools only (./check.sh builds
#                                            them beside its native steps)
set -euo pipefail

PART=all
case "${1:-}" in
  "") ;;
  --system) PART=system ;;
  --cargo-tools) PART=cargo ;;
  *)
    echo "install-tools.sh: unknown argument \`$1\` (--system, --cargo-tools or nothing)" >&2
    exit 2
    ;;
esac

cd "$(dirname "${BASH_SOURCE[0]}")/.."

WASM_BINDGEN_VERSION=0.2.130
TRUNK_VERSION=0.21.14
WASM_PACK_VERSION=0.15.1
PLAYWRIGHT_VERSION=1.64.1
PNGJS_VERSION=7.0.0
# wasm-opt for the page (scripts/bin/wasm-opt; Debian's binaryen 108 is too old for rustc 1.95).
BINARYEN_VERSION=132.0.0

APT_PACKAGES=(chromium chromium-driver xvfb xauth imagemagick libgl1-mesa-dri mesa-vulkan-drivers)

DRY_RUN="${INSTALL_TOOLS_DRY_RUN:-0}"
say() { printf '\033[1m[install]\033[0m %s\n' "$*" >&2; }
die() {
  printf '\033[1;31m[install] error:\033[0m %s\n' "$*" >&2
  exit 1
}
run() {
  say "+ $*"
  if [ "$DRY_RUN" = 1 ]; then return 0; fi
  "$@"
}

# --- prerequisites that this script does not install -------------------------------------------
for tool in cargo rustup node npm python3; do
  command -v "$tool" >/dev/null 2>&1 ||
    die "\`$tool\` is not on PATH. This project expects rustup's Rust 1.95, Node.js 20 + npm and python3 (see README)."
done
export PATH="${CARGO_HOME:-$HOME/.cargo}/bin:$PATH"

install_system() {
# --- Debian packages ---------------------------------------------------------------------------
missing_apt=()
for p in "${APT_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing_apt+=("$p")
done
if [ ${#missing_apt[@]} -eq 0 ]; then
  say "system packages present (${APT_PACKAGES[*]})"
elif ! command -v apt-get >/dev/null 2>&1; then
  die "missing system packages ${missing_apt[*]} and no apt-get here: install their equivalents (Chromium + ChromeDriver, Xvfb, ImageMagick, Mesa) by hand"
elif [ "$(id -u)" -ne 0 ]; then
  say "missing system packages: ${missing_apt[*]}"
  say "this needs root; run:"
  printf '\n    sudo apt-get update && sudo apt-get install -y %s\n\n' "${missing_apt[*]}" >&2
  say "then run this script again"
  exit 1
else
  say "installing system packages: ${missing_apt[*]} (under a minute)"
  export DEBIAN_FRONTEND=noninteractive
  run apt-get update -qq
  run apt-get install -y -qq --no-install-recommends "${missing_apt[@]}"
fi

# --- rustup components -------------------------------------------------------------------------
if rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "rust target wasm32-unknown-unknown present"
else
  run rustup target add wasm32-unknown-unknown
fi
for component in rustfmt clippy; do
  if rustup component list --installed 2>/dev/null | grep -q "^$component"; then
    say "rustup component $component present"
  else
    run rustup component add "$component"
  fi
done

# --- node packages -----------------------------------------------------------------------------
node_version() {
  node -p "try { require('./web/node_modules/$1/package.json').version } catch (e) { '' }" 2>/dev/null || true
}
if [ "$(node_version playwright-core)" = "$PLAYWRIGHT_VERSION" ] &&
  [ "$(node_version @playwright/test)" = "$PLAYWRIGHT_VERSION" ] &&
  [ "$(node_version pngjs)" = "$PNGJS_VERSION" ] &&
  [ "$(node_version binaryen)" = "$BINARYEN_VERSION" ]; then
  say "@playwright/test $PLAYWRIGHT_VERSION, pngjs $PNGJS_VERSION and binaryen $BINARYEN_VERSION present (web/node_modules)"
else
  say "installing web/node_modules (@playwright/test $PLAYWRIGHT_VERSION, no browser download; pngjs $PNGJS_VERSION; binaryen $BINARYEN_VERSION)"
  if [ "$DRY_RUN" != 1 ]; then
    (cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)
  fi
fi

}

install_cargo_tools() {
# --- cargo-installed tools ---------------------------------------------------------------------
# These are build tools, not the product: they are compiled for a short build, not for speed.
# One shared target directory lets the three installs reuse their common crates (serde, tokio,
# clap, walrus, …), and the release profile is overridden for them only (cargo's environment
# config beats each package's own [profile.release]): no LTO, 16 codegen units, opt-level 0, no
# debug info. At opt-level 0 trunk builds in 250 s instead of 492 s (alone, the crates
# downloaded) and wasm-bindgen-cli in 139 s with another build beside it (about 8 min for its
# default profile, shared/TOOLCHAIN.md); what they cost when running is
# small: wasm-bindgen takes 2.0–2.7 s on the page's module instead of 0.53 s, a page build with
# nothing to rebuild 4.7 s instead of 3.6 s. Measured cold on 2 cores: see docs/PERFORMANCE.md.
# The directory is removed after.
TOOLS_TARGET="${TMPDIR:-/tmp}/dp-lab-tools-target"
cargo_install() {
  run env CARGO_TARGET_DIR="$TOOLS_TARGET" \
    CARGO_PROFILE_RELEASE_LTO=false CARGO_PROFILE_RELEASE_CODEGEN_UNITS=16 \
    CARGO_PROFILE_RELEASE_OPT_LEVEL="${TOOL_OPT_LEVEL:-0}" CARGO_PROFILE_RELEASE_DEBUG=false \
    CARGO_PROFILE_RELEASE_INCREMENTAL=false \
    cargo install "$@"
}
# `has_version TOOL VERSION`: TOOL is on PATH and `TOOL --version` prints exactly VERSION as a word.
has_version() {
  command -v "$1" >/dev/null 2>&1 && "$1" --version 2>/dev/null | grep -qw -- "$2"
}

if has_version wasm-bindgen "$WASM_BINDGEN_VERSION" && has_version wasm-bindgen-test-runner "$WASM_BINDGEN_VERSION"; then
  say "wasm-bindgen-cli $WASM_BINDGEN_VERSION present"
else
  say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (with wasm-pack and trunk: 12 min cold on 2 cores, beside the native build)"
  # Not --locked: a dependency that its lock file pins is missing from the registry mirror.
  cargo_install wasm-bindgen-cli --version "$WASM_BINDGEN_VERSION" --force
fi

if has_version wasm-pack "$WASM_PACK_VERSION"; then
  say "wasm-pack $WASM_PACK_VERSION present"
else
  say "installing wasm-pack $WASM_PACK_VERSION"
  cargo_install --locked wasm-pack --version "$WASM_PACK_VERSION" --force
fi

if has_version trunk "$TRUNK_VERSION"; then
  say "trunk $TRUNK_VERSION present"
else
  say "installing trunk $TRUNK_VERSION"
  cargo_install --locked trunk --version "$TRUNK_VERSION" --force
fi

if [ -d "$TOOLS_TARGET" ] && [ "$DRY_RUN" != 1 ]; then rm -rf "$TOOLS_TARGET"; fi

}

if [ "$PART" != cargo ]; then install_system; fi
if [ "$PART" != system ]; then install_cargo_tools; fi
say "all tools present$([ "$PART" = all ] || echo " ($PART)")"
