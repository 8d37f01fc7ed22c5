#!/usr/bin/env bash
# End-to-end tests of the page in headless Chromium (tests/e2e, playwright-core,
# Node's test runner). Each test file starts its own static server on a free
# loopback port and stops it. The CLI is the reference for the numbers.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --bin gyrodrift
bash scripts/build-web.sh
# The vendored charting library is the npm package's file (the committed copy must not drift).
cmp node_modules/uplot/dist/uPlot.esm.js www/vendor/uplot/uPlot.esm.js
cmp node_modules/uplot/dist/uPlot.min.css www/vendor/uplot/uPlot.min.css
node --test --test-concurrency=1 tests/e2e/
