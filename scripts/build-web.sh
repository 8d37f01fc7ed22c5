#!/usr/bin/env bash
# Builds the wasm package of the browser calculator (release) into www/pkg.
# wasm-opt is off in Cargo.toml (wasm-pack cannot download it here); the
# package is small and fast without it.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
wasm-pack --quiet build --release --target web --out-dir www/pkg --no-typescript --no-pack
rm -f www/pkg/.gitignore
