#!/usr/bin/env bash
# The library must build for wasm32-unknown-unknown.
set -euo pipefail
cargo build --lib --release --target wasm32-unknown-unknown
