#!/usr/bin/env bash
# The main job on a built-in default: every error type alone and combined
# on a constant signal (examples/scenarios/combined.json).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --release --quiet -- simulate --scenario examples/scenarios/combined.json --breakdown
