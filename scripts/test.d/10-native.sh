#!/usr/bin/env bash
# Native tests, in release: the Monte Carlo tests are sized for optimised code.
set -euo pipefail
cargo test --release --all-targets
cargo test --release --doc
