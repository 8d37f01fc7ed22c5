#!/usr/bin/env bash
# Runs every test of the project; installs what they need first.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install.sh

step() { printf '\n== %s\n' "$*" >&2; }

step "native tests (release: the Monte Carlo tests are sized for optimised code)"
cargo test --release --all-targets
cargo test --release --doc

step "the library builds for wasm32-unknown-unknown"
cargo build --lib --release --target wasm32-unknown-unknown
