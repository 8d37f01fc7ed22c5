#!/usr/bin/env bash
# wasm-bindgen-test of src/wasm.rs, in Node and in headless Chromium.
# (cargo test with wasm-bindgen-test-runner rather than `wasm-pack test`,
# which builds every test target for wasm32, including the native-only CLI.)
# Chromium's options are in webdriver.json.
set -euo pipefail
cd "$(dirname "$0")/../.."
export PATH="$HOME/.cargo/bin:$PATH"
export CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
echo "-- wasm-bindgen-test in Node" >&2
cargo test --release --target wasm32-unknown-unknown --lib
echo "-- wasm-bindgen-test in headless Chromium" >&2
CHROMEDRIVER=/usr/bin/chromedriver WASM_BINDGEN_USE_BROWSER=1 cargo test --release --target wasm32-unknown-unknown --lib
