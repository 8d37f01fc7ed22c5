#!/usr/bin/env bash
# The browser calculator's tools: wasm-pack, wasm-bindgen-cli (its version
# must equal the `wasm-bindgen = "=X"` pin in Cargo.toml; it also provides
# wasm-bindgen-test-runner), Debian's Chromium + chromedriver (headless
# tests), Node + npm and the npm packages of package-lock.json
# (playwright-core, uplot, the JS lint's typescript and prettier, and
# binaryen, whose wasm-opt scripts/build-web.sh runs). Each
# step skips itself when already done.
set -euo pipefail
cd "$(dirname "$0")/../.."
export PATH="$HOME/.cargo/bin:$PATH"

apt_install() {
  echo "== apt-get install $*" >&2
  if [ "$(id -u)" = 0 ]; then SUDO=; else SUDO=sudo; fi
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y "$@"
}

if ! command -v wasm-pack >/dev/null; then
  echo "== cargo install wasm-pack" >&2
  cargo install wasm-pack --locked
fi

pin=$(sed -n 's/^wasm-bindgen = "=\([0-9.]*\)".*/\1/p' Cargo.toml)
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$pin" ] || ! command -v wasm-bindgen-test-runner >/dev/null; then
  echo "== cargo install wasm-bindgen-cli $pin" >&2
  # --locked first; its lock file names a crate version no longer on the
  # registry at the time of writing, so fall back to a fresh resolution.
  cargo install wasm-bindgen-cli --version "=$pin" --locked --force ||
    cargo install wasm-bindgen-cli --version "=$pin" --force
fi

if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then
  apt_install chromium chromium-driver
fi
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  apt_install nodejs npm
fi
if ! command -v python3 >/dev/null; then
  apt_install python3
fi

if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ] ||
   [ ! -d node_modules/playwright-core ] || [ ! -d node_modules/uplot ] ||
   [ ! -d node_modules/typescript ] || [ ! -d node_modules/prettier ] || [ ! -d node_modules/binaryen ]; then
  echo "== npm ci" >&2
  npm ci --no-audit --no-fund
fi
