#!/usr/bin/env bash
# The wasm32 target for the browser build.
set -euo pipefail
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  echo "== rustup target add wasm32-unknown-unknown" >&2
  rustup target add wasm32-unknown-unknown
fi
